"""The door sequence end to end, headless (sim, planner and core in lock
step, a scripted operator clicking on the door once per fit and approving
the rest): fit, walk, refit and fit the frame, press the handle past the
latch, swing the door ajar with it held, let the handle up and go, push the
door wide with the other hand, fit how far it opened, walk through, stand.
The door's and the handle's angles, the pelvis past the threshold and the
robot's contacts are read from the simulation."""

from __future__ import annotations

import pytest

from conftest import ROOT
from drake_director.app.headless_run import HeadlessRun
from drake_director.app.operator_script import load_operator_script
from drake_director.config.scenario import load_scenario
from drake_director.core.task_sequence import load_sequence
from drake_director.experiments.door_support import HANDLE_PRESSED, door_goals, door_run_support
from drake_director.experiments.manipulation_truth import ManipulationWatch
from sequence_helpers import handed_steps, plain_and_planned_steps, read_with


@pytest.mark.long
def test_the_approving_operator_unlatches_the_door_pushes_it_open_and_walks_through(tmp_path):
    script = load_operator_script(ROOT / "task_sequences" / "operators" / "door_approve.yaml")
    watch = ManipulationWatch("door", door_goals())
    run = HeadlessRun(load_scenario("door", trial=1), script, support=watch.support(door_run_support()),
                      out_dir=tmp_path / "door")
    try:
        result = run.run("door", sim_limit=400.0)
        outcome = watch.outcome(run, result.change)
    finally:
        run.close()
    assert result.state == "finished", result.message
    # Latched through the walk, the refits and the press: the door first moved with the handle past 45 degrees.
    first_move = next(t for t, _, g in result.trace if g["door opened"] > 1.5)
    assert max(g["handle pressed"] for t, _, g in result.trace if t <= first_move) > 45.0
    assert result.change(HANDLE_PRESSED) < 5.0  # and let back up
    # Open past 70 degrees, the pelvis 1 m through, standing, nothing but hands and feet touching.
    assert outcome.success, outcome.reasons
    assert result.actions["click"] == 2  # one click on the door for each fit


@pytest.mark.long
def test_a_press_short_of_the_latch_pauses_at_the_swing_and_continuing_presses_again_then_swings(tmp_path):
    from drake_director.app.operator_script import OperatorRule
    from drake_director.experiments.door_support import door_opened_deg

    script = load_operator_script(ROOT / "task_sequences" / "operators" / "door_approve.yaml")
    script.params["handle_turn"] = 35.0  # the operator presses short of the latch's 45 degrees
    # Told the door is still latched, the operator raises handle_turn and continues.
    script.pauses.append(OperatorRule(pattern="still latched", params={"handle_turn": 60.0}, resume=True))
    watch = ManipulationWatch("door", door_goals())
    run = HeadlessRun(load_scenario("door", trial=1), script, support=watch.support(door_run_support()),
                      out_dir=tmp_path / "door")

    class Ajar:  # the run stops once the door swings past 8 degrees (the rest is the test above's)
        def is_set(self) -> bool:
            return (door_opened_deg(run) or 0.0) > 8.0

    try:
        result = run.run("door", sim_limit=200.0, stop=Ajar())
    finally:
        run.close()
    failed = [e for e in result.events if e.kind == "task_ended" and e.message.startswith("failed")]
    assert len(failed) == 1 and "still latched" in failed[0].message, [e.message for e in failed]
    assert failed[0].path.endswith("finish the swing")
    assert result.actions["resume"] == 1
    paused_at = failed[0].time
    before = [g for t, _, g in result.trace if t <= paused_at]
    after = [g for t, _, g in result.trace if t > paused_at]
    # Short of the latch: the handle went down about 35 degrees, the door did not move.
    assert 25.0 < max(g["handle pressed"] for g in before) < 45.0
    assert max(g["door opened"] for g in before) < 1.5
    # Continued: pressed again to 60 from the handle's rest (not 60 more), then the door swung open.
    assert 50.0 < max(g["handle pressed"] for g in after) < 70.0
    assert max(g["door opened"] for g in after) > 5.0  # (the run stops at 8, sampled every 0.1 s)
    assert watch.outcome(run, result.change).standing


def test_one_hand_parameter_picks_the_hand_of_every_one_handed_step_and_the_stance():
    from drake_director.core.tasks import Param, Template
    from drake_director.tasks import ChoosePushHand, PlanFootsteps, PlanPush

    sequence = load_sequence("door")
    leaves = plain_and_planned_steps(sequence)
    handed = handed_steps(sequence)
    assert len(handed) >= 10 and all(task.side in (Param("hand"), Param("push_side")) for task in handed)
    (push,) = [task for task in leaves if isinstance(task, PlanPush)]
    assert push.side == Param("push_side")  # the pushing hand, chosen as the push begins
    (choose,) = [task for task in leaves if isinstance(task, ChoosePushHand)]
    assert leaves.index(choose) < leaves.index(push)
    walks = [task for task in leaves if isinstance(task, PlanFootsteps)]
    assert [walk.frame for walk in walks] == [Template("stance_{hand}"), "before"]  # to the handle; back from the wall
    assert sequence.params.property("hand").choices == ("left", "right")
    for hand in ("left", "right"):
        sides = {read_with(sequence, hand, task, "side") for task in handed if task.side == Param("hand")}
        assert sides == {hand}


@pytest.mark.parametrize("hinge, hand, pusher", [
    ("left", "left", "right"),  # the handle left of the middle: the right hand is on the hinge's side
    ("left", "right", "right"),  # the left shoulder would stand beside the door: the right hand pushes again
    ("right", "right", "left"),  # the mirrored door: the mirrored plan
    ("right", "left", "left"),
])
def test_the_pushing_hand_is_the_one_on_the_hinges_side_unless_the_operator_says(hinge, hand, pusher):
    from drake_director.tasks.planning import pushing_hand

    assert pushing_hand(hand, "auto", hinge) == pusher
    other = "right" if hand == "left" else "left"
    assert pushing_hand(hand, "other", hinge) == other
    assert pushing_hand(hand, "same", hinge) == hand


def test_a_pushing_hand_asked_of_an_unknown_mode_says_what_it_takes():
    from drake_director.tasks.planning import pushing_hand

    with pytest.raises(ValueError, match="a mode in"):
        pushing_hand("left", "both", "left")
