"""The App: one object that builds and wires the core for a robot.

It is the scripting API: the Python console, scripts, tests and the Qt UI
all hold an App and reach everything through it. Nothing here is global;
two Apps in one process (or in two) are two Director instances.

One thread pumps LCM for all the clients (robot link, planner client, plan
manager, affordance sync) and flushes the sync; task queues run on the
App's TaskLoop thread. Neither is the UI thread.

Every handler of those parts counts what it refuses in the App's one
``refusals`` (per channel, with the last reason): no message, however
malformed, ends the LCM thread, and the status bar shows who sends them.
"""

from __future__ import annotations

import logging
import select
import threading
import time
import uuid
from pathlib import Path
from typing import Any, Callable, Iterable

import lcm

from drake_director.core.affordance_manager import AffordanceManager
from drake_director.core.affordance_sync import AffordanceSync
from drake_director.core.clock import Clock, WallClock
from drake_director.core.compute import inline
from drake_director.core.fitting import FitterRegistry
from drake_director.core.object_model import ObjectModel
from drake_director.core.plan_lifecycle import PlanManager
from drake_director.core.robot_link import RobotLink
from drake_director.core.scene_file import load_scene, save_scene
from drake_director.core.sensor_link import SensorLink
from drake_director.core.task_loop import TaskLoop
from drake_director.core.task_queue import QueueSet, TaskQueue
from drake_director.core.task_sequence import TaskSequence, load_sequence
from drake_director.comms.lcm_handle import handle_pending
from drake_director.comms.refusals import Refusals
from drake_director.planning.client import PlannerClient
from drake_director.config.robot_config import RobotConfig, load_robot_config


_log = logging.getLogger(__name__)

PUMP_CHANNEL = "(LCM pump)"
"""Where ``refusals`` counts what went wrong in the LCM thread outside any handler."""


def age_clock(clock: Clock | None) -> Callable[[], float]:
    """The seconds a robot state's age is measured in: the wall's
    (monotonic), or a stepped run's robot time (which stands still, with the
    states, while the run pauses)."""
    return time.monotonic if clock is None or isinstance(clock, WallClock) else clock.now


class Busy:
    """A thread-safe count of jobs in flight; ``with busy:`` around one."""

    def __init__(self):
        self._lock = threading.Lock()
        self.count = 0

    def __enter__(self) -> "Busy":
        with self._lock:
            self.count += 1
        return self

    def __exit__(self, *exc) -> None:
        with self._lock:
            self.count -= 1


