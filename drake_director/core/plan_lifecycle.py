"""The life of a plan on the operator side: candidate -> approved ->
committed -> executing -> succeeded / failed / stopped.

All checks before a plan reaches the robot are here, in one place: an
infeasible plan needs an explicit override, a plan made from a state the
robot has since left is refused (replan), so is a commit while the latest
robot state is old (the robot side may be gone), and no plan is committed
twice. A committed plan names the robot session and state time it was
planned from, so the robot can refuse one from another session or an old state.
Approvals and overrides record who and when. The robot's plan-status
messages move committed plans on.
"""

from __future__ import annotations

import enum
import itertools
import random
import threading
import time
from concurrent.futures import Future
from dataclasses import dataclass, field
from typing import Callable

import lcm
import numpy as np

from drake_director.comms.lcm_handle import subscribe
from drake_director.comms.refusals import Refusals
from drake_director.comms.lcmtypes import (footstep_plan_t, joint_trajectory_t, plan_status_t, planner_response_t,
                                     robot_state_t)
from drake_director.config.robot_config import Channels
from drake_director.core.robot_link import check_status

FOOTSTEP_KINDS = ("footsteps", "passage")
"""The planner request kinds answered with footsteps."""


MAX_STATE_AGE = 1.0
"""Seconds past which the latest robot state is too old to commit a plan on."""


class PlanState(enum.Enum):
    CANDIDATE = "candidate"
    APPROVED = "approved"
    COMMITTED = "committed"
    EXECUTING = "executing"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    STOPPED = "stopped"

    @property
    def terminal(self) -> bool:
        return self in (PlanState.SUCCEEDED, PlanState.FAILED, PlanState.STOPPED)


class ReasonCode(enum.Enum):
    """Why a plan ended as it did, for programs (``Plan.reason`` is for
    people): the robot's plan_status_t REASON_* codes, and the operator
    side's own reasons for ending a plan that never ran."""

    NONE = "none"
    REFUSED = "refused"
    """The robot refused the plan after its checks: it never moved (replan)."""
    BUSY = "busy"
    """The robot refused it because another plan runs (stop that one or wait)."""
    UNDECODABLE = "undecodable"
    SHORT_OF_POSTURE = "short of posture"
    """A joint plan ended with its joints short of its last knot (e.g. held by a wheel)."""
    FELL = "fell"
    QP_FAILED = "qp failed"
    STALE = "stale"
    """The robot refused a plan made in another of its sessions, from a state
    too old, or under an id it saw before: it never moved (replan from the current state)."""
    CONTROLLER_LOST = "controller lost"
    """The robot's controller process died or went silent; its joints are held,
    damped (restart the controller, then replan)."""
    OUT_OF_BOUNDS = "out of bounds"
    """The robot refused a plan past its bounds (knots, steps, durations, speeds): it never moved."""
    FOOT_OFF_SURFACE = "foot off surface"
    """A foot landed off its planned foothold; the plan stopped there (refit, plan a recovery step)."""
    OTHER = "other"
    """A code this operator side does not know (a newer robot): read the reason."""
    REJECTED = "rejected"
    """The operator rejected the plan."""
    SUPERSEDED = "superseded"
    """Recommitted as a new plan."""

    @classmethod
    def of(cls, code: int) -> "ReasonCode":
        """The code of a plan_status_t's ``reason_code``."""
        return _REASON_CODES.get(code, cls.OTHER)


_REASON_CODES = {plan_status_t.REASON_NONE: ReasonCode.NONE, plan_status_t.REASON_REFUSED: ReasonCode.REFUSED,
                 plan_status_t.REASON_BUSY: ReasonCode.BUSY, plan_status_t.REASON_UNDECODABLE: ReasonCode.UNDECODABLE,
                 plan_status_t.REASON_SHORT_OF_POSTURE: ReasonCode.SHORT_OF_POSTURE,
                 plan_status_t.REASON_FELL: ReasonCode.FELL, plan_status_t.REASON_QP_FAILED: ReasonCode.QP_FAILED,
                 plan_status_t.REASON_STALE: ReasonCode.STALE,
                 plan_status_t.REASON_CONTROLLER_LOST: ReasonCode.CONTROLLER_LOST,
                 plan_status_t.REASON_OUT_OF_BOUNDS: ReasonCode.OUT_OF_BOUNDS,
                 plan_status_t.REASON_FOOT_OFF_SURFACE: ReasonCode.FOOT_OFF_SURFACE}


class PlanCommitRefused(RuntimeError):
    """Why a plan was not sent to the robot, and what to do instead."""


