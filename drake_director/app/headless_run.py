"""A task sequence run headless: sim, planner and the core in this process,
in lock step (see in_process.InProcessSystem), with a scripted operator.

The same scenario, sequence and operator file give the same run: the sim
is seeded, the planner answers between sim steps, and the operator acts on
the robot's clock after its action's stated cost (operator_script). Every
run writes the task-event record and an LCM log (lcm-logger format, robot
time stamps) of all traffic. The record is rewritten after every task
event, so a run cut short (Ctrl-C: ``stop``; or killed) keeps a valid
record up to there; ``new_run_dir`` gives each run a directory of its own,
so no run overwrites another.

The runner knows no task. What the operator model clicks on, places by eye
and what the run is scored by are the task's own (``RunSupport``): a
sequence module gives them from ``make_run_support()``, an experiment
passes its own.
"""

from __future__ import annotations

import json
import os
import re
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw

from drake_director.core.object_model import ObjectModelError
from drake_director.core.properties import PropertyError
from drake_director.core.run_log import RunLog
from drake_director.core.scripted_operator import answer_for, match_rule
from drake_director.core.task_queue import QueueEvent
from drake_director.core.task_record import CHANNEL as RECORD_CHANNEL
from drake_director.core.task_record import RecordWriter, record_data
from drake_director.core.task_sequence import load_sequence_module
from drake_director.app.in_process import InProcessSystem
from drake_director.app.operator_script import OPERATOR_COSTS, OperatorRule, OperatorScript
from drake_director.perception.camera_model import CameraModel

ClickTarget = Callable[["HeadlessRun", CameraModel], Sequence[Sequence[float]]]
"""Where the operator model clicks on an object in a camera frame (pixels
[u, v]), as a person would: it sees the true object (read from the sim)."""

Placement = Callable[["HeadlessRun"], None]
"""The operator model places something by hand, as well as a person does by eye."""


@dataclass(frozen=True)
class Gauge:
    """A quantity of the simulated world a run is scored by (the truth, not a
    fit): read when the queue starts, every 0.1 s and when it ends."""

    name: str
    unit: str
    read: Callable[["HeadlessRun"], float | None]
    """The quantity now; None: this world has none (the run leaves the gauge out)."""


@dataclass
class RunSupport:
    """What a headless run needs of a task's world that only the task knows,
    so the runner names no task (STYLE: the task brings its own parts)."""

    click_targets: dict[str, ClickTarget] = field(default_factory=dict)
    """By the name an operator rule's ``clicks`` gives (the hints go to that affordance's fit)."""
    placements: dict[str, Placement] = field(default_factory=dict)
    """By the name an operator rule's ``place`` gives."""
    gauges: list[Gauge] = field(default_factory=list)


class StopFlag(Protocol):
    """What ``HeadlessRun.run`` reads of its ``stop`` (a threading.Event is one)."""

    def is_set(self) -> bool: ...


class RunSupportError(ValueError):
    """An operator script asks for a click or placement the task does not support."""


def sequence_run_support(name: str, paths: Iterable[Path]) -> RunSupport:
    """A task sequence module's ``make_run_support()`` (task_sequences/NAME.py);
    a module without one supports nothing (no clicks, placements or gauges)."""
    module = load_sequence_module(name, paths)
    make = getattr(module, "make_run_support", None)
    if make is None:
        return RunSupport()
    support = make()
    if not isinstance(support, RunSupport):
        raise RunSupportError(f"{module.__file__}: make_run_support() returned {type(support).__name__}, not a RunSupport")
    return support


@dataclass(frozen=True)
class Measured:
    """A gauge's change over a run."""

    name: str
    unit: str
    change: float

    def __str__(self) -> str:
        return f"{self.name} {self.change:+.1f} {self.unit}"


@dataclass
class RunResult:
    state: str
    """The queue's last state: finished, paused (a failure nobody resumed) or running (out of time)."""
    message: str
    sim_time: float
    """Robot time from the start of the queue to its end [s] (with the
    operator's modelled time in it when the run held answers for it)."""
    wall_time: float
    actions: dict[str, int]
    """Operator actions by kind (answer, click, nudge, resume)."""
    operator_time: float
    """Modelled operator seconds (OPERATOR_COSTS)."""
    record: Path | None
    log: Path | None
    measured: dict[str, Measured] = field(default_factory=dict)
    """Each gauge's change from the queue's start to its end, by gauge name."""
    events: list[QueueEvent] = field(default_factory=list, repr=False)
    trace: list[tuple[float, str, dict[str, float]]] = field(default_factory=list, repr=False)
    """(robot time, running task, each gauge's change so far) every 0.1 s."""
    interrupted: bool = False
    """The run was stopped (``stop``) before its end; the record says where."""
    problems: list[str] = field(default_factory=list)
    """What the record or the log is missing (a failed write, dropped messages)."""

    @property
    def action_count(self) -> int:
        return sum(self.actions.values())

    def change(self, gauge: Gauge) -> float | None:
        """How far ``gauge`` moved over the run (None: this world had none)."""
        measured = self.measured.get(gauge.name)
        return measured.change if measured is not None else None


