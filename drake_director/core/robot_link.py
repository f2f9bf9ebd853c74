"""The operator side's view of the robot: latest state and status, message
rates, and the direct commands (gripper, stop, controller restart) that are
not plans.

Whatever arrives is checked before it is kept: a message that does not
decode, or decodes to nonsense (NaN positions, arrays of unequal length, a
status code nobody defined), is refused and counted in ``refusals`` per
channel, and the last good one stays. A stop is repeated until the robot's
plan status echoes its id, since a lost stop is the one message that must
not be lost.
"""

from __future__ import annotations

import collections
import math
import random
import threading
import time
from concurrent.futures import Future
from typing import Callable, Iterable

import lcm

from drake_director.comms.lcm_handle import subscribe
from drake_director.comms.lcmtypes import (controller_command_t, gripper_command_t, plan_status_t, robot_state_t,
                                           robot_stop_t, sim_status_t)
from drake_director.comms.refusals import Refusals, Refused
from drake_director.config.robot_config import Channels, RobotConfig


SIM_STATUSES_KEPT = 20
STOP_PERIOD = 0.1
"""Seconds between repeats of an unconfirmed stop."""
STOP_TIMEOUT = 2.0
"""Seconds a stop is repeated before it is given up as unconfirmed."""
_STATUS_CODES = frozenset({plan_status_t.IDLE, plan_status_t.EXECUTING, plan_status_t.SUCCEEDED,
                           plan_status_t.FAILED, plan_status_t.STOPPED})


class StopUnconfirmed(TimeoutError):
    """No plan status echoed a stop's id in time: the robot may still move."""


def _finite(values: Iterable[float], what: str) -> None:
    if not all(math.isfinite(v) for v in values):
        raise Refused(f"{what} is not finite (NaN or inf)")


def check_state(msg: robot_state_t) -> None:
    """Raises Refused unless ``msg`` is a state a plan could start from."""
    n = msg.num_joints
    lengths = (len(msg.joint_name), len(msg.joint_position), len(msg.joint_velocity), len(msg.joint_effort))
    if n < 0 or any(length != n for length in lengths):
        raise Refused(f"num_joints is {n} but the joint arrays have {', '.join(map(str, lengths))} entries")
    for name in ("base_position", "base_quaternion", "base_linear_velocity", "base_angular_velocity",
                 "joint_position", "joint_velocity", "joint_effort"):
        _finite(getattr(msg, name), name)
    norm = math.sqrt(sum(q * q for q in msg.base_quaternion))
    if abs(norm - 1.0) > 0.01:
        raise Refused(f"base_quaternion has norm {norm:.3g}, not 1")


def check_status(msg: plan_status_t) -> None:
    """Raises Refused unless ``msg`` is a plan status this side can read."""
    if msg.status not in _STATUS_CODES:
        raise Refused(f"unknown plan status code {msg.status}")
    _finite([msg.progress], "progress")


def check_sim_status(msg: sim_status_t) -> None:
    """Raises Refused unless ``msg`` is a sim status the status bar can show."""
    n = msg.num_refusal_channels
    lengths = (len(msg.refusal_channel), len(msg.refusal_count), len(msg.refusal_reason))
    if n < 0 or any(length != n for length in lengths):
        raise Refused(f"num_refusal_channels is {n} but the refusal arrays have "
                      f"{', '.join(map(str, lengths))} entries")
    _finite([msg.realtime_rate], "realtime_rate")
    if msg.realtime_rate < 0.0:
        raise Refused(f"realtime_rate is negative ({msg.realtime_rate:g})")


class _Stop:
    """One stop being repeated: its message, the futures it answers (its own
    and those of the stops it superseded) and when it was sent."""

    def __init__(self, msg: robot_stop_t, futures: list[Future], started: float):
        self.msg, self.futures, self.started, self.sent = msg, futures, started, started
        self.done = threading.Event()


