"""The robot side of the LCM interface, as Drake systems.

RobotStateEncoder turns the plant's state into robot_state_t messages (sent by
an LcmMessagePublisher); JointCommandReceiver turns joint_command_t messages
into the plant's PD targets, refusing bad commands without stopping the sim;
SimStatusPublisher reports the receiver's counters, the real-time rate and
where the wall time of a sim second went.
The encoding convention is documented in drake_director/comms/lcmtypes/*.lcm.
"""

from __future__ import annotations

import collections
import logging
import math
import struct
import time

import numpy as np
from pydrake.common.value import AbstractValue
import lcm
from pydrake.math import RigidTransform
from pydrake.systems.framework import Context, DiscreteValues, EventStatus, LeafSystem

from drake_director.robot.joint_map import JointMap
from drake_director.comms.lcm_handle import subscribe
from drake_director.comms.refusals import Refusals
from drake_director.comms.lcmtypes import gripper_command_t, joint_command_t, robot_state_t, sim_status_t
from drake_director.config.robot_config import RobotConfig
from drake_director.control.wall_account import ControllerLoad, WallAccount, thread_schedstat

_log = logging.getLogger(__name__)


class RobotStateEncoder(LeafSystem):
    """Plant state and applied actuation in; a robot_state_t message out.

    Input ``state``: the robot instance's [q; v]. Input ``actuation``: the
    instance's net actuation (actuator order). For a welded base, the base
    pose is the weld's, given at construction.
    """

    def __init__(self, robot_name: str, joints: JointMap, X_WB_fixed: RigidTransform | None, session_id: int = 0):
        super().__init__()
        self._session_id = session_id
        self._name = robot_name
        self._joints = joints
        self._X_WB_fixed = X_WB_fixed
        nq = len(joints.names) + (7 if joints.floating_base else 0)
        nv = len(joints.names) + (6 if joints.floating_base else 0)
        self._nq = nq
        self._state = self.DeclareVectorInputPort("state", nq + nv)
        self._actuation = self.DeclareVectorInputPort("actuation", len(joints.actuated))
        self.DeclareAbstractOutputPort(
            "robot_state", lambda: AbstractValue.Make(robot_state_t()), self._calc
        )

    def _calc(self, context: Context, output: AbstractValue) -> None:
        j = self._joints
        x = self._state.Eval(context)
        q, v = x[: self._nq], x[self._nq :]
        msg = robot_state_t()
        msg.utime = int(round(context.get_time() * 1e6))
        msg.session_id = self._session_id
        msg.robot_name = self._name
        msg.floating_base = j.floating_base
        if j.floating_base:
            msg.base_quaternion = (q[0:4] / np.linalg.norm(q[0:4])).tolist()
            msg.base_position = q[4:7].tolist()
            msg.base_angular_velocity = v[0:3].tolist()
            msg.base_linear_velocity = v[3:6].tolist()
        else:
            X = self._X_WB_fixed
            msg.base_position = X.translation().tolist()
            msg.base_quaternion = X.rotation().ToQuaternion().wxyz().tolist()
            msg.base_linear_velocity = [0.0, 0.0, 0.0]
            msg.base_angular_velocity = [0.0, 0.0, 0.0]
        effort = np.zeros(len(j.names))
        effort[j.actuated_to_joint] = self._actuation.Eval(context)
        msg.num_joints = len(j.names)
        msg.joint_name = list(j.names)
        msg.joint_position = q[j.q_index].tolist()
        msg.joint_velocity = v[j.v_index].tolist()
        msg.joint_effort = effort.tolist()
        output.set_value(msg)


class CommandRejected(ValueError):
    """A joint command that the robot refuses, with the reason."""


def decode_joint_command(data: bytes, joints: JointMap) -> tuple[list[int], np.ndarray, np.ndarray]:
    """Validates a joint_command_t; returns joint indices, positions, velocities."""
    try:
        msg = joint_command_t.decode(data)
    except (ValueError, IndexError, TypeError, struct.error) as e:
        raise CommandRejected(f"undecodable joint_command_t ({e})") from e
    names = list(msg.joint_name)
    if not len(names) == len(msg.position) == len(msg.velocity):
        raise CommandRejected(f"{len(names)} joints with {len(msg.position)} positions and "
                              f"{len(msg.velocity)} velocities")
    if len(set(names)) != len(names):
        raise CommandRejected("a joint is named twice")
    index = joints.index
    unknown = [n for n in names if n not in index]
    if unknown:
        raise CommandRejected(
            f"unknown joint(s) {', '.join(unknown)}; the robot's joints are {', '.join(joints.names)}"
        )
    position = np.asarray(msg.position, dtype=float)
    velocity = np.asarray(msg.velocity, dtype=float)
    if not (np.all(np.isfinite(position)) and np.all(np.isfinite(velocity))):
        bad = [n for n, p, w in zip(names, position, velocity) if not (math.isfinite(p) and math.isfinite(w))]
        raise CommandRejected(f"NaN or infinite target for {', '.join(bad)}")
    idx = [index[n] for n in names]
    limit = joints.velocity_limit[idx]
    too_fast = np.abs(velocity) > limit
    if np.any(too_fast):
        k = int(np.argmax(too_fast))
        raise CommandRejected(f"{names[k]}'s velocity target {velocity[k]:.3g} is past its limit {limit[k]:.3g}")
    return idx, position, velocity


