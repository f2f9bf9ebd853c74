"""The locomotion sequences run headless as their operator would run them,
scored from the sim's ground truth (experiments/course_support.py)."""

from __future__ import annotations

import pytest

from drake_director.app.headless_run import HeadlessRun
from drake_director.app.operator_script import load_operator_script
from drake_director.config.scenario import load_scenario
from drake_director.experiments.course_experiment import operator_file
from drake_director.experiments.course_support import CourseWatch


def run_course(task: str, trial: int, out_dir, sim_limit: float, keep=lambda run: None):
    """Runs the task's sequence on its trial with its approvals-only operator;
    returns the watch, the run, its result, the outcome and what ``keep``
    took from the run before it closed."""
    watch = CourseWatch(task)
    run = HeadlessRun(load_scenario(task, trial=trial), load_operator_script(operator_file(task)),
                      support=watch.support(), out_dir=out_dir, hold_for_operator=False)
    try:
        result = run.run(task, sim_limit=sim_limit)
        outcome = watch.outcome(run)
        kept = keep(run)
    finally:
        run.close()
    return watch, run, result, outcome, kept


def test_egress_steps_off_the_running_board_and_walks_clear_of_the_vehicle(tmp_path):
    """Trial 1: the board 0.21 m high; the operator approves the fit and the
    plan. The robot ends standing on the ground clear of the vehicle, nothing
    but its feet having touched anything on the way."""
    watch, run, result, outcome, board = run_course(
        "egress", 1, tmp_path, 120.0, keep=lambda run: run.system.app.affordances.get("surface"))
    assert result.state == "finished", result.message
    assert outcome.success, outcome.reasons
    assert watch.touched == set()
    assert result.change(run.support.gauges[0]) == 1.0  # "at goal": 0 at the start, 1 at the end
    # The board's fit: its edge and its height, measured (not the affordance's default 0.2 m).
    assert board.type_name == "platform"
    assert abs(board.dim("size")[2] - 0.211) < 0.02
    # The operator approved the posture, the fit and one plan: three answers.
    assert result.actions["answer"] == 3


@pytest.mark.long  # a minute of climbing; the default suite keeps egress end to end
def test_stairs_climbs_the_flight_to_the_landing_with_both_feet_on_every_tread(tmp_path):
    """Trial 1: rises of 0.228 m (the steepest of the first ten trials). The
    operator approves the fits and the plans; the robot climbs in two plans
    (10 steps, then the 2 left) and ends standing on the landing, nothing
    but its feet having touched the stairs or the handrail."""
    watch, _, result, outcome, _ = run_course("stairs", 1, tmp_path, 150.0)
    assert result.state == "finished", result.message
    assert outcome.success, outcome.reasons
    assert watch.touched == set()
    logs = [e.message for e in result.events if e.kind == "log"]
    assert any("at the goal after 2 plans" in m for m in logs), logs
    # The posture, then per plan its fit and its plan: five answers.
    assert result.actions["answer"] == 5


@pytest.mark.long  # about a minute and a half of walking
def test_terrain_crosses_the_field_block_by_block_to_the_ground_beyond(tmp_path):
    """Trial 8: the rolled field (flat rows at either end, cells rolled
    toward and away from the middle between). The fit cuts the flat rows,
    one plane each, into their blocks; the operator approves the fits and
    the plans; the robot crosses in two plans and ends standing on the
    ground past the far edge, nothing but its feet having touched a block."""
    watch, _, result, outcome, _ = run_course("terrain", 8, tmp_path, 120.0)
    assert result.state == "finished", result.message
    assert outcome.success, outcome.reasons
    assert watch.touched == set()
    logs = [e.message for e in result.events if e.kind == "log"]
    # Both fits found each of the field's 12 blocks (the flat rows, one plane each, cut into theirs).
    assert sum("12 support surface(s)" in m for m in logs) == 2, logs
    assert any("at the goal after 2 plans" in m for m in logs), logs
    assert result.actions["answer"] == 5
