"""What the library's tasks share: the robot's state, an affordance's
frames, a planner answer turned into a stored plan, and a refusal turned
into the task's failure."""

from __future__ import annotations

from contextlib import contextmanager
from typing import Iterator

import numpy as np

from drake_director.core.object_model import ObjectModelError
from drake_director.core.plan_lifecycle import Plan, PlanCommitRefused, PlanOutOfReach
from drake_director.core.properties import PropertyError
from drake_director.core.task_context import TaskContext
from drake_director.core.tasks import TaskFailed

SIDES = ("left", "right")

REFUSALS: tuple[type[Exception], ...] = (PlanCommitRefused, ObjectModelError, PropertyError)
"""The core's refusals: each message already says what the operator should do."""


@contextmanager
def as_task_failure(*refusals: type[Exception]) -> Iterator[None]:
    """A refusal raised inside (by default the core's: a plan commit
    refused, no such item, a bad property value) fails the task with the
    refusal's message, without the traceback the operator has no use for."""
    try:
        yield
    except refusals or REFUSALS as error:
        raise TaskFailed(str(error)) from None


def robot_state(ctx: TaskContext):
    state = ctx.app.robot_link.state()
    if state is None:
        raise TaskFailed("no robot state yet: is the sim (or robot) running?")
    return state


def affordance_frame(ctx: TaskContext, affordance: str, frame: str):
    with as_task_failure():
        return ctx.app.affordances.get(affordance).frame_pose(frame)


def turn_axis(ctx: TaskContext, affordance: str, frame: str = "") -> tuple[np.ndarray, np.ndarray]:
    """An affordance's turning axis: the z axis through the origin of its
    ``frame`` (empty: its body; a ring's axis points at the robot; a door's
    ``handle_axis`` turns its handle down, its ``hinge_axis`` opens it)."""
    with as_task_failure():
        item = ctx.app.affordances.get(affordance)
        X = item.frame_pose(frame) if frame else item.pose()
    return X.translation(), X.rotation().col(2)


class OutOfReachFailure(TaskFailed):
    """A planning task failed because the robot cannot do it from where it is
    (the planner's REASON_OUT_OF_REACH): a task may try a shorter motion."""


async def planned(ctx: TaskContext, key: str, future, start, description: str, timeout: float) -> Plan:
    """The planner's answer to ``future`` as a candidate plan, stored under ``key``."""
    response = await ctx.result(future, timeout, what=f"{description} plan from the planner")
    try:
        plan = ctx.app.plans.add_response(response, start, description)
    except PlanOutOfReach as refused:
        raise OutOfReachFailure(str(refused)) from None
    except REFUSALS as refused:
        raise TaskFailed(str(refused)) from None
    ctx.store.plans[key] = plan
    ctx.log(f"{description}: {plan.summary} ({'feasible' if plan.feasible else 'INFEASIBLE'})")
    return plan


__all__ = ["OutOfReachFailure", "REFUSALS", "SIDES", "affordance_frame", "as_task_failure", "planned", "robot_state",
           "turn_axis"]
