"""Where a planned posture puts the pelvis and the CoM, the feet staying put.

A plan that moves the legs (a crouch, a lean) was solved with the feet fixed,
so its joint positions alone say where the pelvis goes: forward kinematics
from a foot that stays where it stands. The controller tracks that pelvis
pose and CoM height while it tracks the joints, instead of holding the
pelvis where it was, so the balance tasks and the posture agree.
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform

from drake_director.control.whole_body_qp import WholeBodyQp


class PlannedBody:
    """Forward kinematics of planned postures on a scratch context of the
    controller's model (its live context stays the robot's)."""

    def __init__(self, qp: WholeBodyQp, side: str, X_WS: RigidTransform):
        self._qp = qp
        self._context = qp.plant.CreateDefaultContext()
        self._sole = qp.plant.GetFrameByName(qp.robot.feet[side].sole_frame)
        self._X_WS = X_WS
        self._q = qp.plant.GetPositions(self._context).copy()
        self._q[:7] = [1, 0, 0, 0, 0, 0, 0]  # base at the origin

    def sole_poses(self, q_joints: np.ndarray) -> dict[str, RigidTransform]:
        """Where every foot's sole goes (world) for joint positions
        ``q_joints``, the stance foot staying put."""
        X_WB, _ = self.at(q_joints)
        plant, context = self._qp.plant, self._context
        return {side: X_WB @ plant.GetFrameByName(foot.sole_frame).CalcPoseInWorld(context)
                for side, foot in self._qp.robot.feet.items()}

    def at(self, q_joints: np.ndarray) -> tuple[RigidTransform, np.ndarray]:
        """The pelvis pose and the CoM (world) for joint positions
        ``q_joints`` (robot-file order, the controller's joints)."""
        plant, context = self._qp.plant, self._context
        self._q[self._qp.joints.q_index] = q_joints
        plant.SetPositions(context, self._q)
        X_BS = self._sole.CalcPoseInWorld(context)  # the base is at the world origin
        X_WB = self._X_WS @ X_BS.inverse()
        return X_WB, X_WB @ plant.CalcCenterOfMassPositionInWorld(context)