class JointCommandReceiver(LeafSystem):
    """joint_command_t and gripper_command_t messages in; the plant's PD
    desired state out.

    Subscribes on ``handle`` (pumped by the diagram's LcmPump) and keeps
    every message that arrived since the last step, so that none is missed
    and each refusal is counted. Only ``servo_joints`` take commands (under
    the balance controller: the grippers); targets are clamped into the
    joint limits. Discrete state: [q_desired, v_desired (joints), accepted,
    rejected]. Output ``desired_state``: [q_d; v_d] in actuator order, for
    the plant's desired-state input. Output ``counters``: [accepted,
    rejected]. ``last_rejection`` holds the reason of the last refusal;
    ``driven_by`` says there what moves the other joints.
    """

    def __init__(
        self,
        handle: lcm.LCM,
        robot: RobotConfig,
        joints: JointMap,
        q_initial: np.ndarray,
        poll_period: float,
        servo_joints: set[str],
        driven_by: str = "the balance controller",
        refusals: Refusals | None = None,
    ):
        super().__init__()
        self._refusals = refusals if refusals is not None else Refusals()
        self._channel = {"joints": robot.channels.command, "gripper": robot.channels.gripper}
        self._joints = joints
        self._robot = robot
        self._servo = servo_joints
        self._driven_by = driven_by
        self._inbox: collections.deque[tuple[str, bytes]] = collections.deque()
        self.last_rejection = ""
        n = len(joints.names)
        self._n = n
        initial = np.concatenate([joints.clamp(np.asarray(q_initial, dtype=float)), np.zeros(n), [0.0, 0.0]])
        self._xd = self.DeclareDiscreteState(initial)
        self.DeclarePeriodicDiscreteUpdateEvent(poll_period, 0.0, self._update)
        act = joints.actuated_to_joint
        self.DeclareVectorOutputPort(
            "desired_state",
            2 * len(act),
            lambda c, out: out.SetFromVector(
                np.concatenate([c.get_discrete_state(self._xd).value()[act],
                                c.get_discrete_state(self._xd).value()[n + act]])
            ),
            prerequisites_of_calc={self.xd_ticket()},
        )
        self.DeclareVectorOutputPort(
            "counters",
            2,
            lambda c, out: out.SetFromVector(c.get_discrete_state(self._xd).value()[2 * n :]),
            prerequisites_of_calc={self.xd_ticket()},
        )
        subscribe(handle, robot.channels.command, lambda d: self._inbox.append(("joints", d)))
        subscribe(handle, robot.channels.gripper, lambda d: self._inbox.append(("gripper", d)))

    def _decode(self, kind: str, data: bytes) -> tuple[list[int], np.ndarray, np.ndarray]:
        if kind == "gripper":
            return decode_gripper_command(data, self._robot, self._joints)
        idx, q, v = decode_joint_command(data, self._joints)
        refused = [self._joints.names[i] for i in idx if self._joints.names[i] not in self._servo]
        if refused:
            raise CommandRejected(
                f"{', '.join(refused)} follow(s) {self._driven_by}, not joint commands; "
                "commit a plan to move them"
            )
        return idx, q, v

    def _update(self, context: Context, discrete_state: DiscreteValues) -> EventStatus:
        if not self._inbox:
            return EventStatus.DidNothing()
        x = discrete_state.get_mutable_vector(self._xd).get_mutable_value()
        n = self._n
        while self._inbox:
            kind, data = self._inbox.popleft()
            try:
                idx, q, v = self._decode(kind, data)
            except CommandRejected as e:
                x[2 * n + 1] += 1
                self.last_rejection = str(e)
                self._refusals.refuse(self._channel[kind], str(e))
                continue
            targets = x[:n].copy()
            targets[idx] = q
            x[idx] = self._joints.clamp(targets)[idx]
            x[n + np.asarray(idx, dtype=int)] = v
            x[2 * n] += 1
        return EventStatus.Succeeded()


def decode_gripper_command(data: bytes, robot: RobotConfig, joints: JointMap):
    """A gripper_command_t as joint targets for that hand's fingers."""
    try:
        msg = gripper_command_t.decode(data)
    except (ValueError, IndexError, TypeError, struct.error) as e:
        raise CommandRejected(f"undecodable gripper_command_t ({e})") from e
    hand = robot.hands.get(msg.side)
    if hand is None:
        raise CommandRejected(f"no hand '{msg.side}'; hands are {', '.join(robot.hands)}")
    target = hand.gripper_closed if msg.close else hand.gripper_open
    index = joints.index
    idx = [index[j] for j in hand.gripper_joints]
    return idx, np.full(len(idx), target), np.zeros(len(idx))


