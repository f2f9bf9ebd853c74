"""Malformed LCM messages, made from valid ones, for the reliability tests
and tools/bench_reliability.py.

Four kinds, after what a sick peer or a bad link sends: random bytes; a
valid fingerprint with the payload cut short; a valid message with bytes
flipped; and a valid message whose array sizes (or string lengths) claim
far more than follows. The sizes are found by walking the message's
encoding with the lcm-gen class's own description of its fields
(``__slots__``, ``__typenames__``, ``__dimensions__``).
"""

from __future__ import annotations

import enum
import importlib
import struct

import numpy as np

_SIZES = {"int8_t": 1, "boolean": 1, "byte": 1, "int16_t": 2, "int32_t": 4, "float": 4, "int64_t": 8, "double": 8}


class Malformation(enum.Enum):
    RANDOM = "random bytes"
    CUT = "cut payload"
    FLIPPED = "flipped bytes"
    HUGE_SIZE = "huge array size"


def size_fields(message) -> list[int]:
    """Byte offsets (in ``message.encode()``) of its array sizes and string
    lengths, nested messages included."""
    offsets: list[int] = []
    _walk(message, 8, offsets)
    return offsets


def _walk(msg, offset: int, out: list[int]) -> int:
    """Walks one message's fields from ``offset``; returns the offset after them."""
    counts = {name for dims in msg.__dimensions__ if dims for name in dims if isinstance(name, str)}
    for name, typename, dims in zip(msg.__slots__, msg.__typenames__, msg.__dimensions__):
        value = getattr(msg, name)
        if name in counts:
            out.append(offset)
        items = list(np.ravel(np.asarray(value, dtype=object))) if dims else [value]
        for item in items:
            offset = _walk_value(item, typename, offset, out)
    return offset


def _walk_value(value, typename: str, offset: int, out: list[int]) -> int:
    if typename == "string":
        out.append(offset)
        return offset + 4 + len(value.encode("utf-8")) + 1
    if typename in _SIZES:
        return offset + _SIZES[typename]
    return _walk(value, offset, out)  # a nested lcm type (encoded without its fingerprint)


def malformed(valid, kind: Malformation, rng: np.random.Generator) -> bytes:
    """One malformed variant of the lcm message ``valid`` (an instance)."""
    data = valid.encode()
    if kind is Malformation.RANDOM:
        return rng.bytes(int(rng.integers(0, 2 * len(data) + 16)))
    if kind is Malformation.CUT:
        return data[:int(rng.integers(8, max(9, len(data))))]  # the fingerprint, then part of the payload
    if kind is Malformation.FLIPPED:
        flipped = bytearray(data)
        for i in rng.integers(8, len(data), size=int(rng.integers(1, 9))):
            flipped[i] ^= int(rng.integers(1, 256))
        return bytes(flipped)
    offsets = size_fields(valid)
    if not offsets:
        return malformed(valid, Malformation.FLIPPED, rng)
    huge = bytearray(data)
    at = int(rng.choice(offsets))
    huge[at:at + 4] = struct.pack(">i", int(rng.choice([2**31 - 1, 2**30, 10**8, -1, -2**31])))
    return bytes(huge)


def storm(valid, count: int, seed: int = 0) -> list[bytes]:
    """``count`` malformed variants of ``valid``, the four kinds in turn."""
    rng = np.random.default_rng(seed)
    kinds = list(Malformation)
    return [malformed(valid, kinds[i % len(kinds)], rng) for i in range(count)]


def lcm_type(name: str):
    """An lcm type of ours by name ("joint_trajectory_t")."""
    return getattr(importlib.import_module("drake_director.comms.lcmtypes"), name)


__all__ = ["Malformation", "lcm_type", "malformed", "size_fields", "storm"]