class RobotLink:
    """``clock``: the seconds that the state's age, the stop's repeats and
    its timeout are measured in (time.monotonic; a lock-step run passes the
    robot's stepped time, which stands still while nobody steps)."""

    def __init__(self, handle: lcm.LCM, robot: RobotConfig, *, refusals: Refusals | None = None,
                 clock: Callable[[], float] = time.monotonic, stop_period: float = STOP_PERIOD,
                 stop_timeout: float = STOP_TIMEOUT):
        self._handle = handle
        self._robot = robot
        self._channels: Channels = robot.channels
        self.refusals = refusals if refusals is not None else Refusals()
        self._clock = clock
        self.stop_period, self.stop_timeout = stop_period, stop_timeout
        self._lock = threading.Lock()
        self._state: robot_state_t | None = None
        self._state_arrival = -math.inf
        self._status: plan_status_t | None = None
        self._sim_status: sim_status_t | None = None
        self._sim_statuses: collections.deque[sim_status_t] = collections.deque(maxlen=SIM_STATUSES_KEPT)
        self._arrivals: dict[str, collections.deque] = {c: collections.deque(maxlen=200) for c in ("state", "status")}
        self._status_listeners: list[Callable[[plan_status_t], None]] = []
        self._stop: _Stop | None = None
        self._ids = random.SystemRandom()
        self._closed = False
        subscribe(handle, self._channels.state, self._on_state, self.refusals)
        subscribe(handle, self._channels.plan_status, self._on_status, self.refusals)
        subscribe(handle, self._channels.sim_status, self._on_sim_status, self.refusals)

    # -- received --------------------------------------------------------------------
    def _on_state(self, data: bytes) -> None:
        msg = robot_state_t.decode(data)
        check_state(msg)
        with self._lock:
            self._state = msg
            self._state_arrival = self._clock()
            self._arrivals["state"].append(time.monotonic())

    def _on_status(self, data: bytes) -> None:
        msg = plan_status_t.decode(data)
        check_status(msg)
        with self._lock:
            self._status = msg
            self._arrivals["status"].append(time.monotonic())
            stop = self._stop
        if stop is not None and msg.stop_id == stop.msg.stop_id:
            self._end_stop(stop, msg, None)
        for listener in list(self._status_listeners):
            listener(msg)

    def _on_sim_status(self, data: bytes) -> None:
        msg = sim_status_t.decode(data)
        check_sim_status(msg)
        with self._lock:
            self._sim_status = msg
            self._sim_statuses.append(msg)

    def connect_status(self, listener: Callable[[plan_status_t], None]) -> Callable[[], None]:
        """``listener(status)`` for every plan status that passed the checks
        (on the LCM thread); returns the disconnect."""
        self._status_listeners.append(listener)
        return lambda: self._status_listeners.remove(listener) if listener in self._status_listeners else None

    def sim_status(self) -> sim_status_t | None:
        """The robot side's health (real-time rate, refused commands), or None."""
        return self._sim_status

    def recent_sim_statuses(self) -> list[sim_status_t]:
        """The last SIM_STATUSES_KEPT sim statuses, oldest first (two seconds
        of sim time at the sim's 10 Hz): one status covers too short a time to
        judge the real-time rate by."""
        with self._lock:
            return list(self._sim_statuses)

    def state(self) -> robot_state_t | None:
        """The latest robot state (None until the first arrives)."""
        return self._state

    def state_age(self) -> float:
        """Seconds (of ``clock``) since the latest robot state arrived; inf
        before the first. Arrival, not the state's utime: the robot's clock
        and ours need not agree, and a robot that stopped publishing must look old."""
        with self._lock:
            return self._clock() - self._state_arrival

    def plan_status(self) -> plan_status_t | None:
        return self._status

    def rate(self, which: str = "state") -> float:
        """Messages per second over the last few seconds (the status bar's)."""
        with self._lock:
            times = [t for t in self._arrivals[which] if t > time.monotonic() - 2.0]
        return (len(times) - 1) / (times[-1] - times[0]) if len(times) > 1 and times[-1] > times[0] else 0.0

    def wait_for_state(self, timeout: float, after_utime: int = -1) -> robot_state_t:
        deadline = time.monotonic() + timeout
        while self._state is None or self._state.utime <= after_utime:
            if time.monotonic() > deadline:
                raise TimeoutError(f"no robot state on {self._channels.state} within {timeout:g} s: "
                                   f"is the sim (or robot) running and on the same LCM URL?")
            time.sleep(0.005)
        return self._state

    # -- commands --------------------------------------------------------------------
    def gripper(self, side: str, close: bool) -> None:
        if side not in self._robot.hands:
            raise ValueError(f"no hand '{side}'; the robot has: {', '.join(self._robot.hands)}")
        msg = gripper_command_t()
        msg.utime = int(time.time() * 1e6)
        msg.side, msg.close = side, close
        self._handle.publish(self._channels.gripper, msg.encode())

    def restart_controller(self) -> None:
        """Asks the robot side to start its controller again (after sim
        status says controller_ok false: its process died or went silent)."""
        msg = controller_command_t()
        msg.utime = int(time.time() * 1e6)
        msg.command = "restart"
        self._handle.publish(self._channels.controller_command, msg.encode())

    def stop(self, reason: str = "operator stop", *, timeout: float | None = None) -> Future:
        """Halts the robot's plan: sends a stop with a fresh id at once and
        repeats it every ``stop_period`` until a plan status echoes the id.
        Never blocks; the Future gives the confirming plan_status_t, or fails
        with StopUnconfirmed after ``timeout`` (``stop_timeout``). A newer
        stop takes over an unconfirmed one: both futures resolve with it."""
        timeout = self.stop_timeout if timeout is None else timeout
        msg = robot_stop_t()
        msg.utime = int(time.time() * 1e6)
        msg.stop_id = self._ids.randrange(1, 2**63)
        msg.reason = reason
        future: Future = Future()
        with self._lock:
            if self._closed:
                raise RuntimeError("the robot link is closed: no stop can be sent")
            previous, futures = self._stop, [future]
            if previous is not None:
                futures += previous.futures
                previous.done.set()
            stop = self._stop = _Stop(msg, futures, self._clock())
        self._handle.publish(self._channels.stop, msg.encode())
        threading.Thread(target=self._repeat, args=(stop, timeout), name=f"stop {msg.stop_id:x}",
                         daemon=True).start()
        return future

    def _repeat(self, stop: _Stop, timeout: float) -> None:
        """Repeats ``stop`` until it is confirmed, superseded or times out
        (waits on the wall clock, judges on ``clock``: a stepped clock that
        stands still neither repeats nor gives up)."""
        while not stop.done.wait(min(self.stop_period, 0.01)):
            now = self._clock()
            if now - stop.started >= timeout:
                self._end_stop(stop, None, StopUnconfirmed(
                    f"no plan status confirmed the stop within {timeout:g} s: is the robot side running? "
                    f"(it echoes the stop's id on {self._channels.plan_status}); the robot may still be moving"))
                return
            if now - stop.sent >= self.stop_period:
                stop.sent = now
                self._handle.publish(self._channels.stop, stop.msg.encode())

    def _end_stop(self, stop: _Stop, status: plan_status_t | None, error: Exception | None) -> None:
        with self._lock:
            if stop.done.is_set() and self._stop is not stop:
                return  # superseded: the newer stop answers its futures
            stop.done.set()
            if self._stop is stop:
                self._stop = None
        for future in stop.futures:
            if not future.done():
                future.set_exception(error) if error is not None else future.set_result(status)

    def close(self) -> None:
        """Gives up a stop still being repeated (its future fails)."""
        with self._lock:
            self._closed = True
            stop = self._stop
        if stop is not None:
            self._end_stop(stop, None, StopUnconfirmed("the robot link closed before the robot confirmed the stop"))


__all__ = ["RobotLink", "StopUnconfirmed", "check_sim_status", "check_state", "check_status"]
