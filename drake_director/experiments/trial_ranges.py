"""Randomized trials' ranges: a dataclass of [low, high] spans, checked and
drawn from the same way by every scenario's trials (the courses, the
objects on a wall, the door)."""

from __future__ import annotations

import math
from dataclasses import fields
from typing import Any

import numpy as np


def check_spans(what: str, ranges: Any) -> None:
    """Every field of ``ranges`` a finite [low, high] with low <= high."""
    for f in fields(ranges):
        low, high = getattr(ranges, f.name)
        if not (math.isfinite(low) and math.isfinite(high) and low <= high):
            raise ValueError(f"{what} range '{f.name}' must be [low, high] with low <= high, got {[low, high]}")


def draw_spans(rng: np.random.Generator, ranges: Any) -> dict[str, float]:
    """One uniform draw from each span, in the fields' order."""
    return {f.name: float(rng.uniform(*getattr(ranges, f.name))) for f in fields(ranges)}


__all__ = ["check_spans", "draw_spans"]
