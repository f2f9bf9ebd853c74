"""The robot-side balance controller: what it does each control tick.

Every control period it reads the robot's state, lets its current mode
(modes.py: standing, tracking a joint plan, walking, landing after a stop,
fallen) set what the QP tracks, solves the whole-body QP and gives the
torques to hold until the next tick. Commands come in typed
(commands.py; the system around it decodes the LCM bytes) and the plan
status goes out on LCM; a plan is checked whole before it moves the robot.
If the QP fails, the last torques are held briefly and then the joints are
damped, and the failure is reported, never raised.

This is plain Python, not a Drake system: controller_system.py wraps it in
the sim Diagram's LeafSystem, either in the sim's own process or in a
process of its own (controller_process.py).
"""

from __future__ import annotations

import collections
import logging
import time
from typing import Callable

import numpy as np

from drake_director.comms.lcmtypes import plan_status_t
from drake_director.config.robot_config import RobotConfig
from drake_director.control.commands import (
    Command,
    FootstepCommand,
    JointTrajectoryCommand,
    LoadChange,
    RefusedPlan,
    StopCommand,
    check_command,
)
from drake_director.control.modes import (
    ControlModel,
    Fallen,
    Mode,
    PlanKind,
    Report,
    Standing,
    TrackingPlan,
    Walking,
)
from drake_director.control.plan_reports import ControllerStatus, PlanReporter, Publish
from drake_director.control.qp_solvers import QpSolveError
from drake_director.control.whole_body_qp import BalanceReferences, WholeBodyQp
from drake_director.robot.joint_map import JointMap

_log = logging.getLogger(__name__)

HOLD_TICKS = 25
"""Ticks the last torques are held after a QP failure before damping."""
FALL_CHECK_PERIOD = 0.02
"""How often [s of sim time] the controller looks for a fall."""
FALLEN_HEIGHT = 0.6
"""The robot is down when its base is below this share of its standing height above the feet."""


