"""The robot-side controller of a robot that does not balance: joint space.

For the robot file's ``controller: inverse_dynamics`` or ``joint_pd`` (a
fixed-base arm). Every control tick it reads the robot's state, lets its
mode (joint_modes.py: holding, tracking a joint plan) set the joint
references and turns them into what drives the joints:

- ``inverse_dynamics``: torques from the controller's own plant of the
  robot, tau = M(q) (a_ref + kp e + kd e') + C(q, v) v - tau_g(q), with the
  robot file's pd_gains as the PD's acceleration gains (1/s^2, 1/s: every
  joint then answers alike, however little it carries, and no wrist is too
  stiff for the control period).
- ``joint_pd``: no torques; the references are the targets of the plant's
  joint PD servos (the robot file's pd_gains in N m/rad, effort limited),
  which the sim's plant applies implicitly, stable at any gain.

The gripper joints stay on the plant's servos under either law, as under
the whole-body controller: gripper commands set their targets (the sim's
JointCommandReceiver, the hand's open and closed positions), and reach the
controller as LoadChange. Commands come typed (commands.py), and plans are
checked, started, ended and reported as the whole-body controller does
(plans.py, modes.py, plan_reports.py); footstep plans are refused, since
the robot has no feet.

This is plain Python, not a Drake system: joint_controller_system.py wraps
it in the sim Diagram's LeafSystem.
"""

from __future__ import annotations

import collections
import time
from typing import get_args

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant

from drake_director.comms.lcmtypes import plan_status_t
from drake_director.config.robot_config import Controller, RobotConfig
from drake_director.control.commands import (
    Command,
    FootstepCommand,
    JointTrajectoryCommand,
    LoadChange,
    RefusedPlan,
    StopCommand,
    check_command,
)
from drake_director.control.joint_modes import Holding, JointReferences, TrackingJointPlan
from drake_director.control.modes import PlanKind, Refusal, Report
from drake_director.control.plan_reports import ControllerStatus, PlanReporter, Publish
from drake_director.robot.joint_map import JointMap, make_joint_map
from drake_director.robot.plant import add_robot

JOINT_LAWS: tuple[Controller, ...] = ("inverse_dynamics", "joint_pd")
"""The robot-file controllers this controller runs."""
CONTROL_PERIOD = 0.001
"""Control tick [s]: 1 kHz, as a torque-controlled arm's joint loop (Franka's FCI) runs."""


def gripper_joints(robot: RobotConfig) -> frozenset[str]:
    """The joints the plant's servos drive under any controller: the grippers'."""
    return frozenset(j for hand in robot.hands.values() for j in hand.gripper_joints)


def servo_joints(robot: RobotConfig) -> frozenset[str]:
    """The joints whose actuators the plant's PD servos drive (their gains
    set from the robot file) under this robot's joint controller: the
    grippers, and under ``joint_pd`` every joint."""
    if robot.controller == "joint_pd":
        return frozenset(robot.joint_names)
    return gripper_joints(robot)


