"""The valve experiment's feature set 1 (teleoperation) through the teleop
panel, headless: the operator model places a walking goal and a goal ring
on the wheel by eye, then turns the DRC's full turn in teleop steps (each
hand goal solved by the whole-body IK, approved and executed) and as many
grasps as the arm needs; the wheel's turn is read from the simulation."""

from __future__ import annotations

import pytest

from drake_director.experiments.valve_experiment import SUCCESS_TOLERANCE_DEG, feature_set, run_trial
from drake_director.tasks import PlanTeleopGoal, PlanTurn, TeleopTurn


def test_feature_set_1_has_no_affordance_planner_only_teleop_goals():
    sequence, script = feature_set(1, "right", 360.0)
    tasks = [task for _, task in sequence.tasks.leaves()]
    assert not any(isinstance(task, PlanTurn) for task in tasks)
    (turn,) = [task for task in tasks if isinstance(task, TeleopTurn)]
    assert (turn.side, turn.affordance, turn.angle) == ("right", "hand goal", 360.0)
    assert any(isinstance(task, PlanTeleopGoal) for task in tasks)  # the hand backed out of the wheel too
    assert {rule.place for rule in script.prompts if rule.place} == {"walk goal", "hand goal"}


@pytest.mark.long
def test_feature_set_1_turns_the_full_turn_in_teleop_steps_and_regrasps():
    result = run_trial(1, 1, angle=360.0)
    assert result.state == "finished", result.message
    assert result.success and abs(result.turned_deg - 360.0) <= SUCCESS_TOLERANCE_DEG, result.turned_deg
    grasps = [line for line in result.log if "grasp" in line and "turned" in line and "so far" in line]
    assert len(grasps) >= 2, grasps  # the wrist's travel ended a grasp: open, back out, grasp again
    assert any("reaches no further" in line for line in result.log)
    # Every motion of the turn was a teleop goal's whole-body solution, none a planned turn.
    assert not any(": turn hand goal" in line for line in result.log)