class BalanceController:
    """The controller's state and its tick. ``tick`` takes the sim's robot
    state [q; v] and returns torques in the sim instance's actuator order
    (zero for the servo-driven gripper joints); typed commands come in
    through ``receive`` and the plan status goes out through ``publish``
    (channel, bytes), None for no LCM."""

    def __init__(
        self,
        robot: RobotConfig,
        sim_joints: JointMap,
        publish: Publish | None,
        *,
        solver: str = "proxqp",
        equality_first: bool = True,
        start_tolerance: float = 0.1,
    ):
        self.robot = robot
        self.qp = WholeBodyQp(robot, solver, equality_first)
        self._reporter = PlanReporter(robot.channels.plan_status, publish)
        self._model = ControlModel.of(robot, self.qp, start_tolerance)
        self._mode: Mode | None = None
        """None until the first tick, which sets the robot standing where it is."""
        ctrl = self.qp.joints
        nq, nv = sim_joints.num_positions, sim_joints.num_velocities
        self._nq = nq
        self.state_size = nq + nv
        nu = len(sim_joints.actuated)
        # Map controller actuators (model order) onto the sim's actuator order;
        # the gripper actuators, absent from the controller's model, get zero.
        ctrl_index = {n: i for i, n in enumerate(ctrl.actuated)}
        self._to_sim = np.array([ctrl_index.get(n, -1) for n in sim_joints.actuated])
        self._servo_mask = self._to_sim < 0
        self._to_sim[self._servo_mask] = 0
        # Robot-file joints the controller models, as indices into the sim's and its own state.
        sim_index = sim_joints.index
        shared = [sim_index[n] for n in ctrl.names]
        self._sim_q = sim_joints.q_index[shared]
        self._sim_v = sim_joints.v_index[shared]
        self._ctrl_q, self._ctrl_v = ctrl.q_index, ctrl.v_index
        self._q = np.zeros(self.qp.plant.num_positions())
        self._v = np.zeros(self.qp.nv)
        self._tau = np.zeros(nu)
        """The torques last given: held while the QP fails."""
        self._inbox: collections.deque[Command] = collections.deque()
        self._failures = 0
        self._standing_height: float | None = None
        self._next_fall_check = 0.0

    # --- what tests and tools read ------------------------------------------------
    @property
    def status(self) -> ControllerStatus:
        """The plan status as of the last tick."""
        return self._reporter.status

    @property
    def mode(self) -> Mode | None:
        """The current mode (modes.py), as of the last tick; None before the first."""
        return self._mode

    @property
    def references(self) -> BalanceReferences | None:
        """What the QP tracked at the last tick (the current mode's
        references; None before the first tick): ``qp.solve(references)``
        solves that tick's QP again, e.g. to look at its contact forces."""
        return None if self._mode is None else self._mode.refs

    # --- state mapping ---------------------------------------------------------
    def _set_model_state(self, x: np.ndarray) -> np.ndarray:
        """Copies the sim's robot state into the controller's model; returns
        the joint positions in robot-file order."""
        q_sim, v_sim = x[: self._nq], x[self._nq:]
        q = self._q
        v = self._v
        q[:7], v[:6] = q_sim[:7], v_sim[:6]
        q[self._ctrl_q] = q_sim[self._sim_q]
        v[self._ctrl_v] = v_sim[self._sim_v]
        self.qp.set_state(q, v)
        return q[self._ctrl_q]

    # --- commands --------------------------------------------------------------
    def receive(self, command: Command) -> None:
        """A command (commands.py), handled at the next tick; anything else
        is a TypeError."""
        self._inbox.append(check_command(command))

    def _handle_commands(self, t: float, q_joints: np.ndarray) -> None:
        model, reporter = self._model, self._reporter
        while self._inbox:
            command = self._inbox.popleft()
            match command:
                case JointTrajectoryCommand():
                    self._start(t, PlanKind.JOINT_TRAJECTORY, command.plan_id,
                                lambda: TrackingPlan.start(model, self._mode, command, t, q_joints))
                case FootstepCommand():
                    self._start(t, PlanKind.FOOTSTEPS, command.plan_id,
                                lambda: Walking.start(model, self._mode, command, t))
                case StopCommand() if command.stop_id and command.stop_id == self.status.stop_id:
                    pass  # a repeat of the stop obeyed last: the status echoes its id already
                case StopCommand():
                    plan_id = self._mode.plan_id
                    self._mode = self._mode.stop(model, t, q_joints)
                    self.status.stop_id = command.stop_id
                    reporter.report(t, Report(plan_id, plan_status_t.STOPPED, command.reason or "stop command"))
                case LoadChange():
                    self._mode.load_changed()
                case RefusedPlan():
                    reporter.report(t, Report(command.plan_id, plan_status_t.FAILED, command.reason, command.code))

    def _start(self, t: float, kind: PlanKind, plan_id: int, start: Callable[[], Mode]) -> None:
        """A new plan: refused by the current mode or by its own checks, or
        started. Either way the status channel says so."""
        mode = self._reporter.start(t, kind, plan_id, self._mode.refusal(kind), start)
        if mode is not None:
            self._mode = mode

    # --- the tick --------------------------------------------------------------
    def tick(self, t: float, x: np.ndarray) -> np.ndarray:
        """One control period from the sim's robot state ``x`` at time ``t``:
        the torques to hold until the next tick (the array is reused)."""
        q_joints = self._set_model_state(x)
        if self._mode is None:
            self._mode = Standing.start(self._model, q_joints)
        self._handle_commands(t, q_joints)
        if t >= self._next_fall_check:  # a fall takes far longer than this period
            self._next_fall_check = t + FALL_CHECK_PERIOD - 1e-9
            self._check_fallen(t)
        self._track(t, q_joints)
        self._solve()
        self._reporter.tick(t, None)  # the progress went in before the mode tracked (_track)
        return self._tau

    def _track(self, t: float, q_joints: np.ndarray) -> None:
        """The mode sets this tick's references; it may end, and say so. A
        plan that ends reports its progress at this tick."""
        mode = self._mode
        progress = mode.progress(t)
        if progress is not None:
            self.status.progress = progress
        ended = mode.track(self._model, t, q_joints)
        if ended is not None:
            self._mode = ended.next
            if ended.report is not None:
                self._reporter.report(t, ended.report)

    def _check_fallen(self, t: float) -> None:
        """A base far below its standing height above the feet means a fall:
        the running plan fails and the status says so; back up, the robot
        stands again."""
        qp = self.qp
        height = qp.frame_pose(qp.base).translation()[2] - min(
            X.translation()[2] for X in self._model.soles().values())
        if self._standing_height is None:
            self._standing_height = height
        fallen = height < FALLEN_HEIGHT * self._standing_height
        mode = self._mode
        if fallen and not isinstance(mode, Fallen):
            self._mode = mode.fall(self._model)
            self.status.controller_ok = False
            self._reporter.report(t, Report(mode.plan_id, plan_status_t.FAILED,
                                            f"the robot fell (base {height:.2f} m above its feet); "
                                            "help it up or reset the sim",
                                            plan_status_t.REASON_FELL))
        elif not fallen and isinstance(mode, Fallen):
            self._mode = mode.recover()

    def _solve(self) -> None:
        start = time.perf_counter()
        try:
            result = self.qp.solve(self._mode.refs)
        except QpSolveError as e:
            self._failures += 1
            if self.status.controller_ok:
                _log.error("balance QP failed: %s", e)
            self.status.controller_ok = False
            self.status.reason = f"balance QP failed: {e}"
            self.status.reason_code = plan_status_t.REASON_QP_FAILED
            if self._failures > HOLD_TICKS:
                v = self.qp.plant.GetVelocities(self.qp.context)
                damp = -5.0 * v[self.qp.actuated_rows]
                self._tau[:] = np.clip(damp, -self.qp.effort_limit, self.qp.effort_limit)[self._to_sim]
            return
        self.status.tick_ms.append(1e3 * (time.perf_counter() - start))
        if not self.status.controller_ok and not isinstance(self._mode, Fallen):
            self.status.controller_ok = True
            self.status.reason = ""
            self.status.reason_code = plan_status_t.REASON_NONE
        self._failures = 0
        tau = self._tau
        tau[:] = result.torque[self._to_sim]
        tau[self._servo_mask] = 0.0

    def timings(self) -> dict:
        """Wall times of the last QP ticks and solver calls [ms], and how many
        solves (of every stance) the equality-constrained shortcut answered
        (for benchmarks; 0 of 0 with the shortcut off)."""
        solvers = self.qp.solvers
        return {"tick_ms": list(self.status.tick_ms), "solve_ms": list(self.qp.solve_ms),
                "shortcuts": sum(getattr(s, "shortcuts", 0) for s in solvers),
                "calls": sum(getattr(s, "calls", 0) for s in solvers)}
