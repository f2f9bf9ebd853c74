"""Reading back what Meshcat would send the browser."""

from __future__ import annotations

import struct

import numpy as np
from pydrake.geometry import Meshcat


def sent_transform(meshcat: Meshcat, path: str) -> np.ndarray:
    """The 4x4 of Meshcat's packed set_transform message (msgpack: 16 float64)."""
    packed = meshcat._GetPackedTransform(path)
    start = packed.index(b"matrix\xdc\x00\x10") + len(b"matrix\xdc\x00\x10")
    values = [struct.unpack(">d", packed[start + 9 * k + 1:start + 9 * k + 9])[0] for k in range(16)]
    assert all(packed[start + 9 * k] == 0xCB for k in range(16))
    return np.array(values).reshape(4, 4).T  # column-major
