"""A closed gripper holds with its hand's grip gains on top of the fingers'
servo gains; open, the fingers are as soft as their servo gains alone (in
arms_tucked they rest on each other while the robot walks)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from conftest import ROOT
from drake_director.config.robot_config import load_robot_config
from drake_director.config.scenario import load_scenario
from drake_director.sim.builder import build_sim
from drake_director.sim.gripper_squeeze import GripperSqueeze

ROBOT = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")


def squeeze_of(close_left: bool, finger_gap: float, finger_speed: float = 0.0) -> dict[str, float]:
    """The squeeze on each finger with the left fingers ``finger_gap`` short of closed and moving
    at ``finger_speed``, the left gripper commanded closed or open, the right open."""
    sim = build_sim(load_scenario("empty"), None, control="limp")
    joints = sim.joints
    squeeze = GripperSqueeze(ROBOT, joints)
    context = squeeze.CreateDefaultContext()
    x = np.zeros(joints.num_positions + joints.num_velocities)
    x[0] = 1.0  # the base's quaternion
    desired = np.zeros(2 * len(joints.actuated))
    left = ROBOT.hands["left"]
    for name in left.gripper_joints:
        j = joints.index[name]
        x[joints.q_index[j]] = left.gripper_closed - finger_gap
        x[joints.num_positions + joints.v_index[j]] = finger_speed
        if close_left:
            desired[list(joints.actuated).index(name)] = left.gripper_closed
    squeeze.get_input_port(0).FixValue(context, x)
    squeeze.get_input_port(1).FixValue(context, desired)
    u = squeeze.get_output_port().Eval(context)
    return {name: float(u[k]) for k, name in enumerate(joints.actuated)}


def test_a_closed_gripper_adds_its_grip_gains_about_the_closed_position():
    gains = ROBOT.hands["left"].grip_gains
    u = squeeze_of(close_left=True, finger_gap=0.01, finger_speed=0.02)
    for name in ROBOT.hands["left"].gripper_joints:
        assert u[name] == pytest.approx(gains.kp * 0.01 - gains.kd * 0.02) and u[name] > 0.0  # toward closed
    assert all(value == 0.0 for name, value in u.items() if name not in ROBOT.hands["left"].gripper_joints)


def test_an_open_gripper_adds_nothing_to_its_servo_gains():
    assert all(value == 0.0 for value in squeeze_of(close_left=False, finger_gap=0.05).values())


def test_a_robot_whose_hands_have_no_grip_gains_needs_no_squeeze():
    assert GripperSqueeze.needed(ROBOT)
    soft = dataclasses.replace(ROBOT, hands={side: dataclasses.replace(hand, grip_gains=None)
                                              for side, hand in ROBOT.hands.items()})
    assert not GripperSqueeze.needed(soft)
