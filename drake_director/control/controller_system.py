"""The robot-side controllers in the sim Diagram.

ControllerSystem is what every controller's LeafSystem shares: the robot's
state in, torques out, the robot's command channels screened (decoded,
checked for freshness and bounds, refused and reported: command_screen.py)
and handed to the controller typed, the wall time of its ticks.
WholeBodyController is the balance controller's: each tick's torques apply
the robot's control delay (one plant step) after the state they answer, and
the controller itself (controller.py) runs either in the sim's own process
or, by default, in a process of its own (controller_process.py), where it
computes while the plant takes that step; the motion is the same either
way. A controller process that dies or goes silent is a safe stop, not a
crash: the joints get a damped hold (safe_hold.py), the running plan fails
with the reason, the status says the controller is lost, and a "restart"
on the controller-command channel starts a new one. The joint controller's
system (joint_controller_system.py) is the other kind.
"""

from __future__ import annotations

import logging
import subprocess
import time
from dataclasses import dataclass

import lcm
import numpy as np
from pydrake.systems.framework import Context, DiscreteValues, EventStatus, LeafSystem

from drake_director.comms.lcm_handle import subscribe
from drake_director.comms.lcmtypes import controller_command_t, plan_status_t
from drake_director.comms.refusals import Refusals, Refused
from drake_director.config.robot_config import RobotConfig
from drake_director.control.command_decoding import decoded
from drake_director.control.command_screen import CommandBounds, CommandScreen
from drake_director.control.commands import (Command, FootstepCommand, JointTrajectoryCommand, RefusedPlan,
                                             StopCommand)
from drake_director.control.controller import BalanceController
from drake_director.control.controller_process import ControllerLost, ControllerProcess
from drake_director.control.joint_controller import gripper_joints
from drake_director.control.modes import Report
from drake_director.control.plan_reports import ControllerStatus, PlanReporter
from drake_director.control.safe_hold import DampedHold
from drake_director.control.wall_account import ControllerLoad, WallAccount
from drake_director.robot.joint_map import JointMap

_log = logging.getLogger(__name__)

REFUSAL_REPORT_GAP = 0.05
"""Wall seconds between two reports of refusals that name no plan (a storm of bad bytes is not a storm of statuses)."""
PLAN_REFUSALS_PER_TICK = 5
"""Refused plans reported per control tick; the rest are only counted (a storm of bogus plans must not slow
the controller's tick, and a real sender sends one plan at a time)."""


@dataclass(frozen=True)
class ControllerHealth:
    """What the sim status says about the controller."""

    ok: bool = True
    problem: str = ""
    restarts: int = 0