class SimStatusPublisher(LeafSystem):
    """Publishes sim_status_t: command counters, the measured real-time rate
    and, over each period, the wall time of a sim second by part: what the
    sim's systems added to ``account``, the controller's ``load()`` (when
    there is a ``controller`` ticking every ``controller_period`` s), and the
    kernel's account of this thread (it runs on the sim's thread)."""

    def __init__(
        self,
        handle: lcm.LCM,
        channel: str,
        scenario: str,
        base_mode: str,
        period: float,
        receiver: JointCommandReceiver,
        account: WallAccount | None = None,
        controller=None,
        controller_period: float = 0.0,
        refusals: Refusals | None = None,
    ):
        super().__init__()
        self._refusals = refusals if refusals is not None else Refusals()
        self._handle = handle
        self._channel = channel
        self._scenario = scenario
        self._base_mode = base_mode
        self._receiver = receiver
        self._account = account or WallAccount()
        self._controller = controller
        self._controller_period = controller_period
        self._counters = self.DeclareVectorInputPort("counters", 2)
        self._last_wall: float | None = None
        self._last_sim = 0.0
        self._last_parts = dict(self._account.seconds)
        self._last_sched = (0.0, 0.0)
        self._last_load = ControllerLoad()
        self.DeclarePeriodicPublishEvent(period, 0.0, self._publish)

    def _split(self, msg: sim_status_t, wall: float, sim: float) -> None:
        """Fills the wall time split of the last ``wall`` s, ``sim`` s of sim time."""
        parts, sched = dict(self._account.seconds), thread_schedstat()
        load = self._controller.load() if self._controller is not None else ControllerLoad()
        spent = {k: parts[k] - self._last_parts[k] for k in parts}
        on_core, cpu_wait = (now - before for now, before in zip(sched, self._last_sched))
        last = self._last_load
        self._last_parts, self._last_sched, self._last_load = parts, sched, load
        if sim <= 0.0 or sched == (0.0, 0.0):  # (no schedstat here: leave the split out)
            return
        per_sim_s = 1000.0 / sim
        # Off a core and not waiting for one: asleep, keeping to real time, or
        # waiting for the controller's torques (which counts as waiting).
        idle = max(0.0, wall - on_core - cpu_wait - (load.sim_asleep - last.sim_asleep))
        msg.controller_wait_ms = spent["controller_wait"] * per_sim_s
        msg.sensors_ms = spent["sensors"] * per_sim_s
        msg.publish_ms = spent["publish"] * per_sim_s
        msg.idle_ms = idle * per_sim_s
        msg.step_ms = max(0.0, wall - sum(spent.values()) - idle) * per_sim_s
        msg.cpu_wait_ms = cpu_wait * per_sim_s
        if self._controller is not None:
            msg.controller_period_ms = self._controller_period * 1000.0
            ticks = load.ticks - last.ticks
            msg.controller_tick_ms = (load.busy - last.busy) * 1000.0 / ticks if ticks > 0 else 0.0
            msg.controller_tick_max_ms = self._controller.take_max_tick() * 1000.0
            msg.controller_cpu_wait_ms = (load.cpu_wait - last.cpu_wait) * per_sim_s

    def _publish(self, context: Context) -> EventStatus:
        started = time.perf_counter()
        now = time.monotonic()
        t = context.get_time()
        rate = 0.0
        if self._last_wall is not None and now > self._last_wall:
            rate = (t - self._last_sim) / (now - self._last_wall)
        accepted, rejected = self._counters.Eval(context)
        msg = sim_status_t()
        first = self._last_wall is None  # (the first status only starts the account)
        self._split(msg, 0.0 if first else now - self._last_wall, 0.0 if first else t - self._last_sim)
        self._last_wall, self._last_sim = now, t
        msg.utime = int(round(t * 1e6))
        msg.scenario = self._scenario
        msg.base_mode = self._base_mode
        msg.realtime_rate = rate
        msg.commands_accepted = int(accepted)
        msg.commands_rejected = int(rejected)
        msg.last_rejection = self._receiver.last_rejection
        refused = self._refusals.snapshot()
        msg.num_refusal_channels = len(refused)
        msg.refusal_channel = [r.channel for r in refused]
        msg.refusal_count = [r.count for r in refused]
        msg.refusal_reason = [r.last_reason[:500] for r in refused]
        health = self._controller.health() if self._controller is not None else None
        msg.controller_ok = health.ok if health is not None else True
        msg.controller_problem = health.problem if health is not None else ""
        msg.controller_restarts = health.restarts if health is not None else 0
        self._handle.publish(self._channel, msg.encode())
        self._account.add("publish", time.perf_counter() - started)
        return EventStatus.Succeeded()


__all__ = [
    "CommandRejected",
    "JointCommandReceiver",
    "RobotStateEncoder",
    "SimStatusPublisher",
    "decode_joint_command",
]
