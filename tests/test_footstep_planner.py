"""The footstep planner's plans respect the step limits, and the robot walks them."""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.math import RollPitchYaw

from drake_director.comms.lcmtypes import plan_status_t
from drake_director.planning.footsteps import footstep_message, plan_footsteps
from drake_director.app.in_process import InProcessSystem
from walking_helpers import sole_poses


@pytest.fixture
def robot():
    run = InProcessSystem.sim_only(scenario="empty", base="floating")
    run.advance(0.5)
    return run


def mid_and_yaw(soles):
    mid = (soles["left"].translation() + soles["right"].translation())[:2] / 2
    yaws = [RollPitchYaw(X.rotation()).yaw_angle() for X in soles.values()]
    return mid, float(np.mean(yaws))


@pytest.mark.parametrize("goal, yaw", [((2.0, 0.0), 0.0), ((0.0, 0.0), np.pi / 2), ((1.0, 0.5), 0.5)])
def test_plans_respect_the_limits_and_end_at_the_goal(robot, goal, yaw):
    soles = sole_poses(robot)
    limits = robot.sim.robot.balance.steps
    mid0, _ = mid_and_yaw(soles)
    target = mid0 + np.array(goal)
    steps = plan_footsteps(soles, target, yaw, limits)  # checks the limits itself
    sides = [s.side for s in steps]
    assert all(a != b for a, b in zip(sides, sides[1:]))
    final = dict(soles)
    for step in steps:
        final[step.side] = step.X_WS
    mid, final_yaw = mid_and_yaw(final)
    np.testing.assert_allclose(mid, target, atol=1e-9)
    assert final_yaw == pytest.approx(yaw, abs=1e-9)
    if goal == (2.0, 0.0):
        forward = [(s.X_WS.translation()[0]) for s in steps]
        assert np.all(np.diff(forward) >= -1e-9)
        assert len(steps) >= 2.0 / limits.max_forward


def test_the_robot_walks_a_planned_turn_and_arrives(robot):
    soles = sole_poses(robot)
    mid0, _ = mid_and_yaw(soles)
    steps = plan_footsteps(soles, mid0 + [0.3, 0.0], np.pi / 2, robot.sim.robot.balance.steps)
    robot.publish_plan(footstep_message(8, steps))
    for _ in range(200):
        robot.advance(0.25)
        if robot.messages.plan_status.last.plan_id == 8 and robot.messages.plan_status.last.status != plan_status_t.EXECUTING:
            break
    assert robot.messages.plan_status.last.status == plan_status_t.SUCCEEDED, robot.messages.plan_status.last.reason
    mid, yaw = mid_and_yaw(sole_poses(robot))
    assert np.linalg.norm(mid - (mid0 + [0.3, 0.0])) < 0.05
    assert yaw == pytest.approx(np.pi / 2, abs=np.radians(5))
