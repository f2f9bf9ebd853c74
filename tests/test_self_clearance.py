"""A reach never passes one of the robot's links through another: where the
straight reach would (a plug carried across the body by the right hand, the
forearm through the pelvis: the robot was knocked over), the arm goes around
the robot, and where it cannot, the plan says so and is not feasible."""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.math import RigidTransform

from conftest import ROOT
from drake_director.config.robot_config import load_robot_config
from drake_director.planning.ik import IkSolver
from drake_director.planning.joint_plans import SELF_CLEARANCE, JointPlanner, load_postures
from ik_helpers import standing_state

ROBOT = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")


@pytest.fixture(scope="module")
def planner() -> JointPlanner:
    return JointPlanner(IkSolver(ROBOT), exclude={j for h in ROBOT.hands.values() for j in h.gripper_joints})


def hands_ready(planner: JointPlanner) -> np.ndarray:
    ik = planner.ik
    q = ik.q_from_state(standing_state()[0])
    postures = load_postures(ROBOT.postures_path(), ROBOT.joint_names)
    for joint, angle in {**ROBOT.nominal_posture.joints, **postures["hands_ready"]}.items():
        q[ik.q_index(joint)] = angle
    return q


def test_a_right_hand_carried_low_across_the_body_goes_around_the_pelvis(planner):
    q0 = hands_ready(planner)
    X0 = planner.ik.frame_pose(q0, "r_grasp")
    goal = RigidTransform(X0.rotation(), X0.translation() + [0.0, 0.45, -0.2])  # 45 cm left, 20 cm down
    plan = planner.reach(q0, "right", goal)
    assert plan.feasible, plan.summary()
    assert "pelvis and r_larm" in plan.note and "goes around the robot" in plan.note  # straight, it went through
    closest, pair, _ = planner.self_clearance(q0, plan, side="right")
    assert closest >= SELF_CLEARANCE, pair
    q_end = q0.copy()
    for name, value in zip(plan.joint_names, plan.positions[-1]):
        q_end[planner.ik.q_index(name)] = value
    X = planner.ik.frame_pose(q_end, "r_grasp")
    assert np.linalg.norm(X.translation() - goal.translation()) < 0.006
    assert (goal.rotation().inverse() @ X.rotation()).ToAngleAxis().angle() < 0.025


def test_a_reach_the_arm_cannot_make_clear_of_the_robot_is_not_feasible_and_says_where_it_met(planner):
    ik = planner.ik
    q0 = ik.q_from_state(standing_state()[0])  # the model's default stand, the arms hanging
    X0 = ik.frame_pose(q0, "r_grasp")
    plan = planner.reach(q0, "right", RigidTransform(X0.rotation(), X0.translation() + [0.0, 0.45, -0.05]))
    assert not plan.feasible
    assert "self clearance (pelvis|r_larm" in plan.summary()


def test_a_reach_clear_of_the_robot_is_the_straight_one(planner):
    q0 = hands_ready(planner)
    X0 = planner.ik.frame_pose(q0, "r_grasp")
    plan = planner.reach(q0, "right", RigidTransform(X0.rotation(), X0.translation() + [0.15, 0.3, 0.0]))
    assert plan.feasible and plan.note == ""
    assert planner.self_clearance(q0, plan)[0] >= SELF_CLEARANCE
