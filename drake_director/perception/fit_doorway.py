"""A door's frame and how far its door stands open, from the LIDAR sweep.

The doorway: with the door fitted shut, the wall's face stands a few
centimetres in front of the door's (a recessed door); the wall's points
beside the door's edges give that face and the jambs' inner edges, so the
opening's width and middle are measured, not assumed. The wall's thickness
cannot be seen from the front: it is the doorway affordance's ``depth``.

The door's swing: every point around the hinge's line, within the door's
width of it, at a person's heights, has an angle about that line; the
door's leaf is where most of them are.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drake_director.perception.clouds import FitError, check_cloud

WALL_AHEAD = (0.02, 0.2)
"""m: where the wall's face is looked for, in front of the door's face."""
FACE_TOLERANCE = 0.02
HEIGHTS = (0.3, 1.8)
"""m: the heights the points are taken from (clear of the floor and the header)."""
EDGE_CLEARANCE = 0.03
"""m: the wall's face is looked for this far inside the door's edges and beyond (the handle is further in)."""
MIN_WALL_POINTS = 50
SWING_RANGE_DEG = (-3.0, 110.0)
MIN_LEAF_POINTS = 20


@dataclass
class DoorwayFit:
    X_WP: np.ndarray
    """4x4: the doorway affordance's pose (the opening's bottom middle on the wall's face)."""
    width: float
    recess: float
    """How far the door's face is behind the wall's."""
    door_offset: float
    """The door's middle from the opening's, along its y."""
    wall_points: int


def fit_doorway(points: np.ndarray, X_WD: np.ndarray, door_width: float) -> DoorwayFit:
    """The opening around a door fitted shut at ``X_WD`` (4x4, the door
    affordance's pose) ``door_width`` wide."""
    points = check_cloud(points)
    local = (points - X_WD[:3, 3]) @ X_WD[:3, :3]
    x, y, z = local.T
    half = door_width / 2
    near = ((x > WALL_AHEAD[0]) & (x < WALL_AHEAD[1]) & (z > HEIGHTS[0]) & (z < HEIGHTS[1])
            & (np.abs(y) > half - EDGE_CLEARANCE) & (np.abs(y) < half + 0.6))
    if near.sum() < MIN_WALL_POINTS:
        raise FitError(f"only {int(near.sum())} points of a wall in front of the door's face; look at the door from "
                       "in front of it (the wall on both sides in view) and refit")
    recess = float(np.median(x[near]))
    face = near & (np.abs(x - recess) < FACE_TOLERANCE)
    left, right = y[face & (y < 0)], y[face & (y > 0)]
    if len(left) < MIN_WALL_POINTS // 2 or len(right) < MIN_WALL_POINTS // 2:
        raise FitError("the wall is seen on one side of the door only; look at the door squarely and refit")
    lo, hi = float(np.percentile(left, 99.5)), float(np.percentile(right, 0.5))
    width = hi - lo
    if not 0.5 <= width <= 1.6:
        raise FitError(f"the opening around the door measures {width:.2f} m, not a door's frame; refit the door")
    middle = 0.5 * (lo + hi)
    X_WP = X_WD.copy()
    X_WP[:3, 3] = X_WD[:3, :3] @ np.array([recess, middle, 0.0]) + X_WD[:3, 3]
    return DoorwayFit(X_WP, float(width), recess, -middle, int(face.sum()))


@dataclass
class DoorSwingFit:
    angle: float
    """rad, about the hinge's line (0: shut; positive: open)."""
    leaf_points: int


def fit_door_swing(points: np.ndarray, X_WH: np.ndarray, door_width: float, thickness: float) -> DoorSwingFit:
    """How far the door stands open about its hinge's line ``X_WH`` (4x4:
    z along the line, the shut door's leaf along its +y, a positive turn
    about z opening it). The points seen are on the leaf's front face,
    ``thickness`` off the hinge's line (the hinge is on the back face)."""
    points = check_cloud(points)
    heights = (points[:, 2] > HEIGHTS[0]) & (points[:, 2] < HEIGHTS[1])
    local = (points[heights] - X_WH[:3, 3]) @ X_WH[:3, :3]
    radius = np.hypot(local[:, 0], local[:, 1])
    angle = np.degrees(np.arctan2(-local[:, 0], local[:, 1]) + np.arctan2(thickness, np.maximum(radius, 1e-3)))
    on = (radius > 0.15) & (radius < door_width - 0.05) & (angle > SWING_RANGE_DEG[0]) & (angle < SWING_RANGE_DEG[1])
    if on.sum() < MIN_LEAF_POINTS:
        raise FitError(f"only {int(on.sum())} points where the door can swing; look into the doorway and refit")
    bins = np.arange(SWING_RANGE_DEG[0], SWING_RANGE_DEG[1] + 1.0, 1.0)
    counts, _ = np.histogram(angle[on], bins)
    peak = bins[int(np.argmax(counts))] + 0.5
    leaf = on & (np.abs(angle - peak) < 3.0)
    if leaf.sum() < MIN_LEAF_POINTS:
        raise FitError(f"no door leaf among the points around the hinge (at most {int(leaf.sum())} at one angle); "
                       "look into the doorway and refit")
    return DoorSwingFit(math.radians(float(np.median(angle[leaf]))), int(leaf.sum()))


__all__ = ["DoorSwingFit", "DoorwayFit", "fit_door_swing", "fit_doorway"]