def _non_sensor_channels(channels) -> str:
    """A regular expression of every channel but the sensor data (and the record's)."""
    sensors = {channels.lidar_sweep}
    names = [v for k, v in vars(channels).items() if isinstance(v, str) and v not in sensors and k != "camera_prefix"]
    return "|".join(re.escape(n) for n in [*names, RECORD_CHANNEL])


class HeadlessRun:
    """``HeadlessRun(scenario, script)``; ``run(sequence)``; ``close()``."""

    def __init__(self, scenario, script: OperatorScript, *, support: RunSupport | None = None,
                 out_dir: str | Path | None = None, log: bool = True, log_sensors: bool = False, step: float = 0.02,
                 hold_for_operator: bool = True):
        """``support``: the task's click targets, placements and gauges; None
        takes the sequence module's (``make_run_support()``) when ``run`` is
        given a sequence by name.
        ``log_sensors``: the log keeps the LIDAR sweeps and camera frames too
        (about 5 MB per robot second); by default it keeps everything else.
        ``hold_for_operator``: each answer waits its action's cost on the
        robot's clock (the record then shows the operator's time); without,
        answers come at once and the cost is only counted (experiments: the
        robot would just stand balancing meanwhile)."""
        self.hold_for_operator = hold_for_operator
        self.system = InProcessSystem(scenario, sensors=True, lockstep=True)
        self.script = script
        self.support = support
        self.step = step
        self.out_dir = Path(out_dir) if out_dir is not None else None
        self.log = None
        if self.out_dir is not None and log:
            self.out_dir.mkdir(parents=True, exist_ok=True)
            channels = ".*" if log_sensors else _non_sensor_channels(self.system.robot.channels)
            self.log = RunLog(self.system.lcm, self.out_dir / "run.lcmlog", channels,
                              clock=lambda: self.system.time)
        self.actions = {k: 0 for k in OPERATOR_COSTS}
        self._due: list[tuple[float, int, str]] = []
        self.events: list[QueueEvent] = []
        self.operator_error = ""
        """Why the operator model could not answer a prompt (the run then ends)."""

    # --- the operator ------------------------------------------------------------
    def _cost(self, kind: str, count: int = 1) -> float:
        self.actions[kind] += count
        return OPERATOR_COSTS[kind] * count

    def _on_event(self, queue, support: RunSupport, event: QueueEvent) -> None:
        self.events.append(event)
        if event.kind != "prompt" or queue.prompt is None:
            return
        prompt = queue.prompt
        answer = answer_for(prompt, self.script.prompts, self.script.default)
        if answer is None:
            return  # nobody answers: the prompt stays open
        try:
            self._act(queue, support, prompt, answer)
        except (ValueError, RuntimeError, KeyError) as error:
            # The operator model cannot do what its rule says (the object out of the camera's view): the
            # run ends saying so, rather than waiting on a prompt nobody will answer.
            self.operator_error = f"the operator model could not answer '{prompt.message.splitlines()[0]}': {error}"

    def _act(self, queue, support: RunSupport, prompt, answer) -> None:
        rule: OperatorRule | None = answer.rule
        delay = 0.0
        if rule is not None and rule.place:
            support.placements[rule.place](self)
            delay += self._cost("place")
        if rule is not None and rule.clicks:
            hints = self._clicks_on(support, rule.clicks)
            queue.context.store.hints[rule.clicks] = hints
            delay += self._cost("click", len(hints["clicks"]))
        if rule is not None and rule.nudge:
            self.nudge(rule.nudge)
            delay += self._cost("nudge")
        delay += self._cost(rule.cost if rule is not None else "answer")
        self._due.append((self.system.time + (delay if self.hold_for_operator else 0.0), prompt.id, answer.choice))

    def _clicks_on(self, support: RunSupport, name: str) -> dict:
        """The operator model's clicks on ``name`` in the latest camera frame,
        as a fit's hints (with the frame they were made on)."""
        image = self.system.app.sensors.latest_image()
        if image is None:
            raise RuntimeError("no camera frame to click on yet")
        clicks = [[float(u), float(v)] for u, v in support.click_targets[name](self, CameraModel.from_message(image))]
        # As the camera view gives them: all the clicks, and the last alone for a one-click fit.
        return {"clicks": clicks, "click": clicks[-1], "camera": image}

    @staticmethod
    def _set_param(queue, key: str, value) -> None:
        try:
            queue.context.params.set(key, value)
        except (PropertyError, KeyError) as error:
            raise ValueError(f"operator file: parameter '{key}': {error}") from None

    def nudge(self, nudge: dict) -> None:
        """Moves an affordance by xyz (m, world) and rpy_deg, as the keyboard does."""
        try:
            affordance = self.system.app.affordances.get(nudge["affordance"])
        except ObjectModelError as error:
            raise ValueError(f"cannot nudge: {error}") from None
        X = affordance.pose()
        R = RollPitchYaw(np.radians(nudge.get("rpy_deg", [0.0, 0.0, 0.0]))).ToRotationMatrix()
        affordance.set_pose(RigidTransform(R @ X.rotation(), X.translation() + np.asarray(nudge.get("xyz", [0, 0, 0]))))

    def plant_context(self):
        return self.system.sim.plant.GetMyContextFromRoot(self.system.simulator.get_context())

    def _check_script(self, support: RunSupport, sequence: str) -> None:
        """Every click and placement the operator script asks for is one the task supports."""
        for where, rules in (("prompts", self.script.prompts), ("pauses", self.script.pauses)):
            for k, rule in enumerate(rules):
                for kind, name, known in (("clicks", rule.clicks, support.click_targets),
                                          ("place", rule.place, support.placements)):
                    if name and name not in known:
                        raise RunSupportError(
                            f"operator '{self.script.name}': {where}[{k}] ('{rule.pattern}') {kind} '{name}', which "
                            f"the {sequence} task does not support; valid choices are {', '.join(known) or 'none'} "
                            f"(a sequence module's make_run_support() gives them)")

    # --- the run ------------------------------------------------------------------
    def run(self, sequence, *, sim_limit: float = 240.0, wall_limit: float = 1800.0,
            stop: StopFlag | None = None) -> RunResult:
        """``sequence``: a name in task_sequences/, or a TaskSequence.
        ``stop``: set (from a signal handler, another thread) to end the run
        where it is: the running task is interrupted and the record says so."""
        system = self.system
        app = system.app
        queue = app.load_task_sequence(sequence) if isinstance(sequence, str) else app.add_sequence(sequence)
        support = self.support
        if support is None:
            support = sequence_run_support(sequence, app.sequence_paths) if isinstance(sequence, str) else RunSupport()
        self._check_script(support, queue.name)
        for key, value in self.script.params.items():
            self._set_param(queue, key, value)
        queue.connect(lambda event: self._on_event(queue, support, event))
        writer = None
        if self.out_dir is not None:
            self.out_dir.mkdir(parents=True, exist_ok=True)
            writer = RecordWriter(queue, self.out_dir / "record.json")
        try:
            return self._drive(queue, support, writer, sim_limit, wall_limit, stop)
        except BaseException as error:
            if writer is not None:
                writer.close(note=f"the run stopped on an error: {type(error).__name__}: {error}")
            raise

    def _drive(self, queue, support: RunSupport, writer: RecordWriter | None, sim_limit: float,
               wall_limit: float, stop: StopFlag | None) -> RunResult:
        system = self.system
        stopped = (lambda: False) if stop is None else stop.is_set
        system.advance(0.5, self.step)  # the first state and camera frame
        gauges = {g.name: (g, start) for g in support.gauges if (start := g.read(self)) is not None}
        t0, wall0 = system.time, time.monotonic()
        if not stopped():
            queue.start()
        trace, next_sample = [], t0
        while not stopped() and system.time - t0 < sim_limit and time.monotonic() - wall0 < wall_limit:
            if gauges and system.time >= next_sample:
                next_sample += 0.1
                task = queue.entries[queue.head].path if queue.head < len(queue.entries) else ""
                trace.append((system.time - t0, task, {n: g.read(self) - start for n, (g, start) in gauges.items()}))
            self._answer_due(queue)
            if queue.state == "finished" or self.operator_error:
                break
            if queue.state == "paused" and not self._due:
                rule = match_rule(self.script.pauses, queue.message)
                if rule is None or not rule.resume:
                    break
                if rule.nudge:
                    self.nudge(rule.nudge)
                    self._cost("nudge")
                for key, value in rule.params.items():
                    self._set_param(queue, key, value)
                    self._cost("nudge")
                self._cost("resume")
                if self.hold_for_operator:
                    system.advance(OPERATOR_COSTS["resume"], self.step)
                queue.start()
                continue
            system.advance(self.step, self.step)
        interrupted = stopped() and queue.state != "finished"
        end = system.time
        if interrupted:
            task = queue.entries[queue.head].path if queue.head < len(queue.entries) else ""
            note = f"interrupted by the operator{' during ' + task if queue.running and task else ''}"
            if queue.running:  # the running task's record ends here, "interrupted"
                queue.pause(note)
                system.settle()
        elif self.operator_error:
            note = self.operator_error
            if queue.running:  # the waiting task's record ends here, "interrupted"
                queue.pause(note)
                system.settle()
        elif queue.state == "running":
            note = f"out of time ({end - t0:.1f} s robot, {time.monotonic() - wall0:.0f} s wall)"
        else:
            note = queue.message if queue.state == "paused" else ""
        measured = {n: Measured(n, g.unit, g.read(self) - start) for n, (g, start) in gauges.items()}
        record = log = None
        problems = []
        data = record_data(queue, complete=True, note=note)
        if self.log is not None:  # the record travels in the log too, for `report LOG`
            system.lcm.publish(RECORD_CHANNEL, json.dumps(data).encode())
            system.settle()
        if writer is not None:
            record = writer.close(data=data)
            if writer.error is not None:
                problems.append(f"task record {record}: writing failed ({writer.error}); it stops at its "
                                f"last good write")
        if self.log is not None:
            log = self.log.close()
            if self.log.problem:
                problems.append(self.log.problem)
            self.log = None
        modelled = sum(OPERATOR_COSTS[k] * n for k, n in self.actions.items())
        return RunResult(queue.state, self.operator_error or queue.message, end - t0, time.monotonic() - wall0, dict(self.actions),
                         modelled, record, log, measured, list(self.events), trace, interrupted, problems)

    def _answer_due(self, queue) -> None:
        now = self.system.time
        ready = [d for d in self._due if d[0] <= now]
        for item in ready:
            self._due.remove(item)
            _, prompt_id, answer = item
            queue.answer(answer, by=self.script.name, prompt_id=prompt_id)
            self.system.settle()

    def close(self) -> None:
        if self.log is not None:
            self.log.close()
        self.system.close()