class PlanOutOfReach(PlanCommitRefused):
    """The planner answered that the robot cannot do this from where it is
    (a turn beyond the arm's range): a shorter motion, or another stance, may do."""


class PlanStartMoved(PlanCommitRefused):
    """The robot moved since the plan was made (its base, or a joint beyond
    the tolerance): the same plan made again from here may be sent."""


@dataclass(frozen=True)
class Check:
    name: str
    violation: float
    tolerance: float

    @property
    def ok(self) -> bool:
        return self.violation <= self.tolerance


@dataclass(frozen=True)
class Approval:
    by: str
    at: float
    override: bool = False


@dataclass
class StartState:
    """The robot state a plan was made from (``utime`` and ``session_id``:
    that state's, which the committed plan carries to the robot)."""

    base_position: np.ndarray
    base_yaw: float
    joints: dict[str, float]
    utime: int = 0
    session_id: int = 0

    @classmethod
    def of(cls, msg: robot_state_t) -> "StartState":
        w, x, y, z = msg.base_quaternion
        yaw = float(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
        return cls(np.array(msg.base_position, float), yaw, dict(zip(msg.joint_name, map(float, msg.joint_position))),
                   int(msg.utime), int(msg.session_id))


@dataclass
class Plan:
    plan_id: int
    kind: str                              # "joint_trajectory" or "footsteps"
    summary: str
    feasible: bool
    checks: list[Check]
    start: StartState | None
    trajectory: joint_trajectory_t | None = None
    footsteps: footstep_plan_t | None = None
    description: str = ""
    state: PlanState = PlanState.CANDIDATE
    approvals: list[Approval] = field(default_factory=list)
    history: list[tuple[PlanState, float, str]] = field(default_factory=list)
    progress: float = 0.0
    reason: str = ""
    reason_code: ReasonCode = ReasonCode.NONE
    """What ``reason`` says, as a code: set when the plan fails or is stopped."""
    steps_remaining: int = 0
    """Footsteps on surfaces planned a few at a time: steps past this plan's to the goal (0: it gets there)."""
    done: Future = field(default_factory=Future, repr=False)

    @property
    def violated(self) -> list[Check]:
        return [c for c in self.checks if not c.ok]

    def feasibility_text(self) -> str:
        if not self.checks:
            return "feasible" if self.feasible else "infeasible"
        lines = [f"{'ok ' if c.ok else 'VIOLATED'} {c.name}: {c.violation:.4g} (tolerance {c.tolerance:.4g})"
                 for c in self.checks]
        return ("feasible" if self.feasible else "INFEASIBLE") + "\n" + "\n".join(lines)

    def duration(self) -> float:
        if self.trajectory is not None and self.trajectory.num_knots:
            return float(self.trajectory.times[-1])
        if self.footsteps is not None:
            return float(sum(self.footsteps.step_duration) + sum(self.footsteps.transfer_duration))
        return 0.0


_STATUS = {plan_status_t.EXECUTING: PlanState.EXECUTING, plan_status_t.SUCCEEDED: PlanState.SUCCEEDED,
           plan_status_t.FAILED: PlanState.FAILED, plan_status_t.STOPPED: PlanState.STOPPED}


class PlanManager:
    """Keeps the plans of one operator instance and sends committed ones.

    ``current_state`` returns the latest robot_state_t (or None before the
    first); it is what commit compares a plan's start with. ``state_age``
    (RobotLink.state_age), when given, says how old that state is: commit
    refuses past ``max_state_age`` s. ``subscribe_status`` False: the plan
    statuses come through ``on_status`` instead (the App's robot link checks
    them once and hands them on, so a bad one is counted once).
    """

    def __init__(self, handle: lcm.LCM, channels: Channels, current_state: Callable[[], robot_state_t | None],
                 *, joint_tolerance: float = 0.05, base_tolerance: float = 0.05, yaw_tolerance: float = 0.05,
                 clock: Callable[[], float] = time.time, state_age: Callable[[], float] | None = None,
                 max_state_age: float = MAX_STATE_AGE, refusals: Refusals | None = None,
                 subscribe_status: bool = True):
        self._handle, self._channels = handle, channels
        self._current_state = current_state
        self._state_age, self.max_state_age = state_age, max_state_age
        self.refusals = refusals if refusals is not None else Refusals()
        self.joint_tolerance, self.base_tolerance, self.yaw_tolerance = joint_tolerance, base_tolerance, yaw_tolerance
        self._clock = clock
        # Ids unique across operator instances sharing one robot.
        self._ids = itertools.count(random.SystemRandom().randrange(1, 2**31) << 20)
        self.plans: dict[int, Plan] = {}
        self._lock = threading.RLock()
        self._listeners: list[Callable[[Plan], None]] = []
        if subscribe_status:
            subscribe(handle, channels.plan_status, self._on_status, self.refusals)

    def connect(self, listener: Callable[[Plan], None]) -> Callable[[], None]:
        self._listeners.append(listener)
        return lambda: self._listeners.remove(listener) if listener in self._listeners else None

    def _move(self, plan: Plan, state: PlanState, note: str = "") -> None:
        plan.state = state
        plan.history.append((state, self._clock(), note))
        if state.terminal and not plan.done.done():
            plan.done.set_result(plan)
        for listener in list(self._listeners):
            listener(plan)

    # -- candidates ----------------------------------------------------------------
    def add_response(self, response: planner_response_t, start: robot_state_t | None,
                     description: str = "") -> Plan:
        """A planner's answer becomes a candidate plan (``start``: the state
        it was planned from). A response without a plan is an error."""
        if not response.ok:
            kind = PlanOutOfReach if response.reason == planner_response_t.REASON_OUT_OF_REACH else PlanCommitRefused
            raise kind(f"the planner could not plan {description or response.kind}: {response.error}")
        checks = [Check(n, float(v), float(t)) for n, v, t in
                  zip(response.check_name, response.check_violation, response.check_tolerance)]
        is_steps = response.kind in FOOTSTEP_KINDS
        plan = Plan(next(self._ids), "footsteps" if is_steps else "joint_trajectory", response.summary,
                    bool(response.feasible), checks, StartState.of(start) if start is not None else None,
                    trajectory=None if is_steps else response.trajectory,
                    footsteps=response.footsteps if is_steps else None, description=description or response.kind,
                    steps_remaining=int(response.steps_remaining) if is_steps else 0)
        return self.add(plan)

    def add(self, plan: Plan) -> Plan:
        with self._lock:
            if plan.plan_id in self.plans:
                raise PlanCommitRefused(f"plan {plan.plan_id} is already known")
            self.plans[plan.plan_id] = plan
        self._move(plan, PlanState.CANDIDATE)
        return plan

    def get(self, plan_id: int) -> Plan:
        try:
            return self.plans[plan_id]
        except KeyError:
            raise PlanCommitRefused(f"no plan {plan_id}; known plans: {', '.join(map(str, self.plans)) or 'none'}") from None

    # -- approval and commit ---------------------------------------------------------
    def approve(self, plan: Plan, by: str) -> Plan:
        with self._lock:
            if plan.state is not PlanState.CANDIDATE:
                raise PlanCommitRefused(f"plan {plan.plan_id} is {plan.state.value}; only a candidate can be approved")
            plan.approvals.append(Approval(by, self._clock()))
            self._move(plan, PlanState.APPROVED, f"approved by {by}")
        return plan

    def reject(self, plan: Plan, by: str, reason: str = "rejected") -> Plan:
        with self._lock:
            if plan.state not in (PlanState.CANDIDATE, PlanState.APPROVED):
                raise PlanCommitRefused(f"plan {plan.plan_id} is {plan.state.value}; it can no longer be rejected")
            plan.reason, plan.reason_code = f"{reason} by {by}", ReasonCode.REJECTED
            self._move(plan, PlanState.FAILED, plan.reason)
        return plan

    def commit(self, plan: Plan, by: str, *, override_infeasible: bool = False) -> Plan:
        """Sends an approved plan to the robot, after the checks above."""
        with self._lock:
            if plan.state is PlanState.CANDIDATE:
                raise PlanCommitRefused(f"plan {plan.plan_id} ({plan.description}) is not approved; approve it first")
            if plan.state is not PlanState.APPROVED:
                raise PlanCommitRefused(f"plan {plan.plan_id} ({plan.description}) was already {plan.state.value}; "
                                        f"a plan is committed once: plan again")
            if not plan.feasible and not override_infeasible:
                violated = ", ".join(f"{c.name} by {c.violation:.3g}" for c in plan.violated) or plan.summary
                raise PlanCommitRefused(f"plan {plan.plan_id} ({plan.description}) is infeasible ({violated}); "
                                        f"replan, or commit with the override")
            state = self._check_start(plan)
            if override_infeasible and not plan.feasible:
                plan.approvals.append(Approval(by, self._clock(), override=True))
            msg = plan.footsteps if plan.kind == "footsteps" else plan.trajectory
            msg.plan_id, msg.utime = plan.plan_id, int(self._clock() * 1e6)
            # The state it was planned from; without a start, the state it is committed on.
            msg.session_id, msg.state_utime = ((plan.start.session_id, plan.start.utime) if plan.start is not None
                                               else (int(state.session_id), int(state.utime)))
            self._handle.publish(self._channels.footsteps if plan.kind == "footsteps" else self._channels.plan,
                                 msg.encode())
            self._move(plan, PlanState.COMMITTED, f"committed by {by}")
        return plan

    def recommit(self, plan: Plan, by: str) -> Plan:
        """Sends a committed plan again, when the robot never reported on it
        (a lost message): as a new plan with a new id, so that nothing is
        ever committed twice. The old plan ends as failed (superseded)."""
        with self._lock:
            if plan.state not in (PlanState.COMMITTED, PlanState.EXECUTING):
                raise PlanCommitRefused(f"plan {plan.plan_id} is {plan.state.value}; only a committed plan that "
                                        f"has not finished can be recommitted")
            copy = Plan(next(self._ids), plan.kind, plan.summary, plan.feasible, list(plan.checks), plan.start,
                        trajectory=plan.trajectory, footsteps=plan.footsteps,
                        description=f"{plan.description} (recommitted)")
            self.add(copy)
            copy.approvals = [*plan.approvals, Approval(by, self._clock())]
            self._move(copy, PlanState.APPROVED, f"recommit approved by {by}")
            plan.reason, plan.reason_code = f"superseded by plan {copy.plan_id}", ReasonCode.SUPERSEDED
            self._move(plan, PlanState.FAILED, plan.reason)
        return self.commit(copy, by, override_infeasible=not copy.feasible)

    def _check_start(self, plan: Plan) -> robot_state_t:
        """The current state, once it is fresh and the plan starts from it."""
        state = self._current_state()
        if state is None:
            raise PlanCommitRefused("no robot state received yet: is the robot (or sim) running?")
        where = f"plan {plan.plan_id} ({plan.description})"
        age = self._state_age() if self._state_age is not None else 0.0
        if age > self.max_state_age:
            raise PlanCommitRefused(f"{where} not sent: the latest robot state is {age:.1f} s old: is the robot "
                                    f"side running? commit again when it updates")
        now = StartState.of(state)
        if plan.start is not None:
            moved = float(np.linalg.norm(now.base_position[:2] - plan.start.base_position[:2]))
            turned = abs((now.base_yaw - plan.start.base_yaw + np.pi) % (2 * np.pi) - np.pi)
            if moved > self.base_tolerance or turned > self.yaw_tolerance:
                raise PlanStartMoved(f"{where} was made with the robot {moved:.3f} m and {turned:.3f} rad from "
                                        f"where it is now; replan from the current state")
        if plan.trajectory is not None and plan.trajectory.num_knots:
            worst, name = 0.0, ""
            for j, joint in enumerate(plan.trajectory.joint_name):
                if joint in now.joints:
                    error = abs(plan.trajectory.positions[0][j] - now.joints[joint])
                    if error > worst:
                        worst, name = error, joint
            if worst > self.joint_tolerance:
                raise PlanStartMoved(f"{where} starts {worst:.3f} rad from the current {name} (tolerance "
                                        f"{self.joint_tolerance:g}); replan from the current state")
        return state

    # -- the robot's reports -----------------------------------------------------------
    def _on_status(self, data: bytes) -> None:
        msg = plan_status_t.decode(data)
        check_status(msg)  # raises Refused, which the subscription counts
        self.on_status(msg)

    def on_status(self, msg: plan_status_t) -> None:
        """Moves the plan ``msg`` is about on (a status already checked)."""
        plan = self.plans.get(msg.plan_id)
        if plan is None or plan.state.terminal or plan.state in (PlanState.CANDIDATE, PlanState.APPROVED):
            return
        state = _STATUS.get(msg.status)
        if state is None:
            return
        with self._lock:
            plan.progress = float(msg.progress)
            if state is PlanState.SUCCEEDED:
                plan.progress = 1.0
            if state is not plan.state or state is PlanState.EXECUTING:
                if state in (PlanState.FAILED, PlanState.STOPPED):
                    plan.reason, plan.reason_code = msg.reason, ReasonCode.of(msg.reason_code)
                if state is not plan.state:
                    self._move(plan, state, msg.reason)
                else:
                    for listener in list(self._listeners):
                        listener(plan)


__all__ = ["Approval", "Check", "Plan", "PlanCommitRefused", "PlanManager", "PlanOutOfReach", "PlanStartMoved",
           "PlanState", "ReasonCode",
           "StartState"]