class ControllerSystem(LeafSystem):
    """Input ``state``: the robot instance's [q; v] in the sim. Output
    ``actuation``: torques in the sim instance's actuator order, held in
    discrete state between ticks. Messages on the robot's command channels
    (``handle``; None: no LCM) are screened here (``screen``: plans of
    session ``session_id`` within ``bounds``; refusals counted in
    ``refusals``) and handed to the controller typed, as ``receive`` hands
    them. ``account``, when given, gets the wall time the sim waits for
    torques (``controller_wait``); ``load()`` tells the controller's own work.

    Subclasses set ``_runner`` (what ticks: the controller, or its
    process), ``core`` (the controller when it runs in this process, else
    None) and ``period`` (s of sim time per tick), and declare their tick
    events; ``_tick`` is the tick of a controller in this process."""

    def __init__(self, robot: RobotConfig, sim_joints: JointMap, handle: lcm.LCM | None,
                 account: WallAccount | None, *, session_id: int = 0, refusals: Refusals | None = None,
                 bounds: CommandBounds | None = None):
        super().__init__()
        self._robot = robot
        self._handle = handle
        self._account = account or WallAccount()
        self._load = ControllerLoad()
        """In this process: the ticks computed and their time."""
        self._max_tick = 0.0
        self._runner = None
        self.core = None
        self.period = 0.0
        self.refusals = refusals if refusals is not None else Refusals()
        self.screen = CommandScreen(robot.channels, session_id, self.refusals, self._report_refusal, bounds)
        self._last_refusal_report = -np.inf
        self._refusals_tick, self._refusals_reported = -1.0, 0
        nx = sim_joints.num_positions + sim_joints.num_velocities
        self._state = self.DeclareVectorInputPort("state", nx)
        self._tau = self.DeclareDiscreteState(len(sim_joints.actuated))
        self.DeclareStateOutputPort("actuation", self._tau)
        if handle is not None:  # commands are screened and decoded here: the controller takes them typed
            for channel in self.screen.channel_names:
                subscribe(handle, channel, lambda data, channel=channel: self._on_message(channel, data),
                          self.refusals)

    def _on_message(self, channel: str, data: bytes) -> None:
        command = self.screen.screen(channel, data)
        if command is not None:
            self.receive(command)

    def receive(self, command: Command) -> None:
        """A typed command, as if it had come over LCM (for callers without
        LCM, and tests); TypeError for anything else."""
        self._runner.receive(command)

    def _report_refusal(self, plan_id: int, reason: str, code: int) -> None:
        """A screened-out message, to the controller to report: its plan fails at once (at most
        PLAN_REFUSALS_PER_TICK a tick; those naming no plan, at most every REFUSAL_REPORT_GAP)."""
        now = time.monotonic()
        if plan_id < 0:
            if now - self._last_refusal_report < REFUSAL_REPORT_GAP:
                return
            self._last_refusal_report = now
        if self._refusals_tick != self.screen.now:
            self._refusals_tick, self._refusals_reported = self.screen.now, 0
        if self._refusals_reported >= PLAN_REFUSALS_PER_TICK:
            return
        self._refusals_reported += 1
        self.receive(RefusedPlan(plan_id, reason, code))

    def health(self) -> ControllerHealth:
        """Whether the controller is there to answer (the sim status reports it)."""
        return ControllerHealth()

    @property
    def status(self) -> ControllerStatus:
        """The plan status as of the last tick."""
        return self._runner.status

    def timings(self) -> dict:
        """The controller's timings (see its ``timings``)."""
        return self._runner.timings()

    @property
    def process(self) -> subprocess.Popen | None:
        """The controller's own process (None when it runs in the sim's)."""
        return None if self.core is not None else self._runner.process

    def load(self) -> ControllerLoad:
        """The ticks so far, the seconds spent computing them and (in its own
        process) the seconds that process waited for a core."""
        return self._runner.load() if self.core is None else ControllerLoad(**vars(self._load))

    def take_max_tick(self) -> float:
        """The longest tick [s] of the controller's own work since the last call (the sim status's)."""
        if self.core is None:
            return self._runner.take_max_tick()
        longest, self._max_tick = self._max_tick, 0.0
        return longest

    def wait_until_started(self) -> None:
        """Returns once the controller is ready to tick (its process, if it
        has one, takes about a second to start; the first tick waits too)."""
        if self.core is None:
            self._runner.wait_until_started()

    def close(self) -> None:
        """Ends the controller's process, if it has one; otherwise it ends
        with the sim's process. (A Diagram of Python systems is never
        garbage: Drake's C++ side holds their event callbacks, which the
        collector cannot see.)"""
        if self.core is None:
            self._runner.close()

    def _tick(self, context: Context, discrete_state: DiscreteValues) -> EventStatus:
        x = self._state.Eval(context)
        self.screen.now = context.get_time()
        started = time.perf_counter()
        tau = self._runner.tick(context.get_time(), x)
        elapsed = time.perf_counter() - started
        self._account.add("controller_wait", elapsed)
        if self.core is not None:
            self._load.ticks += 1
            self._load.busy += elapsed
            self._max_tick = max(self._max_tick, elapsed)
        discrete_state.get_mutable_vector(self._tau).SetFromVector(np.asarray(tau))
        return EventStatus.Succeeded()


