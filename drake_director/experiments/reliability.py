"""The reliability checks' parts, shared by tests/test_robot_reliability.py
and tools/bench_reliability.py: storms of malformed messages for each
channel the robot side takes, paced so that LCM's queues keep every one,
and the processes a test finds and kills.

Each storm is made from a message the robot must refuse even when it
decodes (a plan of another session, a joint command to a balanced joint, a
request for a sensor the robot lacks...), so that every message of it must
show up in the robot's refusal counts, except the stops: a stop that
decodes is obeyed (stopping is always safe), so only the undecodable ones
are refused.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from drake_director.comms.fuzzing import storm
from drake_director.comms.lcm_handle import handle_pending
from drake_director.comms.lcmtypes import (controller_command_t, footstep_plan_t, gripper_command_t,
                                           joint_command_t, joint_trajectory_t, robot_stop_t, sensor_request_t)
from drake_director.config.robot_config import RobotConfig

BATCH = 50
"""Messages sent before a pause (LCM keeps a thousand per subscription between the sim's pumps)."""
PAUSE = 0.02
"""Wall seconds between batches."""


@dataclass
class Storm:
    channel: str
    messages: list[bytes]
    refusals_expected: int
    """How many of them the robot must count as refused."""


def robot_storms(robot: RobotConfig, count: int, seed: int = 0) -> list[Storm]:
    """A storm of ``count`` malformed messages for each channel the robot side takes."""
    ch = robot.channels
    balanced = next(j for j in robot.joint_names
                    if all(j not in hand.gripper_joints for hand in robot.hands.values()))
    command = joint_command_t()
    command.num_joints, command.joint_name, command.position, command.velocity = 1, [balanced], [0.1], [0.0]
    gripper = gripper_command_t()
    gripper.side, gripper.close = "no_such_hand", True
    plan = joint_trajectory_t()  # of another session of the robot: refused, however it is bent
    plan.session_id, plan.state_utime, plan.plan_id = -7, 1_000_000, 1
    plan.num_joints, plan.joint_name, plan.num_knots = 2, [balanced, balanced], 3
    plan.times, plan.positions = [0.0, 1.0, 2.0], [[0.0, 0.0], [0.1, 0.1], [0.2, 0.2]]
    steps = footstep_plan_t()
    steps.session_id, steps.state_utime, steps.plan_id, steps.num_steps = -7, 1_000_000, 2, 2
    steps.side, steps.position, steps.yaw = ["left", "right"], [[0.2, 0.1, 0.0], [0.4, -0.1, 0.0]], [0.0, 0.0]
    steps.normal = [[0.0, 0.0, 1.0]] * 2
    steps.swing_height, steps.step_duration, steps.transfer_duration = [0.05] * 2, [0.8] * 2, [0.6] * 2
    request = sensor_request_t()
    request.sensor = "no_such_sensor"
    restart = controller_command_t()
    restart.command = "restart"  # refused while the controller runs
    stop = robot_stop_t()
    stop.reason, stop.stop_id = "fuzz", 1
    storms = [Storm(c, storm(m, count, seed + k), count) for k, (c, m) in enumerate(
        [(ch.command, command), (ch.gripper, gripper), (ch.plan, plan), (ch.footsteps, steps),
         (ch.sensor_request, request), (ch.controller_command, restart)])]
    stops = storm(stop, count, seed + 99)
    storms.append(Storm(ch.stop, stops, sum(1 for m in stops if not _decodes(robot_stop_t, m))))
    return storms


def _decodes(lcm_type, data: bytes) -> bool:
    try:
        lcm_type.decode(data)
        return True
    except Exception:  # noqa: BLE001 - whatever the decoder raises
        return False


def send_paced(handle, channel: str, messages: list[bytes]) -> None:
    """Publishes ``messages`` in batches, draining ``handle``'s own subscriptions between them."""
    for k in range(0, len(messages), BATCH):
        for data in messages[k:k + BATCH]:
            handle.publish(channel, data)
        time.sleep(PAUSE)
        handle_pending(handle)


def descendants(pid: int) -> list[int]:
    """Every process below ``pid`` (Linux /proc), children first."""
    found: list[int] = []
    todo = [pid]
    while todo:
        parent = todo.pop()
        for task in Path(f"/proc/{parent}/task").glob("*"):
            try:
                children = [int(c) for c in (task / "children").read_text().split()]
            except OSError:
                continue
            found.extend(children)
            todo.extend(children)
    return found


def controller_child(sim_pid: int) -> int:
    """The pid of the balance controller's process under a ``drake-director sim``."""
    for pid in descendants(sim_pid):
        try:
            cmdline = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if b"drake_director.control.controller_process:_serve" in cmdline:
            return pid
    raise LookupError(f"no controller process under pid {sim_pid}")
