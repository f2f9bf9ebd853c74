"""The controller's command channels: LCM bytes become typed commands, and
bytes that are no command are refused (Refused, naming what they were meant to be)."""

from __future__ import annotations

import numpy as np
import pytest

from drake_director.comms.lcmtypes import gripper_command_t, joint_trajectory_t, robot_stop_t
from drake_director.comms.refusals import Refused
from drake_director.control.command_decoding import decode_footsteps, decode_gripper, decode_plan, decode_stop
from drake_director.control.commands import FootstepCommand, JointTrajectoryCommand, LoadChange, StopCommand
from walking_helpers import footstep_message


def test_a_joint_plan_decodes_with_its_knots_by_joint():
    msg = joint_trajectory_t()
    msg.plan_id, msg.num_joints, msg.joint_name = 7, 2, ["a", "b"]
    msg.num_knots, msg.times, msg.positions = 3, [0.0, 1.0, 2.0], [[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]]
    command = decode_plan(msg.encode())
    assert isinstance(command, JointTrajectoryCommand)
    assert (command.plan_id, command.joint_names) == (7, ("a", "b"))
    np.testing.assert_array_equal(command.times, [0.0, 1.0, 2.0])
    np.testing.assert_array_equal(command.positions, [[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]])


def test_footsteps_and_stops_decode():
    command = decode_footsteps(footstep_message(3, [("left", [0.2, 0.1, 0.0], 0.1), ("right", [0.4, -0.1, 0.0], 0.0)])
                               .encode())
    assert isinstance(command, FootstepCommand) and command.sides == ("left", "right")
    assert command.positions.shape == (2, 3) and command.yaws == (0.1, 0.0)
    stop = robot_stop_t()
    stop.reason, stop.stop_id = "operator", 12
    assert decode_stop(stop.encode()) == StopCommand("operator", 12)


@pytest.mark.parametrize("data", [b"garbage", robot_stop_t().encode()[:10]], ids=["another type", "cut short"])
def test_bytes_that_are_no_command_are_refused_as_undecodable(data):
    with pytest.raises(Refused, match="undecodable stop message"):
        decode_stop(data)


def test_a_gripper_command_is_a_load_change():
    command = gripper_command_t()
    command.side, command.close = "left", True
    assert decode_gripper(command.encode()) == LoadChange()
    with pytest.raises(Refused, match="undecodable gripper message"):
        decode_gripper(b"")