class WholeBodyController(ControllerSystem):
    """The balance controller (controller.py): torques in the sim instance's
    actuator order, zero for the servo-driven gripper joints.

    ``own_process`` runs the controller in a child process (see
    controller_process.py); ``core`` is then None and ``status`` and
    ``timings()`` ask the child. The robot's ``balance.control_delay``
    applies each tick's torques that long after the state they answer, as a
    real robot's controller answers after its sensors: in its own process the
    controller computes meanwhile, while the plant takes its next step.

    A child that dies, or is stopped or hangs (controller_process.py's
    SILENT_TICKS and HANG_AFTER), is lost: the joints get a DampedHold
    (``hold``: the joints' inertias and the plant's step, its gains' bounds), the
    running plan fails with REASON_CONTROLLER_LOST, the plan status (every
    STATUS_PERIOD) and ``health()`` say so, plans are refused, stops are
    confirmed, and ``restart()`` (or "restart" on the controller-command
    channel) starts a new child, which stands the robot from where it is."""

    def __init__(
        self,
        robot: RobotConfig,
        sim_joints: JointMap,
        handle: lcm.LCM | None,
        *,
        solver: str = "proxqp",
        equality_first: bool = True,
        start_tolerance: float = 0.1,
        own_process: bool = True,
        account: WallAccount | None = None,
        session_id: int = 0,
        refusals: Refusals | None = None,
        bounds: CommandBounds | None = None,
        hold: tuple[np.ndarray, float] | None = None,
    ):
        super().__init__(robot, sim_joints, handle, account, session_id=session_id, refusals=refusals,
                         bounds=bounds)
        period, delay = robot.balance.control_period, robot.balance.control_delay
        self.period = period
        self._sim_joints = sim_joints
        self._publish = self._forward if handle is not None else None
        self._options = dict(solver=solver, equality_first=equality_first, start_tolerance=start_tolerance)
        self.core: BalanceController | None = None
        if own_process:
            self._runner = ControllerProcess(robot, sim_joints, self._publish, **self._options)
        else:
            self._runner = self.core = BalanceController(robot, sim_joints, self._publish, **self._options)
        self._last_status: bytes | None = None
        """The last plan status the controller published (what a lost controller was doing)."""
        inertia, time_step = hold if hold is not None else (np.full(len(sim_joints.actuated), 0.01), 1e-3)
        self._hold = DampedHold(sim_joints, gripper_joints(robot), inertia, time_step)
        self._lost: str | None = None
        self._lost_load = ControllerLoad()
        self._fallback = PlanReporter(robot.channels.plan_status, handle.publish if handle is not None else None)
        self._restarting: ControllerProcess | None = None
        self._restart_wanted = False
        self._restarts = 0
        if handle is not None:
            subscribe(handle, robot.channels.controller_command, self._on_controller_command, self.refusals)
        if delay == 0.0:
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._tick_or_hold)
        else:
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._send)
            self.DeclarePeriodicDiscreteUpdateEvent(period, delay, self._collect)
        self._computed: np.ndarray | None = None
        """In this process, with a delay: the torques computed, not yet applied."""

    # --- health, loss and restart ----------------------------------------------
    def health(self) -> ControllerHealth:
        return ControllerHealth(self._lost is None, self._lost or "", self._restarts)

    def restart(self) -> None:
        """Starts a new controller process at the next tick, if the controller is lost."""
        if self._lost is None:
            raise RuntimeError("the controller is running; restart is for a controller that was lost")
        self._restart_wanted = True

    def _on_controller_command(self, data: bytes) -> None:
        msg = decoded("controller command", data, controller_command_t.decode)
        if msg.command != "restart":
            raise Refused(f"unknown controller command '{msg.command}'; the robot takes 'restart'")
        try:
            self.restart()
        except RuntimeError as e:
            raise Refused(str(e)) from None

    def _forward(self, channel: str, data: bytes) -> None:
        """The controller's messages out, the last plan status kept."""
        if channel == self._robot.channels.plan_status:
            self._last_status = data
        self._handle.publish(channel, data)

    def _lose(self, t: float, x: np.ndarray, problem: str) -> None:
        """The controller is gone: damped hold, the running plan failed."""
        _log.error("%s; holding the joints, damped", problem)
        self._lost = problem
        self._lost_load = self._runner.load()
        self._runner.abandon()
        self._hold.start(x)
        last = plan_status_t.decode(self._last_status) if self._last_status is not None else plan_status_t()
        running = last.status == plan_status_t.EXECUTING
        st = self._fallback.status
        st.plan_type, st.progress, st.stop_id, st.controller_ok = last.plan_type, last.progress, last.stop_id, False
        self._fallback.report(t, Report(last.plan_id if running else -1, plan_status_t.FAILED,
                                        f"{problem}; the joints are held, damped: restart the controller",
                                        plan_status_t.REASON_CONTROLLER_LOST))

    def _while_lost(self, t: float) -> None:
        """Each tick while lost: the status, and a restart under way."""
        self._fallback.tick(t, None)
        if self._restart_wanted and self._restarting is None:
            self._restart_wanted = False
            _log.warning("restarting the balance controller's process")
            self._restarting = ControllerProcess(self._robot, self._sim_joints, self._publish, **self._options)
        if self._restarting is not None:
            try:
                ready = self._restarting.ready()
            except RuntimeError as e:
                self._restarting.abandon()
                self._restarting, self._lost = None, f"the restarted controller failed: {e}"
                return
            if ready:
                self._runner, self._restarting, self._lost = self._restarting, None, None
                self._restarts += 1
                self._hold.stop()
                _log.warning("the balance controller's process is back (restart %d)", self._restarts)

    def receive(self, command: Command) -> None:
        if self._lost is None:
            return super().receive(command)
        t, st = self.screen.now, self._fallback.status
        if isinstance(command, StopCommand):  # the joints are held already: confirm it
            st.stop_id = command.stop_id
            self._fallback.report(t, Report(st.plan_id, st.status, st.reason, st.reason_code))
        elif isinstance(command, (JointTrajectoryCommand, FootstepCommand)):
            self._fallback.report(t, Report(command.plan_id, plan_status_t.FAILED,
                                            f"the controller is lost ({self._lost}): restart it, then plan again",
                                            plan_status_t.REASON_CONTROLLER_LOST))
        elif isinstance(command, RefusedPlan):
            self._fallback.report(t, Report(command.plan_id, plan_status_t.FAILED, command.reason, command.code))

    @property
    def status(self) -> ControllerStatus:
        return self._fallback.status if self._lost is not None else self._runner.status

    def timings(self) -> dict:
        return {"tick_ms": [], "solve_ms": [], "shortcuts": 0, "calls": 0} if self._lost else self._runner.timings()

    def load(self) -> ControllerLoad:
        return self._lost_load if self._lost is not None else super().load()

    def take_max_tick(self) -> float:
        return 0.0 if self._lost is not None else super().take_max_tick()

    def close(self) -> None:
        if self._restarting is not None:
            self._restarting.close()
        if self._lost is None:
            super().close()

    # --- the ticks -------------------------------------------------------------
    def _held(self, context: Context, discrete_state: DiscreteValues) -> EventStatus:
        x = self._state.Eval(context)
        discrete_state.get_mutable_vector(self._tau).SetFromVector(self._hold.torques(x))
        return EventStatus.Succeeded()

    def _tick_or_hold(self, context: Context, discrete_state: DiscreteValues) -> EventStatus:
        """With no delay: one tick, or the hold."""
        t = self.screen.now = context.get_time()
        if self._lost is None:
            try:
                return self._tick(context, discrete_state)
            except ControllerLost as e:
                self._lose(t, self._state.Eval(context), str(e))
        self._while_lost(t)
        return self._held(context, discrete_state)

    def _send(self, context: Context, discrete_state: DiscreteValues) -> EventStatus:
        """With a delay: the tick starts from this state (the torques held)."""
        t = self.screen.now = context.get_time()
        if self._lost is not None:
            self._while_lost(t)
            return EventStatus.Succeeded()
        if self.core is None:
            try:
                self._runner.send(t, self._state.Eval(context))
            except ControllerLost as e:
                self._lose(t, self._state.Eval(context), str(e))
        else:
            x = self._state.Eval(context)
            started = time.perf_counter()
            self._computed = self.core.tick(t, x).copy()
            elapsed = time.perf_counter() - started
            self._account.add("controller_wait", elapsed)
            self._load.ticks += 1
            self._load.busy += elapsed
            self._max_tick = max(self._max_tick, elapsed)
        return EventStatus.Succeeded()

    def _collect(self, context: Context, discrete_state: DiscreteValues) -> EventStatus:
        """With a delay: the tick's torques apply from now."""
        if self._lost is not None:
            return self._held(context, discrete_state)
        if self.core is None:
            started = time.perf_counter()
            try:
                tau = self._runner.collect()
            except ControllerLost as e:
                self._lose(context.get_time(), self._state.Eval(context), str(e))
                return self._held(context, discrete_state)
            self._account.add("controller_wait", time.perf_counter() - started)
        else:
            tau, self._computed = self._computed, None
        if tau is not None:  # (None: the sim started between a tick and its torques; hold them)
            discrete_state.get_mutable_vector(self._tau).SetFromVector(np.asarray(tau))
        return EventStatus.Succeeded()
