"""A footstep planner for flat ground: from the current stance to a goal pose.

The point midway between the soles travels on a straight line (and turns
evenly) from where it is to the goal; each step moves one foot to its side
of that point, at most a step's length, width change and turn at a time,
and a last step squares the feet up at the goal. The plan is checked with
the same step limits the controller applies, so what the planner proposes
the robot accepts.
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_director.control.plans import PlanRefused
from drake_director.control.walking import Footstep, check_steps
from drake_director.robot.sole_frames import yaw_and_normal
from drake_director.comms.lcmtypes import footstep_plan_t
from drake_director.config.robot_config import StepLimits


def _yaw(X: RigidTransform) -> float:
    return RollPitchYaw(X.rotation()).yaw_angle()


def _wrap(a: float) -> float:
    return (a + np.pi) % (2 * np.pi) - np.pi


def plan_footsteps(
    soles: dict[str, RigidTransform],
    goal_xy: np.ndarray,
    goal_yaw: float,
    limits: StepLimits,
    *,
    step_length: float = 0.3,
    step_yaw: float = 0.4,
    swing_height: float = 0.08,
    step_duration: float = 0.8,
    transfer_duration: float = 0.6,
) -> list[Footstep]:
    """Footsteps that bring the mid-sole point to goal_xy facing goal_yaw.
    Raises PlanRefused when even short steps cannot get there."""
    last_error = None
    for refine in (1, 2, 3, 4):
        try:
            return _plan(soles, goal_xy, goal_yaw, limits, step_length / refine, step_yaw / refine,
                         swing_height, step_duration, transfer_duration)
        except PlanRefused as e:  # turning while side-stepping: take shorter steps
            last_error = e
    raise last_error


def _plan(soles, goal_xy, goal_yaw, limits, step_length, step_yaw, swing_height, step_duration,
          transfer_duration) -> list[Footstep]:
    left, right = soles["left"], soles["right"]
    mid0 = (left.translation() + right.translation()) / 2
    yaw0 = _yaw(left) + _wrap(_yaw(right) - _yaw(left)) / 2
    half_width = np.linalg.norm(left.translation()[:2] - right.translation()[:2]) / 2
    z = mid0[2]
    delta = np.asarray(goal_xy, dtype=float) - mid0[:2]
    turn = _wrap(goal_yaw - yaw0)
    length = min(step_length, limits.max_forward * 0.9)
    n = max(1, int(np.ceil(np.linalg.norm(delta) / length)), int(np.ceil(abs(turn) / min(step_yaw, limits.max_yaw * 0.9))))
    # Lead with the foot on the side the robot moves or turns toward.
    local = RotationMatrix.MakeZRotation(yaw0).inverse() @ np.array([*delta, 0.0])
    lead = "left" if (turn > 1e-6 or (abs(turn) <= 1e-6 and local[1] >= 0.0)) else "right"
    order = [lead, "right" if lead == "left" else "left"]
    steps = []
    for k in range(1, n + 1):
        s = k / n
        mid = mid0[:2] + s * delta
        yaw = yaw0 + s * turn
        side = order[(k - 1) % 2]
        sign = 1.0 if side == "left" else -1.0
        lateral = np.array([-np.sin(yaw), np.cos(yaw)])
        p = mid + sign * half_width * lateral
        steps.append(Footstep(side, RigidTransform(RotationMatrix.MakeZRotation(yaw), [*p, z]),
                              swing_height, step_duration, transfer_duration))
    # Square up: the other foot beside the last one, at the goal.
    last = steps[-1]
    side = "right" if last.side == "left" else "left"
    sign = 1.0 if side == "left" else -1.0
    yaw = _yaw(last.X_WS)
    lateral = np.array([-np.sin(yaw), np.cos(yaw)])
    p = np.asarray(goal_xy, dtype=float) + sign * half_width * lateral
    steps.append(Footstep(side, RigidTransform(RotationMatrix.MakeZRotation(yaw), [*p, z]),
                          swing_height, step_duration, transfer_duration))
    check_steps(0, steps, soles, limits)
    return steps


def footstep_message(plan_id: int, steps: list[Footstep]) -> footstep_plan_t:
    """The plan as sent: each step's heading and surface normal from its sole
    frame (walking.yaw_and_normal; [0, 0, 1] on level ground)."""
    headings = [yaw_and_normal(s.X_WS.rotation()) for s in steps]
    msg = footstep_plan_t()
    msg.plan_id = plan_id
    msg.num_steps = len(steps)
    msg.side = [s.side for s in steps]
    msg.position = [[float(x) for x in s.X_WS.translation()] for s in steps]
    msg.yaw = [float(yaw) for yaw, _ in headings]
    msg.normal = [[float(x) for x in normal] for _, normal in headings]
    msg.swing_height = [float(s.swing_height) for s in steps]
    msg.step_duration = [float(s.step_duration) for s in steps]
    msg.transfer_duration = [float(s.transfer_duration) for s in steps]
    return msg