class App:
    """``App(robot, handle=lcm.LCM(url))``; ``App.for_robot_file(path, ...)``.
    Use as a context manager, or call ``close()``: it stops the LCM and task
    threads.

    Everything the App uses from outside the core is passed in: the LCM
    handle, the fitters (``fitters``: name -> fitter; the entry points pass
    the perception fits, see drake_director.app.compose), the task queues'
    ``clock`` (the wall clock, or a headless run's stepped robot time),
    ``compute`` (runs the fits' heavy geometry: inline, or a ProcessCompute,
    the UI's) and where task sequences are found."""

    def __init__(self, robot: RobotConfig, *, handle: lcm.LCM, fitters: FitterRegistry | None = None,
                 clock: Clock | None = None, compute: Callable[..., Any] = inline,
                 sequence_paths: Iterable[Path] | None = None, instance_id: str | None = None,
                 pump: bool = True, request_affordances: bool = True, sync_period: float = 1.0 / 30.0):
        from drake_director.config.paths import TASK_SEQUENCES_DIR
        self.robot = robot
        self.instance_id = instance_id or uuid.uuid4().hex[:8]
        self.lcm = handle
        self.clock: Clock = clock if clock is not None else WallClock()
        """The task queues' clock: their records, waits and timeouts."""
        self.refusals = Refusals()
        """What every LCM handler of the App refused, per channel (the status bar shows it)."""
        self.compute = compute
        self.fitters: FitterRegistry = dict(fitters or {})
        self.model = ObjectModel()
        self.affordances = AffordanceManager(self.model)
        self.sync = AffordanceSync(self.affordances, self.lcm, robot.channels.affordances,
                                   robot.channels.affordance_request, origin=self.instance_id, period=sync_period,
                                   refusals=self.refusals)
        self.robot_link = RobotLink(self.lcm, robot, refusals=self.refusals, clock=age_clock(clock))
        self.planner = PlannerClient(self.lcm, robot.channels, pump=False, client_id=self.instance_id,
                                     refusals=self.refusals)
        self.plans = PlanManager(self.lcm, robot.channels, self.robot_link.state, state_age=self.robot_link.state_age,
                                 refusals=self.refusals, subscribe_status=False)
        self.robot_link.connect_status(self.plans.on_status)
        self.sensors = SensorLink(self.lcm, robot, refusals=self.refusals)
        self.busy = Busy()
        """Counts work in flight off the task loop (fits): a stepped run holds
        the robot's time while it is not zero."""
        self._kinematics = None
        self._teleop = None
        self.sequence_paths = list(sequence_paths or [TASK_SEQUENCES_DIR])
        self.sequences: dict[str, TaskSequence] = {}
        self.task_loop = TaskLoop()
        self.panel = QueueSet()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        if pump:
            self._thread = threading.Thread(target=self._pump, name=f"lcm {self.instance_id}", daemon=True)
            self._thread.start()
        if request_affordances:
            self.sync.request_all()

    @property
    def kinematics(self):
        """The robot's kinematic model (an IkSolver, built on first use): frames
        from a robot state, e.g. the stance frame between the feet."""
        if self._kinematics is None:
            from drake_director.planning.ik import IkSolver
            self._kinematics = IkSolver(self.robot)
        return self._kinematics

    @property
    def teleop(self):
        """The teleop goal (core.teleop.Teleop, built on first use, with a
        kinematic model of its own so its drag worker shares no plant context)."""
        if self._teleop is None:
            from drake_director.core.teleop import Teleop
            from drake_director.planning.ik import IkSolver
            self._teleop = Teleop(IkSolver(self.robot), self.planner, self.plans, self.robot_link.state)
        return self._teleop

    @classmethod
    def for_robot_file(cls, path: str | Path, **kwargs) -> "App":
        return cls(load_robot_config(path), **kwargs)

    # -- LCM -----------------------------------------------------------------------
    def _pump(self) -> None:
        fileno = self.lcm.fileno()
        while not self._stop.is_set():
            try:
                ready, _, _ = select.select([fileno], [], [], 0.002)
                if ready:
                    handle_pending(self.lcm)
                self.sync.process_pending()
            except Exception as error:  # noqa: BLE001 - the LCM thread outlives whatever goes wrong in it
                self.refusals.refuse(PUMP_CHANNEL, f"{type(error).__name__}: {error}")
                if self.refusals.count(PUMP_CHANNEL) == 1:
                    _log.exception("the LCM thread of %s met an error (it goes on)", self.instance_id)
                self._stop.wait(0.002)

    @property
    def pumping(self) -> bool:
        """True while the App's own LCM thread runs (False for pump=False)."""
        return self._thread is not None and self._thread.is_alive()

    def process_pending(self) -> None:
        """Dispatches received messages and flushes the sync (for an App built
        with pump=False, stepped by a test or a host loop)."""
        handle_pending(self.lcm)
        self.sync.process_pending()

    # -- task sequences -----------------------------------------------------------------
    def load_task_sequence(self, name: str) -> TaskQueue:
        """Loads a sequence into the panel as a queue of its own; its
        parameters join the object model (and the saved scene)."""
        return self.add_sequence(load_sequence(name, self.sequence_paths))

    def add_sequence(self, sequence: TaskSequence) -> TaskQueue:
        """A sequence built in code (not from a file) as a queue of the panel."""
        self.sequences[sequence.name] = sequence
        self.model.add(sequence.parameters, self.model.container("parameters"))
        queue = TaskQueue(sequence.name, sequence.tasks, self.task_loop, app=self, params=sequence.params,
                          clock=self.clock)
        return self.panel.add(queue)

    def macro_queue(self, sequence: str, macro: str) -> TaskQueue:
        """A queue that runs one of a sequence's button macros."""
        seq = self.sequences[sequence]
        found = next((m for m in seq.macros if m.name == macro), None)
        if found is None:
            raise KeyError(f"sequence '{sequence}' has no macro '{macro}'; it has: "
                           f"{', '.join(m.name for m in seq.macros) or 'none'}")
        return TaskQueue(f"{sequence}: {macro}", found.task_list(), self.task_loop, app=self, params=seq.params,
                         clock=self.clock)

    # -- scenes ----------------------------------------------------------------------
    def save_scene(self, path: str | Path) -> Path:
        return save_scene(self.model, path)

    def load_scene(self, path: str | Path) -> None:
        load_scene(self.model, path)

    # -- lifetime --------------------------------------------------------------------
    def close(self) -> None:
        self._stop.set()
        if self._teleop is not None:
            self._teleop.close()
        if self._thread is not None:
            self._thread.join(timeout=5)
        self.robot_link.close()
        self.task_loop.close()
        self.sync.close()

    def __enter__(self) -> "App":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


__all__ = ["App"]
