"""A closed gripper's squeeze: the extra stiffness its servo holds a grasp with.

The plant's PD servos drive the fingers with one set of gains
(``pd_gains``), soft so that fingers resting on something while open (the
hands meeting in ``arms_tucked`` as the robot walks) do not stiffen the
arms. A gripper commanded closed adds its hand's ``grip_gains`` about the
closed position, as a gripper closing to a set force does: the plant adds
this system's output to the controller's torques and clips the sum at the
fingers' effort limits.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Context, LeafSystem

from drake_director.config.robot_config import RobotConfig
from drake_director.robot.joint_map import JointMap


class GripperSqueeze(LeafSystem):
    """Input ``state``: the robot instance's [q; v]. Input ``desired_state``:
    the servos' [q_d; v_d] in actuator order (JointCommandReceiver's). Output
    ``actuation``: in actuator order, each closed finger's
    kp (closed - q) - kd v with its hand's ``grip_gains``, zero elsewhere."""

    def __init__(self, robot: RobotConfig, joints: JointMap):
        super().__init__()
        act = joints.actuated_to_joint
        self._n = len(act)
        # (actuator, q index, v index, closed, kp, kd) of every finger of a hand with grip gains
        self._fingers = [(k, int(joints.q_index[j]), int(joints.v_index[j]), hand.gripper_closed,
                          hand.grip_gains.kp, hand.grip_gains.kd)
                         for hand in robot.hands.values() if hand.grip_gains is not None
                         for k, j in enumerate(act) if joints.names[j] in hand.gripper_joints]
        self._nq = joints.num_positions
        self.DeclareVectorInputPort("state", joints.num_positions + joints.num_velocities)
        self.DeclareVectorInputPort("desired_state", 2 * self._n)
        self.DeclareVectorOutputPort("actuation", self._n, self._squeeze)

    @staticmethod
    def needed(robot: RobotConfig) -> bool:
        """Whether any hand of ``robot`` squeezes harder closed than open."""
        return any(hand.grip_gains is not None for hand in robot.hands.values())

    def _squeeze(self, context: Context, out) -> None:
        x = self.get_input_port(0).Eval(context)
        desired = self.get_input_port(1).Eval(context)
        u = np.zeros(self._n)
        for k, iq, iv, closed, kp, kd in self._fingers:
            if abs(desired[k] - closed) < 1e-9:  # commanded closed
                u[k] = kp * (closed - x[iq]) - kd * x[self._nq + iv]
        out.SetFromVector(u)


__all__ = ["GripperSqueeze"]
