"""One randomized trial of a task, run headless with the approving operator
and scored from the sim's ground truth: the task experiment's trial
(tools/task_experiment.py). The locomotion courses (terrain, stairs,
egress) are scored by course_support.CourseWatch; the manipulation tasks
(the valve, the door, the surprise lever and plug) by manipulation_truth.ManipulationWatch.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

from drake_director.app.headless_run import HeadlessRun
from drake_director.app.operator_script import OperatorScript, load_operator_script
from drake_director.config.paths import TASK_SEQUENCES_DIR
from drake_director.config.scenario import load_scenario
from drake_director.experiments.course_support import CourseWatch
from drake_director.experiments.courses import COURSES, CourseName

SIM_LIMIT = {"terrain": 240.0, "stairs": 200.0, "egress": 120.0, "valve": 300.0, "door": 400.0,
             "surprise_lever": 200.0, "surprise_plug": 300.0}
"""Robot seconds a trial may take before it counts as not done."""
MANIPULATION_TASKS = ("valve", "door", "surprise_lever", "surprise_plug")
TASKS = (*COURSES, *MANIPULATION_TASKS)
VALVE_TOLERANCE_DEG = 5.0
"""A valve trial succeeds with the wheel turned within this of the operator's turn_angle (the issue: 360 ± 5)."""


@dataclass
class CourseTrialResult:
    task: str
    seed: int
    success: bool
    state: str
    """The queue's last state: finished, paused (a failure nobody resumed) or running (out of time)."""
    message: str
    reasons: list[str]
    """Why the robot is not at the goal, standing and touching with its feet only (empty on success)."""
    sim_time: float
    operator_actions: int
    operator_time: float
    wall_time: float
    events: list[str] = field(default_factory=list)
    measured: float | None = None
    """A manipulation task's gauge over the run (the valve: degrees turned); None for a course."""


def operator_file(task: str, kind: str = "approve") -> Path:
    """A course's shipped operator file (task_sequences/operators/TASK_KIND.yaml)."""
    return TASK_SEQUENCES_DIR / "operators" / f"{task}_{kind}.yaml"


def run_course_trial(task: CourseName, seed: int, *, script: OperatorScript | None = None,
                     out_dir: str | Path | None = None) -> CourseTrialResult:
    """Trial ``seed`` of ``task``'s course with its sequence (task_sequences/TASK.py)."""
    if task not in COURSES:
        raise ValueError(f"no course '{task}'; courses are {', '.join(COURSES)}")
    script = script or load_operator_script(operator_file(task))
    watch = CourseWatch(task)
    run = HeadlessRun(load_scenario(task, trial=seed), script, support=watch.support(), out_dir=out_dir,
                      log=out_dir is not None, hold_for_operator=False)
    try:
        result = run.run(task, sim_limit=SIM_LIMIT[task])
        outcome = watch.outcome(run)
    finally:
        run.close()
    events = [f"{e.time:7.2f} {e.path}: {e.message}" for e in result.events
              if e.kind == "log" or (e.kind == "task_ended" and e.message.startswith("failed"))]
    success = outcome.success and result.state == "finished"
    reasons = list(outcome.reasons)
    if result.state != "finished":
        reasons.insert(0, f"the sequence {result.state}: {result.message}")
    return CourseTrialResult(task, seed, success, result.state, result.message, reasons, result.sim_time,
                             result.action_count, result.operator_time, result.wall_time, events)


def _valve_trial(seed: int, script: OperatorScript, out_dir) -> tuple[HeadlessRun, "ManipulationWatch"]:
    from drake_director.experiments.manipulation_truth import Goal, ManipulationWatch
    from drake_director.experiments.valve_support import VALVE_TURN, valve_run_support

    # Both hands, as the valve experiment: even seeds the left, odd the right.
    script = dataclasses.replace(script, params={**script.params, "hand": "left" if seed % 2 == 0 else "right"})
    watch = ManipulationWatch("valve", [Goal(VALVE_TURN, float(script.params.get("turn_angle", 360.0)),
                                             VALVE_TOLERANCE_DEG)])
    return _watched_run("valve", seed, script, out_dir, valve_run_support(), watch), watch


def _door_trial(seed: int, script: OperatorScript, out_dir) -> tuple[HeadlessRun, "ManipulationWatch"]:
    from drake_director.experiments.door_support import door_goals, door_run_support
    from drake_director.experiments.manipulation_truth import ManipulationWatch

    watch = ManipulationWatch("door", door_goals())
    return _watched_run("door", seed, script, out_dir, door_run_support(), watch), watch


def _lever_trial(seed: int, script: OperatorScript, out_dir) -> tuple[HeadlessRun, "ManipulationWatch"]:
    from drake_director.experiments.lever_support import lever_goals, lever_run_support
    from drake_director.experiments.manipulation_truth import ManipulationWatch

    watch = ManipulationWatch("surprise_lever", lever_goals())
    return _watched_run("surprise_lever", seed, script, out_dir, lever_run_support(), watch), watch


def _plug_trial(seed: int, script: OperatorScript, out_dir) -> tuple[HeadlessRun, "ManipulationWatch"]:
    from drake_director.experiments.manipulation_truth import ManipulationWatch
    from drake_director.experiments.plug_support import plug_goals, plug_run_support

    watch = ManipulationWatch("surprise_plug", plug_goals())
    return _watched_run("surprise_plug", seed, script, out_dir, plug_run_support(), watch), watch


def _watched_run(task: str, seed: int, script: OperatorScript, out_dir, support, watch) -> HeadlessRun:
    """Trial ``seed`` of the task's scenario, its support's gauges and clicks with the watch's gauges."""
    return HeadlessRun(load_scenario(task, trial=seed), script, support=watch.support(support), out_dir=out_dir,
                       log=out_dir is not None, hold_for_operator=False)


_TRIALS = {"valve": _valve_trial, "door": _door_trial, "surprise_lever": _lever_trial,
           "surprise_plug": _plug_trial}


def run_task_trial(task: str, seed: int, *, script: OperatorScript | None = None,
                   out_dir: str | Path | None = None) -> CourseTrialResult:
    """Trial ``seed`` of ``task`` (a course or a manipulation task) with its
    sequence (task_sequences/TASK.py) and operator (TASK_approve.yaml)."""
    if task in COURSES:
        return run_course_trial(task, seed, script=script, out_dir=out_dir)
    if task not in MANIPULATION_TASKS:
        raise ValueError(f"no task '{task}'; tasks are {', '.join(TASKS)}")
    script = script or load_operator_script(operator_file(task))
    run, watch = _TRIALS[task](seed, script, out_dir)
    try:
        result = run.run(task, sim_limit=SIM_LIMIT[task])
        outcome = watch.outcome(run, result.change)
    finally:
        run.close()
    events = [f"{e.time:7.2f} {e.path}: {e.message}" for e in result.events
              if e.kind == "log" or (e.kind == "task_ended" and e.message.startswith("failed"))]
    reasons = list(outcome.reasons)
    if result.state != "finished":
        reasons.insert(0, f"the sequence {result.state}: {result.message}")
    return CourseTrialResult(task, seed, outcome.success and result.state == "finished", result.state,
                             result.message, reasons, result.sim_time, result.action_count, result.operator_time,
                             result.wall_time, events, measured=outcome.measured)


__all__ = ["CourseTrialResult", "MANIPULATION_TASKS", "SIM_LIMIT", "TASKS", "operator_file", "run_course_trial",
           "run_task_trial"]
