"""A sole's frame on a surface: its heading and the surface's normal.

One convention for the planner that places footsteps on tilted tops, the
footstep message that carries them (yaw and normal), the controller that
lands them and the views that draw them.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RotationMatrix

LEVEL = np.array([0.0, 0.0, 1.0])
MAX_NORMAL_TILT = np.radians(25.0)
"""A footstep's surface normal may tilt this far from vertical."""


def sole_rotation(yaw: float, normal=LEVEL) -> RotationMatrix:
    """The sole frame of a foot heading ``yaw`` on a surface of unit
    ``normal``: the heading turned about world z, then tilted with the least
    rotation that takes z to the normal (so on level ground it is a pure yaw)."""
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    axis = np.cross(LEVEL, n)
    s, c = np.linalg.norm(axis), float(n[2])
    tilt = RotationMatrix() if s < 1e-12 else RotationMatrix(AngleAxis(np.arctan2(s, c), axis / s))
    return tilt @ RotationMatrix.MakeZRotation(yaw)


def yaw_and_normal(R: RotationMatrix) -> tuple[float, np.ndarray]:
    """The inverse of sole_rotation: a sole frame's heading and surface normal."""
    n = R.col(2)
    untilted = sole_rotation(0.0, n).inverse() @ R
    x = untilted.col(0)
    return float(np.arctan2(x[1], x[0])), np.asarray(n)