# --- a directory per run --------------------------------------------------------------
class RunDirError(ValueError):
    """An output directory a run must not write into; the message says what to do."""


def check_out_dir(path: str | Path, *, force: bool = False) -> Path:
    """``path`` as a run's output directory: new or empty, or (``force``)
    one whose record and log the run may replace."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise RunDirError(f"--out {path} is a file, not a directory; name a new directory")
    held = sorted(p.name for p in path.iterdir()) if path.is_dir() else []
    if held and not force:
        shown = ", ".join(held[:4]) + (", ..." if len(held) > 4 else "")
        raise RunDirError(f"--out {path} already holds a run ({shown}); "
                          "name a new directory, drop --out for a fresh one under runs/, or add --force to "
                          "replace its record and log")
    return path


_NUMBERED = re.compile(r"(\d+)-")


def new_run_dir(root: str | Path = "runs") -> Path:
    """A new, empty directory for one run: ``root/NNNN-YYYYmmdd-HHMMSS``
    (NNNN one more than any run before, so two runs in one second differ),
    with ``root/latest`` a symlink to it, replaced atomically. A
    ``root/latest`` that is a directory (an older drake-director's) is
    kept, renamed as a numbered run."""
    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    latest = root / "latest"
    if latest.is_dir() and not latest.is_symlink():
        latest.rename(_claim(root, time.localtime(latest.stat().st_mtime)))  # onto the empty claimed directory
    path = _claim(root, time.localtime())
    link = root / f".latest.{os.getpid()}.tmp"
    link.unlink(missing_ok=True)
    link.symlink_to(path.name, target_is_directory=True)
    os.replace(link, latest)
    return path


def _claim(root: Path, when: time.struct_time) -> Path:
    """The next free numbered directory under ``root``, made empty (if
    another run made it first, the number after)."""
    numbers = [int(m.group(1)) for p in root.iterdir() if (m := _NUMBERED.match(p.name))]
    number = max(numbers, default=0) + 1
    stamp = time.strftime("%Y%m%d-%H%M%S", when)
    while True:
        path = root / f"{number:04d}-{stamp}"
        try:
            path.mkdir()
            return path
        except FileExistsError:
            number += 1


__all__ = ["ClickTarget", "Gauge", "HeadlessRun", "Measured", "Placement", "RunDirError", "RunResult", "RunSupport",
           "RunSupportError", "StopFlag", "check_out_dir", "new_run_dir", "sequence_run_support"]
