"""What an IK request asks for, mode by mode, as in Director's teleop panel.

Each body part has a mode; a request is plain data, so the operator UI can
edit it and the planner can receive it over LCM.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from pydrake.math import RigidTransform

BaseMode = Literal["fixed", "free", "xyz_only", "z_only", "limited"]
BackMode = Literal["fixed", "free", "limited"]
FootMode = Literal["fixed", "sliding", "free"]
HandMode = Literal["pose", "position", "gaze", "orbit", "fixed", "free"]


@dataclass
class HandGoal:
    """A hand's goal for its grasp frame G.

    pose: G at X_WG (within position_tolerance, angle_tolerance);
    position: only G's origin at X_WG's translation;
    gaze: G's +y (out of the palm) points at X_WG's translation, G's origin
    within reach_tolerance of ``distance`` from it;
    orbit: G's origin anywhere on the circle about ``axis`` (through X_WG's
    origin) of the radius it has now, orientation free about the axis;
    fixed: G stays where it is in the seed; free: no constraint.
    """

    mode: HandMode
    X_WG: RigidTransform | None = None
    position_tolerance: float = 0.005
    angle_tolerance: float = 0.02
    axis: np.ndarray | None = None
    distance: float = 0.1


@dataclass
class IkRequest:
    """An IK problem; joint names and sides are the robot file's."""

    q_seed: np.ndarray
    """The robot's current (or seed) positions, the model's full q."""
    base: BaseMode = "free"
    back: BackMode = "free"
    feet: dict[str, FootMode] = field(default_factory=lambda: {"left": "fixed", "right": "fixed"})
    hands: dict[str, HandGoal] = field(default_factory=dict)
    joint_locks: list[str] = field(default_factory=list)
    joint_targets: dict[str, float] = field(default_factory=dict)
    balance: bool = True
    """Quasi-static balance: CoM over the support polygon of the fixed feet."""
    com_margin: float = 0.02
    posture: dict[str, float] | None = None
    """Joint positions the posture cost pulls toward (None: the seed)."""
    restarts: int = 3
    """Further tries from random postures when the first solve is infeasible."""
    base_limit: float = 0.1
    """How far (m, rad) the base may move in 'limited' mode; also the back in 'limited'."""
