"""What stands between the command channels and a controller: every
message is decoded, checked for freshness and bounds, and either handed on
typed or refused, counted and reported.

A robot takes commands from processes it cannot trust to be well: a peer on
another host, an operator instance that saw another run of the robot, a log
replayed at it. So a plan must come from this session of the robot (its
``session_id``: a replayed log's plans name another), be planned from a
state that is neither older than ``max_plan_age`` nor from the future, carry
a plan id never received before, and stay within the bounds below. A stop is
always obeyed (stopping is safe), and echoes its id once obeyed. Each refusal
is counted per channel (the sim status reports them) and reported on the
plan-status channel for the plan it names, so its sender's plan fails at once.
"""

from __future__ import annotations

import collections
from dataclasses import dataclass
from typing import Callable


from drake_director.comms.lcmtypes import footstep_plan_t, joint_trajectory_t, plan_status_t
from drake_director.comms.refusals import Refusals, Refused
from drake_director.config.robot_config import Channels
from drake_director.control.command_decoding import (
    decode_gripper,
    decode_stop,
    decoded,
    footstep_command,
    joint_trajectory_command,
)
from drake_director.control.commands import Command

PLAN_IDS_KEPT = 10_000
"""Plan ids remembered (a session's plans number far fewer)."""
FUTURE_SLACK = 0.05
"""How far [s] a plan's state may be ahead of the controller's last tick (the state went out before the tick)."""


@dataclass(frozen=True)
class CommandBounds:
    """What the robot refuses before any plan check: nothing past these is a
    plan anyone meant. (The controllers' own checks then hold a plan to
    what the robot can do: finite values, joint limits and speeds, the
    robot file's step limits and shortest steps.)"""

    max_knots: int = 5000
    max_plan_duration: float = 600.0
    """s, of a joint plan or a walk."""
    max_steps: int = 100
    max_step_duration: float = 10.0
    """s, of one swing."""
    max_transfer_duration: float = 10.0
    """s, of one weight shift."""
    max_plan_age: float = 120.0
    """s of robot time between the state a plan was planned from and its arrival (review and approval included)."""


Report = Callable[[int, str, int], None]
"""Reports a refusal on the plan status: (plan_id, reason, reason code)."""


class CommandScreen:
    """``screen(channel, data)``: the typed command, or None (refused:
    counted in ``refusals`` and reported through ``report``). ``now`` is
    the robot time of the controller's last tick (set by its system)."""

    def __init__(self, channels: Channels, session_id: int, refusals: Refusals, report: Report,
                 bounds: CommandBounds | None = None):
        self.channels = channels
        self.session_id = session_id
        self.refusals = refusals
        self.bounds = bounds or CommandBounds()
        self.now = 0.0
        self._report = report
        self._seen: set[int] = set()
        self._order: collections.deque[int] = collections.deque()
        self._screens = {channels.plan: self._plan, channels.footsteps: self._footsteps,
                         channels.stop: lambda data: decode_stop(data),
                         channels.gripper: self._gripper}

    @property
    def channel_names(self) -> list[str]:
        return list(self._screens)

    def screen(self, channel: str, data: bytes) -> Command | None:
        try:
            return self._screens[channel](data)
        except _PlanRefused as e:
            self.refusals.refuse(channel, e.reason)
            self._report(e.plan_id, e.reason, e.code)
        except Refused as e:
            self.refusals.refuse(channel, str(e))
            self._report(-1, str(e), plan_status_t.REASON_UNDECODABLE)
        return None

    @staticmethod
    def _gripper(data: bytes):
        """A load change; bytes that are none are the gripper servo's to refuse and count, not the controller's."""
        try:
            return decode_gripper(data)
        except Refused:
            return None

    # --- plans -------------------------------------------------------------------
    def _plan(self, data: bytes):
        msg = decoded("plan", data, joint_trajectory_t.decode)
        return self._bounded(msg, "plan", msg.num_knots, self.bounds.max_knots, "knots", joint_trajectory_command,
                             lambda command: float(command.times[-1]))

    def _footsteps(self, data: bytes):
        msg = decoded("footsteps", data, footstep_plan_t.decode)
        return self._bounded(msg, "walk", msg.num_steps, self.bounds.max_steps, "steps", footstep_command,
                             self._walk_duration)

    def _bounded(self, msg, what: str, count: int, most: int, items: str, convert, duration):
        """The typed command of a fresh plan of 1 to ``most`` ``items``, no
        longer than the bounds' plan duration; ``duration(command)`` says
        how long it lasts (and may refuse it)."""
        self._fresh(msg)
        if not 0 < count <= most:
            raise _PlanRefused(msg.plan_id, f"{count} {items}; a {what} has 1 to {most}")
        command = _typed(what, msg, convert)
        lasts, longest = duration(command), self.bounds.max_plan_duration
        if lasts > longest:
            raise _PlanRefused(msg.plan_id, f"lasts {lasts:.1f} s; the robot takes a {what} of up to {longest:g} s")
        self._remember(msg.plan_id)
        return command

    def _walk_duration(self, command) -> float:
        b = self.bounds
        for name, durations, high in (("step", command.step_durations, b.max_step_duration),
                                      ("transfer", command.transfer_durations, b.max_transfer_duration)):
            bad = [k for k, d in enumerate(durations) if d > high]
            if bad:
                raise _PlanRefused(command.plan_id, f"step {bad[0]}: {name} duration {durations[bad[0]]:g} s is "
                                   f"above {high:g} s")
        return sum(command.step_durations) + sum(command.transfer_durations)

    def _fresh(self, msg) -> None:
        """Refuses a plan of another session, from a state too old or from
        the future, or with an id seen before."""
        stale = plan_status_t.REASON_STALE
        if msg.session_id != self.session_id:
            raise _PlanRefused(msg.plan_id, f"planned in another session of the robot (session {msg.session_id}; "
                               f"this is {self.session_id}): a replayed log, or an operator that saw another run; "
                               "replan from the current state", stale)
        age = self.now - msg.state_utime * 1e-6
        if age > self.bounds.max_plan_age:
            raise _PlanRefused(msg.plan_id, f"planned from a state {age:.1f} s old (the robot takes plans up to "
                               f"{self.bounds.max_plan_age:g} s old); replan from the current state", stale)
        if age < -FUTURE_SLACK:
            raise _PlanRefused(msg.plan_id, f"planned from a state {-age:.1f} s in the robot's future; "
                               "replan from the current state", stale)
        if msg.plan_id in self._seen:
            raise _PlanRefused(msg.plan_id, f"plan {msg.plan_id} was received before; a plan runs once "
                               "(recommit it as a new plan)", stale)

    def _remember(self, plan_id: int) -> None:
        self._seen.add(plan_id)
        self._order.append(plan_id)
        if len(self._order) > PLAN_IDS_KEPT:
            self._seen.discard(self._order.popleft())


def _typed(what: str, msg, convert):
    """The typed command of a decoded message whose arrays may disagree with their sizes."""
    try:
        return convert(msg)
    except (ValueError, TypeError) as e:
        raise _PlanRefused(msg.plan_id, f"malformed {what} message ({e})", plan_status_t.REASON_UNDECODABLE) from None


class _PlanRefused(Refused):
    """A plan refused by the screen: reported for its plan id."""

    def __init__(self, plan_id: int, reason: str, code: int = plan_status_t.REASON_OUT_OF_BOUNDS):
        super().__init__(f"plan {plan_id}: {reason}")
        self.plan_id, self.code = int(plan_id), code
        self.reason = f"plan {plan_id}: {reason}"


__all__ = ["CommandBounds", "CommandScreen"]
