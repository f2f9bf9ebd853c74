"""IK test data: hand poses the robot can reach."""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform


def random_reachable_pose(ik, q0: np.ndarray, side: str, rng: np.random.Generator,
                          spread: float = 0.6) -> RigidTransform:
    """A hand pose the robot can reach: forward kinematics of a random arm
    posture near q0 (used by IK tests and the planner benchmark)."""
    q = np.array(q0, dtype=float)
    for name in ik.robot.joint_groups[f"{side}_arm"]:
        j = ik.plant.GetJointByName(name)
        i = j.position_start()
        q[i] = np.clip(q0[i] + rng.uniform(-spread, spread), j.position_lower_limits()[0],
                       j.position_upper_limits()[0])
    return ik.frame_pose(q, ik.robot.hands[side].grasp_frame)
