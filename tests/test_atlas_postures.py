"""Atlas's named postures: no link of the robot touches another in them
(two links pressed together make the arm push against its posture for as
long as it holds it, and slow the sim's contact solver). The terrain's and
egress's ``arms_tucked`` is the exception the postures file explains: its
hands meet and the wrists give until the fingers rest on each other, and
the walking on blocks is tuned with the arms so; the stairs' ``arms_folded``
is the same fold with the hands clear."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT
from drake_director.config.robot_config import load_robot_config
from drake_director.planning.collision import CollisionReach
from drake_director.planning.joint_plans import load_postures

ROBOT = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")


@pytest.fixture(scope="module")
def checker() -> CollisionReach:
    """The planner's own collision model of the robot (no world around it)."""
    return CollisionReach(ROBOT, [])


def posed(checker: CollisionReach, name: str) -> np.ndarray:
    plant, context = checker.plant, checker.plant_context
    plant.SetPositions(context, plant.GetDefaultPositions())  # the model's default stand
    for joint, angle in load_postures(ROBOT.postures_path(), ROBOT.joint_names)[name].items():
        plant.GetJointByName(joint).set_angle(context, angle)
    return plant.GetPositions(context)


@pytest.mark.parametrize("name", ["nominal", "hands_ready", "look_down", "arms_folded"])
def test_no_link_touches_another_in_the_named_posture(checker, name):
    assert checker.distance(posed(checker, name)) > 0.02


def test_the_tucked_arms_hands_meet_as_the_postures_file_says(checker):
    assert checker.distance(posed(checker, "arms_tucked")) < 0.0
