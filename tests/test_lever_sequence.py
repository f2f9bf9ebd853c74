"""The surprise lever sequence end to end, headless (sim, planner and core
in lock step, a scripted operator clicking on the lever near its pivot once
per fit and approving the rest): fit, walk, refit, reach for the pull,
grasp, pull it down past 45 degrees against its spring, let it up, let go,
stand. The lever's angle and the robot's contacts are read from the
simulation."""

from __future__ import annotations

import pytest

from conftest import ROOT
from drake_director.app.headless_run import HeadlessRun
from drake_director.app.operator_script import load_operator_script
from drake_director.config.scenario import load_scenario
from drake_director.core.task_sequence import load_sequence
from drake_director.core.tasks import Param
from sequence_helpers import handed_steps, plain_and_planned_steps, read_with
from drake_director.experiments.lever_support import LEVER_NOW, LEVER_PULLED_DEG, lever_goals, lever_run_support
from drake_director.experiments.manipulation_truth import ManipulationWatch


@pytest.mark.long
def test_the_approving_operator_pulls_the_lever_down_past_45_degrees_and_lets_it_up(tmp_path):
    script = load_operator_script(ROOT / "task_sequences" / "operators" / "surprise_lever_approve.yaml")
    watch = ManipulationWatch("surprise_lever", lever_goals())
    run = HeadlessRun(load_scenario("surprise_lever", trial=1), script, support=watch.support(lever_run_support()),
                      out_dir=tmp_path / "lever")
    try:
        result = run.run("surprise_lever", sim_limit=200.0)
        outcome = watch.outcome(run, result.change)
    finally:
        run.close()
    assert result.state == "finished", result.message
    pulled = [g["lever pulled"] for _, _, g in result.trace]
    assert max(pulled) > LEVER_PULLED_DEG  # down past 45 degrees against the spring
    assert result.change(LEVER_NOW) < 2.0  # and back up on its spring at the end
    # Pulled, standing, nothing but the hands and feet touching the wall or the lever.
    assert outcome.success, outcome.reasons
    assert result.actions["click"] == 2  # one click on the lever for each fit


def test_the_hand_parameter_picks_the_hand_of_every_one_handed_step_and_the_stance():
    sequence = load_sequence("surprise_lever")
    handed = handed_steps(sequence)
    assert len(handed) >= 8 and all(task.side == Param("hand") for task in handed)
    walk = next(task for task in plain_and_planned_steps(sequence) if type(task).__name__ == "PlanFootsteps")
    for hand in ("left", "right"):
        assert {read_with(sequence, hand, task, "side") for task in handed} == {hand}
        assert read_with(sequence, hand, walk, "frame") == f"stance_{hand}"


def test_an_operator_model_that_cannot_click_ends_the_run_saying_why(tmp_path):
    # Its rule clicks on the lever, but the valve scenario has none: the run ends at once with the
    # reason, instead of waiting on a prompt nobody will answer.
    script = load_operator_script(ROOT / "task_sequences" / "operators" / "surprise_lever_approve.yaml")
    run = HeadlessRun(load_scenario("valve"), script, support=lever_run_support(), log=False)
    try:
        result = run.run("surprise_lever", sim_limit=60.0)
    finally:
        run.close()
    assert result.state == "paused"
    assert "the operator model could not answer 'Click on the lever" in result.message
    assert "has none" in result.message  # the valve scenario has no lever
    assert result.sim_time < 10.0 and result.actions["click"] == 0
