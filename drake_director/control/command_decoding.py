"""LCM bytes on the controller's command channels -> typed commands.

The system layer's job (command_screen.py screens every message on these
channels, controller_system.py subscribes): the control logic takes
commands.py's values. Bytes that do not decode raise ``Refused``, with
what they were meant to be, for the screen to count and report.
"""

from __future__ import annotations

import struct
from typing import Callable, TypeVar

import numpy as np

from drake_director.comms.lcmtypes import footstep_plan_t, gripper_command_t, joint_trajectory_t, robot_stop_t
from drake_director.comms.refusals import Refused
from drake_director.control.commands import FootstepCommand, HandPush, JointTrajectoryCommand, LoadChange, StopCommand

_UNDECODABLE = (ValueError, IndexError, struct.error, TypeError, OverflowError, MemoryError)
"""What lcm-gen's decoders (and the arrays made of what they decode) raise on bytes of another type or cut short."""
_M = TypeVar("_M")


def decoded(what: str, data: bytes, decode: Callable[[bytes], _M]) -> _M:
    """``decode(data)``, or Refused naming ``what`` it was meant to be."""
    try:
        return decode(data)
    except Refused:
        raise
    except _UNDECODABLE as e:
        raise Refused(f"undecodable {what} message ({type(e).__name__}: {e})") from None


def joint_trajectory_command(msg: joint_trajectory_t) -> JointTrajectoryCommand:
    positions = np.asarray(msg.positions, dtype=float).reshape(msg.num_knots, msg.num_joints)
    push = HandPush.checked(msg.push_side, msg.push_direction, msg.push_force, msg.push_guard,
                            msg.push_hold_orientation) if msg.push_side else None
    return JointTrajectoryCommand(int(msg.plan_id), tuple(msg.joint_name), np.asarray(msg.times, dtype=float),
                                  positions, push)


def footstep_command(msg: footstep_plan_t) -> FootstepCommand:
    n = msg.num_steps
    return FootstepCommand(int(msg.plan_id), tuple(msg.side), np.asarray(msg.position, dtype=float).reshape(n, 3),
                           tuple(map(float, msg.yaw)), np.asarray(msg.normal, dtype=float).reshape(n, 3),
                           tuple(map(float, msg.swing_height)),
                           tuple(map(float, msg.step_duration)), tuple(map(float, msg.transfer_duration)))


def decode_plan(data: bytes) -> JointTrajectoryCommand:
    return joint_trajectory_command(decoded("plan", data, joint_trajectory_t.decode))


def decode_footsteps(data: bytes) -> FootstepCommand:
    return footstep_command(decoded("footsteps", data, footstep_plan_t.decode))


def decode_stop(data: bytes) -> StopCommand:
    msg = decoded("stop", data, robot_stop_t.decode)
    return StopCommand(msg.reason, int(msg.stop_id))


def decode_gripper(data: bytes) -> LoadChange:
    """A gripper command changes the load (the gripper's servo reads the command itself)."""
    decoded("gripper", data, gripper_command_t.decode)
    return LoadChange()