class JointController:
    """The controller's state and its tick. ``tick`` takes the sim's robot
    state [q; v] and returns torques in the sim instance's actuator order
    (zero for the servo-driven joints); ``servo_reference`` is the servos'
    desired state for the joints the controller drives. Typed commands come
    in through ``receive``, the plan status goes out through ``publish``
    (channel, bytes), None for no LCM. ``X_WB`` is where the robot's base
    is welded (gravity, in the controller's model, points the sim's way)."""

    def __init__(self, robot: RobotConfig, sim_joints: JointMap, publish: Publish | None, X_WB: RigidTransform,
                 *, start_tolerance: float = 0.1):
        if robot.controller not in JOINT_LAWS:
            raise robot.error("controller", f"'{robot.controller}' is not a joint-space controller; valid "
                              f"choices here are {', '.join(JOINT_LAWS)} (the others: "
                              f"{', '.join(c for c in get_args(Controller) if c not in JOINT_LAWS)})")
        if sim_joints.floating_base:
            raise robot.error("floating_base", "the joint controller drives a welded base's joints; a "
                              "floating base needs a balance controller (controller: whole_body_qp)")
        self.robot = robot
        self.law: Controller = robot.controller
        self.period = CONTROL_PERIOD
        self._start_tolerance = start_tolerance
        self.plant = MultibodyPlant(0.0)
        """The controller's own model of the robot, base welded at X_WB."""
        instance = add_robot(self.plant, robot)
        self.plant.WeldFrames(self.plant.world_frame(),
                              self.plant.GetBodyByName(robot.base_link, instance).body_frame(), X_WB)
        self.plant.Finalize()
        self._context = self.plant.CreateDefaultContext()
        self.joints = make_joint_map(self.plant, instance, robot)
        """The controller's joints, in robot-file order (the sim's names)."""
        self._servo = gripper_joints(robot)
        names = self.joints.names
        self._driven = np.array([i for i, n in enumerate(names) if n not in self._servo], dtype=int)
        gains = [robot.gains_for(n) for n in names]
        self._kp = np.array([g.kp for g in gains])
        self._kd = np.array([g.kd for g in gains])
        # The sim's state and actuators, in robot-file joint order.
        sim_index = sim_joints.index
        order = np.array([sim_index[n] for n in names], dtype=int)
        self._nq = sim_joints.num_positions
        self._sim_q = sim_joints.q_index[order]
        self._sim_v = sim_joints.v_index[order]
        ctrl_index = self.joints.index
        self._act = np.array([ctrl_index[sim_joints.names[i]] for i in sim_joints.actuated_to_joint], dtype=int)
        """For each sim actuator, its joint's index in robot-file order."""
        driven = np.zeros(len(names), dtype=bool)
        driven[self._driven] = True
        self.driven_actuators = driven[self._act]
        """Which sim actuators the controller drives (the others: servos on their own targets)."""
        self._torques = self.law == "inverse_dynamics"
        self._effort = self.joints.effort_limit
        self._q_plant = np.zeros(self.plant.num_positions())
        self._v_plant = np.zeros(self.plant.num_velocities())
        self._tau = np.zeros(len(sim_joints.actuated))
        self._reference = np.zeros(2 * len(sim_joints.actuated))
        self._reporter = PlanReporter(robot.channels.plan_status, publish)
        self._inbox: collections.deque[Command] = collections.deque()
        self._mode: Holding | TrackingJointPlan | None = None
        """None until the first tick, which holds the robot where it is."""

    # --- what tests and tools read ------------------------------------------------
    @property
    def status(self) -> ControllerStatus:
        """The plan status as of the last tick."""
        return self._reporter.status

    @property
    def mode(self) -> Holding | TrackingJointPlan | None:
        """The current mode (joint_modes.py), as of the last tick; None before the first."""
        return self._mode

    @property
    def references(self) -> JointReferences | None:
        """What the joints tracked at the last tick (robot-file order)."""
        return None if self._mode is None else self._mode.refs

    def servo_reference(self) -> np.ndarray:
        """[q; v] in the sim's actuator order: the driven joints' references
        as of the last tick (the servo-driven entries are the servos' own)."""
        return self._reference

    def timings(self) -> dict:
        """Wall times of the last ticks [ms] (for benchmarks)."""
        return {"tick_ms": list(self.status.tick_ms)}

    # --- commands --------------------------------------------------------------
    def receive(self, command: Command) -> None:
        """A command (commands.py), handled at the next tick; anything else is a TypeError."""
        self._inbox.append(check_command(command))

    def _handle_commands(self, t: float, q: np.ndarray) -> None:
        reporter = self._reporter
        while self._inbox:
            command = self._inbox.popleft()
            match command:
                case JointTrajectoryCommand():
                    started = reporter.start(
                        t, PlanKind.JOINT_TRAJECTORY, command.plan_id, self._mode.refusal(PlanKind.JOINT_TRAJECTORY),
                        lambda: TrackingJointPlan.start(self._mode, command, self.joints, self._servo, t, q,
                                                        self._start_tolerance))
                    if started is not None:
                        self._mode = started
                case FootstepCommand():
                    reporter.start(t, PlanKind.FOOTSTEPS, command.plan_id, NO_FEET, lambda: None)
                case StopCommand() if command.stop_id and command.stop_id == self.status.stop_id:
                    pass  # a repeat of the stop obeyed last: the status echoes its id already
                case StopCommand():
                    plan_id = self._mode.plan_id
                    self._mode = self._mode.stop(t, q)
                    self.status.stop_id = command.stop_id
                    reporter.report(t, Report(plan_id, plan_status_t.STOPPED, command.reason or "stop command"))
                case LoadChange():
                    pass  # the gripper's servo takes the command; no integral action here to restart
                case RefusedPlan():
                    reporter.report(t, Report(command.plan_id, plan_status_t.FAILED, command.reason, command.code))

    # --- the tick --------------------------------------------------------------
    def tick(self, t: float, x: np.ndarray) -> np.ndarray:
        """One control period from the sim's robot state ``x`` at time ``t``:
        the torques to hold until the next tick (the array is reused)."""
        started = time.perf_counter()
        q, v = x[: self._nq][self._sim_q], x[self._nq:][self._sim_v]
        if self._mode is None:
            self._mode = Holding(JointReferences.hold(q))
        self._handle_commands(t, q)
        progress = self._mode.progress(t)
        ended = self._mode.track(t, q)
        if ended is not None:
            self._mode = ended.next
            self._reporter.report(t, ended.report)
        refs = self._mode.refs
        if self._torques:
            self._inverse_dynamics(refs, q, v)
        n = len(self._act)
        self._reference[:n] = refs.q[self._act]
        self._reference[n:] = refs.v[self._act]
        self._reporter.tick(t, progress)
        self.status.tick_ms.append(1e3 * (time.perf_counter() - started))
        return self._tau

    def _inverse_dynamics(self, refs: JointReferences, q: np.ndarray, v: np.ndarray) -> None:
        """The driven joints' torques for the PD acceleration about the
        references, through the controller's model."""
        plant, context, joints = self.plant, self._context, self.joints
        self._q_plant[joints.q_index] = q
        self._v_plant[joints.v_index] = v
        plant.SetPositionsAndVelocities(context, np.concatenate([self._q_plant, self._v_plant]))
        d = self._driven
        a = np.zeros(len(v))
        a[d] = refs.a[d] + self._kp[d] * (refs.q[d] - q[d]) + self._kd[d] * (refs.v[d] - v[d])
        a_plant = np.zeros(len(self._v_plant))
        a_plant[joints.v_index] = a
        generalized = (plant.CalcMassMatrix(context) @ a_plant + plant.CalcBiasTerm(context)
                       - plant.CalcGravityGeneralizedForces(context))
        tau = np.zeros(len(q))
        tau[d] = np.clip(generalized[joints.v_index[d]], -self._effort[d], self._effort[d])
        self._tau[:] = tau[self._act]


NO_FEET = Refusal(plan_status_t.REASON_REFUSED,
                  "this robot has no feet to walk on; it takes joint plans (joint_trajectory_t) only")
"""Why a footstep plan never starts on a robot that does not balance."""
