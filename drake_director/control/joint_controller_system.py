"""The joint controller (joint_controller.py) in the sim Diagram.

A ControllerSystem (controller_system.py: state in, torques out, typed
commands from LCM) that ticks in the sim's process at the controller's
period, and also gives the plant's joint servos their targets: the
controller's references for the joints it drives (which only a
``joint_pd`` robot's plant servos), the sim's servo targets for the rest
(the grippers, set by gripper commands).
"""

from __future__ import annotations

import lcm
import numpy as np
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, Context, DiscreteValues, EventStatus

from drake_director.comms.refusals import Refusals
from drake_director.config.robot_config import RobotConfig
from drake_director.control.command_screen import CommandBounds
from drake_director.control.controller_system import ControllerSystem
from drake_director.control.joint_controller import JointController
from drake_director.control.wall_account import WallAccount
from drake_director.robot.joint_map import JointMap


class JointControllerSystem(ControllerSystem):
    """Inputs ``state`` (the robot instance's [q; v]) and ``servo_targets``
    (the desired state the sim's servos would hold otherwise: [q_d; v_d] in
    actuator order, e.g. the JointCommandReceiver's). Outputs ``actuation``
    (torques in actuator order: inverse dynamics, or zero under joint_pd
    and for the servo-driven joints) and ``desired_state`` (for the plant's
    desired-state input: ``servo_targets`` with the driven joints'
    references in place). ``q_initial`` (robot-file order) is what the
    driven joints' targets hold before the first tick."""

    def __init__(self, robot: RobotConfig, sim_joints: JointMap, handle: lcm.LCM | None, X_WB: RigidTransform,
                 q_initial: np.ndarray, *, start_tolerance: float = 0.1, account: WallAccount | None = None,
                 session_id: int = 0, refusals: Refusals | None = None, bounds: CommandBounds | None = None):
        super().__init__(robot, sim_joints, handle, account, session_id=session_id, refusals=refusals,
                         bounds=bounds)
        publish = handle.publish if handle is not None else None
        self.core: JointController = JointController(robot, sim_joints, publish, X_WB,
                                                     start_tolerance=start_tolerance)
        self._runner = self.core
        self.period = self.core.period
        act = sim_joints.actuated_to_joint
        n = len(act)
        self._driven = np.concatenate([self.core.driven_actuators, self.core.driven_actuators])
        q0 = np.asarray(q_initial, dtype=float)
        self._reference = self.DeclareDiscreteState(np.concatenate([q0[act], np.zeros(n)]))
        self._targets = self.DeclareVectorInputPort("servo_targets", 2 * n)
        self.DeclareVectorOutputPort("desired_state", 2 * n, self._desired_state,
                                     prerequisites_of_calc={self.discrete_state_ticket(self._reference),
                                                            self._targets.ticket()})
        self.DeclarePeriodicDiscreteUpdateEvent(self.period, 0.0, self._tick_and_reference)

    def _tick_and_reference(self, context: Context, discrete_state: DiscreteValues) -> EventStatus:
        status = self._tick(context, discrete_state)
        discrete_state.get_mutable_vector(self._reference).SetFromVector(self.core.servo_reference())
        return status

    def _desired_state(self, context: Context, output: BasicVector) -> None:
        targets = self._targets.Eval(context)
        reference = context.get_discrete_state(self._reference).value()
        output.SetFromVector(np.where(self._driven, reference, targets))
