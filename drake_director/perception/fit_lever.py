"""A lever on a wall from one click near its pivot.

The click's ray meets the cloud on the lever or the wall behind it; the
plane through the points around it is the wall's face. What stands a few
centimetres off the face near the click is the lever's arm: its long axis
(the principal direction of its points in the face) gives its length and
how far it is pulled down from level, and its end nearer the click is the
pivot (from the front a lever's two ends look alike; the operator, who sees
the panel and the spindle in the camera image, clicks near the pivot). The
floor below, seen in the same sweep, gives the pivot's height, where the
stance frames stand.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from drake_director.perception.camera_model import CameraModel
from drake_director.perception.clouds import (
    FitError,
    check_cloud,
    floor_below,
    wall_at_click,
)

VOXEL = 0.008
ARM_OFF_FACE = (0.025, 0.15)
"""How far [m] in front of the face the arm's points lie (at least 4 times the face's scatter)."""
SEARCH = 0.45
"""The arm is looked for within this [m] of the click, in the face."""
ARM_LENGTH = (0.1, 0.8)
ARM_WIDTH = 0.08
"""The most [m] an arm's points spread across it: more is not a lever."""
MIDDLE = 0.15
"""A click within this fraction of the arm's length of its middle cannot say which end is the pivot (the
click's ray meets the cloud within a few centimetres of where the operator pointed)."""
MIN_ARM_POINTS = 15
"""The fewest arm points a fit is trusted on (the lever's 0.3 m gives about 40 at 2 m)."""


@dataclass
class LeverFit:
    X_WL: RigidTransform
    """The lever affordance's pose: the pivot on the face, x out of it
    (toward the robot), z up, y = z x x."""
    arm_length: float
    arm_standoff: float
    """How far the arm's middle stands off the face [m]."""
    points: str
    """'right' when the arm points to the right of a robot facing the face (the affordance's +y)."""
    pulled_deg: float
    """How far the arm is down from level, about the pivot."""
    pivot_height: float
    """The pivot above the floor seen below it [m]."""
    arm_points: int


def fit_lever(points: np.ndarray, camera: CameraModel, click: tuple[float, float]) -> LeverFit:
    points = check_cloud(points)
    wall = wall_at_click(points, camera, click, voxel=VOXEL, search=SEARCH, distance=0.01,
                         what="the lever, near its pivot")
    plane, x, y, z, origin = wall.plane, wall.x, wall.y, wall.z, wall.origin
    in_face = wall.in_face
    arm = wall.object_at_click(ARM_OFF_FACE, eps=0.03, min_points=8, near=0.1,
                               nothing="nothing stands off the wall near the click: click on the lever itself, "
                                       "near its pivot")
    if len(arm) < MIN_ARM_POINTS:
        raise FitError(f"only {len(arm)} points on the lever (at least {MIN_ARM_POINTS}); "
                       "look at it from nearer, or place it by hand")
    uv = in_face(arm)
    centre = uv.mean(axis=0)
    _, _, axes = np.linalg.svd(uv - centre, full_matrices=False)
    along, across = axes[0], axes[1]
    t, s = (uv - centre) @ along, (uv - centre) @ across
    lo, hi = np.percentile(t, 0.5), np.percentile(t, 99.5)
    s_lo, s_hi = np.percentile(s, 2), np.percentile(s, 98)
    length, spread = hi - lo, s_hi - s_lo
    # Seen from above and in front, the arm's points crowd its top and front
    # faces: its axis is the middle of what is seen across it, half its width
    # behind its front face.
    centre = centre + 0.5 * (s_lo + s_hi) * across
    if not ARM_LENGTH[0] <= length <= ARM_LENGTH[1] or spread > ARM_WIDTH:
        raise FitError(f"what stands off the wall at the click is {length:.2f} m long and {spread:.2f} m "
                       "across, not a lever's arm; click on the lever, or place it by hand")
    # The pivot: the end nearer the click (the click's own point is on the face at uv 0).
    t_click = -centre @ along
    if abs(t_click - 0.5 * (lo + hi)) < MIDDLE * length:
        raise FitError("the click is at the lever's middle: click near the end it turns about (its pivot)")
    pivot_t, free_t = (lo, hi) if abs(t_click - lo) < abs(t_click - hi) else (hi, lo)
    width = float(np.clip(spread, 0.01, 0.05))
    # The hub about the pivot shows past the arm's end by about half the arm's width.
    to_free = (free_t - pivot_t) * along / length  # unit, in the face (y, z)
    pivot_uv = centre + pivot_t * along + 0.5 * width * to_free
    length -= 0.5 * width
    toward = 1.0 if to_free[0] >= 0.0 else -1.0
    pulled = math.degrees(math.atan2(-to_free[1], toward * to_free[0]))
    pivot = origin + pivot_uv[0] * y + pivot_uv[1] * z
    standoff = float(np.percentile(arm @ plane[:3] + plane[3], 90) - 0.5 * width)
    height = float(pivot[2] - floor_below(points, pivot, plane, "the lever"))
    X_WL = RigidTransform(RotationMatrix(np.column_stack([x, y, z])), pivot)
    return LeverFit(X_WL, float(length), standoff, "right" if toward > 0 else "left", float(pulled), height,
                    len(arm))


__all__ = ["ARM_OFF_FACE", "LeverFit", "MIN_ARM_POINTS", "fit_lever"]
