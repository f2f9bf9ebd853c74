"""The task library: the steps operator task sequences are made of.

Each task is a dataclass: its fields are the parameters the task panel
shows, and any of them may be ``Param("name")`` to read the sequence's
parameter at run time. Tasks reach the robot, the planner and the world
through ``ctx.app`` (see drake_director.core.app); plans travel between
tasks in ``ctx.store`` under their ``plan`` key. Planning and fitting run
off the task loop's thread, so nothing here blocks.
"""

from __future__ import annotations

import asyncio
import math
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from drake_director.core.object_model import ObjectModelError
from drake_director.core.plan_lifecycle import Plan, PlanCommitRefused, PlanState
from drake_director.core.properties import PropertyError
from drake_director.core.task_queue import TaskContext
from drake_director.core.tasks import Task, TaskFailed, choice, number

SIDES = ("left", "right")


def _state(ctx: TaskContext):
    state = ctx.app.robot_link.state()
    if state is None:
        raise TaskFailed("no robot state yet: is the sim (or robot) running?")
    return state


def _plan(ctx: TaskContext, key: str) -> Plan:
    plan = ctx.store.get(f"plan:{key}")
    if plan is None:
        raise TaskFailed(f"there is no '{key}' plan yet: run its planning task first")
    return plan


def _frame(ctx: TaskContext, affordance: str, frame: str):
    try:
        return ctx.app.affordances.get(affordance).frame_pose(frame)
    except ObjectModelError as error:
        raise TaskFailed(str(error)) from None


async def _planned(ctx: TaskContext, key: str, future, start, description: str, timeout: float) -> Plan:
    response = await ctx.result(future, timeout, what=f"{description} plan from the planner")
    try:
        plan = ctx.app.plans.add_response(response, start, description)
    except PlanCommitRefused as error:
        raise TaskFailed(str(error)) from None
    ctx.store[f"plan:{key}"] = plan
    ctx.log(f"{description}: {plan.summary} ({'feasible' if plan.feasible else 'INFEASIBLE'})")
    return plan


@dataclass(kw_only=True)
class UserPrompt(Task):
    """Asks the operator; accept continues, reject fails the task (and pauses
    the queue). With a timeout the default answers for a silent operator."""

    message: str = "Continue?"
    timeout: float = number(0.0, minimum=0.0, unit="s", doc="0: wait for ever")
    default: str = choice("accept", ("accept", "reject"))

    def default_name(self) -> str:
        return "prompt"

    async def run(self, ctx: TaskContext) -> None:
        timeout = float(self.value(ctx, "timeout")) or None
        message = self.value(ctx, "message")
        answer = await ctx.prompt(message, timeout=timeout, default=self.value(ctx, "default") if timeout else None)
        if answer != "accept":
            raise TaskFailed(f"rejected: {message}")


@dataclass(kw_only=True)
class Delay(Task):
    seconds: float = number(1.0, minimum=0.0, unit="s")

    def default_name(self) -> str:
        return "delay"

    async def run(self, ctx: TaskContext) -> None:
        await ctx.sleep(float(self.value(ctx, "seconds")))


@dataclass(kw_only=True)
class WaitFor(Task):
    """Waits until ``condition(ctx)`` holds, failing after ``timeout``."""

    condition: Callable[[TaskContext], bool] = field(default=lambda ctx: True)
    what: str = "the condition"
    timeout: float = number(10.0, minimum=0.0, unit="s")

    def default_name(self) -> str:
        return f"wait for {self.what}"

    async def run(self, ctx: TaskContext) -> None:
        await ctx.wait_for(lambda: self.condition(ctx), float(self.value(ctx, "timeout")), what=self.what)


@dataclass(kw_only=True)
class FitAffordance(Task):
    """Runs a registered fitter (off the loop's thread) and puts its
    affordance in the scene, replacing the pose and dimensions of an
    affordance of that name. A fit below its quality threshold fails."""

    fitter: str = ""
    affordance: str = ""
    hints: dict[str, Any] = field(default_factory=dict)

    def default_name(self) -> str:
        return f"fit {self.affordance}"

    async def run(self, ctx: TaskContext) -> None:
        app = ctx.app
        name = self.value(ctx, "fitter")
        if name not in app.fitters:
            raise TaskFailed(f"no fitter '{name}'; registered: {', '.join(app.fitters) or 'none'}")
        hints = {**self.hints, **ctx.store.get(f"hints:{self.affordance}", {})}
        result = await asyncio.to_thread(app.fitters[name], app, hints)
        if result.affordance is None:
            raise TaskFailed(f"fit of {self.affordance} failed: {result.message or 'nothing found'}")
        if not result.ok:
            raise TaskFailed(f"fit of {self.affordance} failed: quality {result.quality:.3g} below "
                             f"{result.threshold:.3g}. {result.message}".strip())
        place_fit(app, self.affordance, result.affordance)
        for k, other in enumerate(result.others, start=2):
            place_fit(app, f"{self.affordance} {k}", other)
        ctx.store[f"fit:{self.affordance}"] = result
        ctx.log(f"fitted {self.affordance}: quality {result.quality:.3g}. {result.message}".strip())


def place_fit(app, name: str, fitted) -> None:
    """Puts a fitted affordance in the scene under ``name``: an affordance of
    that name and type takes the fit's pose and dimensions (its id, and so
    its sync history, stays); otherwise the fit replaces it."""
    try:
        existing = app.affordances.get(name)
    except ObjectModelError:
        existing = None
    if existing is not None and existing.properties.get("type") == fitted.properties.get("type"):
        values = {k: v for k, v in fitted.properties.values().items() if k not in ("name", "type", "visible")}
        existing.properties.update(values)
        return
    if existing is not None:
        app.model.remove(existing)
    fitted.properties.set("name", name)
    app.affordances.add(fitted)


@dataclass(kw_only=True)
class PlanReach(Task):
    """Plans a reach of one hand's grasp frame to a frame of an affordance
    (via a pregrasp ``standoff`` back along the approach when > 0)."""

    side: str = choice("left", SIDES)
    affordance: str = ""
    frame: str = "grasp"
    standoff: float = number(0.0, minimum=0.0, unit="m")
    avoid_collisions: bool = False
    refine: bool = False
    """Smooth the plan by trajectory optimization (not with avoid_collisions)."""
    base: str = choice("fixed", ("fixed", "free", "xyz_only", "z_only", "limited"))
    plan: str = "reach"
    timeout: float = number(60.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"plan reach to {self.affordance} {self.frame}"

    async def run(self, ctx: TaskContext) -> None:
        app, state = ctx.app, _state(ctx)
        affordance, frame = self.value(ctx, "affordance"), self.value(ctx, "frame")
        X = _frame(ctx, affordance, frame)
        boxes = None
        if self.value(ctx, "avoid_collisions"):
            target = app.affordances.get(affordance)
            boxes = [a.bounding_box() for a in app.affordances.affordances()
                     if a is not target and a.properties.get("visible")]
        future = app.planner.reach(state, self.value(ctx, "side"), X, base=self.value(ctx, "base"), boxes=boxes,
                                   standoff=float(self.value(ctx, "standoff")), refine=bool(self.value(ctx, "refine")))
        await _planned(ctx, self.value(ctx, "plan"), future, state,
                       f"reach {self.value(ctx, 'side')} hand to {affordance} {frame}", float(self.value(ctx, "timeout")))


@dataclass(kw_only=True)
class PlanPosture(Task):
    """Plans a move to a posture of the robot's posture library."""

    posture: str = "nominal"
    refine: bool = False
    """Smooth the plan by trajectory optimization."""
    plan: str = "posture"
    timeout: float = number(30.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"plan posture {self.posture}"

    async def run(self, ctx: TaskContext) -> None:
        state = _state(ctx)
        posture = self.value(ctx, "posture")
        future = ctx.app.planner.posture(state, posture, refine=bool(self.value(ctx, "refine")))
        await _planned(ctx, self.value(ctx, "plan"), future, state, f"go to posture {posture}",
                       float(self.value(ctx, "timeout")))


@dataclass(kw_only=True)
class PlanFootsteps(Task):
    """Plans footsteps to an affordance's stance frame (its x axis gives the
    heading), or to goal_x, goal_y, goal_yaw when no affordance is named; or,
    with a ``pattern`` (the robot's footstep patterns: step_up, step_off...),
    the pattern's steps on support surfaces: ``affordance`` names one or more
    box or platform affordances, comma-separated, in the order walked."""

    affordance: str = ""
    frame: str = "stance"
    pattern: str = ""
    goal_x: float = 0.0
    goal_y: float = 0.0
    goal_yaw: float = number(0.0, unit="rad")
    plan: str = "walk"
    timeout: float = number(30.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"plan footsteps to {self.affordance} {self.frame}" if self.affordance else "plan footsteps"

    async def run(self, ctx: TaskContext) -> None:
        state = _state(ctx)
        affordance = self.value(ctx, "affordance")
        pattern = self.value(ctx, "pattern")
        if pattern:
            names = [n.strip() for n in str(affordance).split(",") if n.strip()]
            if not names:
                raise TaskFailed(f"footstep pattern {pattern} needs the support surfaces to step on: "
                                 "name their affordances")
            ik = ctx.app.kinematics
            here = ik.stance_frame(ik.q_from_state(state)).translation()
            surfaces = [_support_surface(ctx, name, here) for name in names]
            future = ctx.app.planner.pattern_footsteps(state, pattern, surfaces)
            await _planned(ctx, self.value(ctx, "plan"), future, state, f"{pattern} on {', '.join(names)}",
                           float(self.value(ctx, "timeout")))
            return
        if affordance:
            frame = self.value(ctx, "frame")
            X = _frame(ctx, affordance, frame)
            x_axis = X.rotation().col(0)
            goal, yaw, what = X.translation()[:2], math.atan2(x_axis[1], x_axis[0]), f"{affordance} {frame}"
        else:
            goal = (float(self.value(ctx, "goal_x")), float(self.value(ctx, "goal_y")))
            yaw, what = float(self.value(ctx, "goal_yaw")), f"({goal[0]:.2f}, {goal[1]:.2f})"
        future = ctx.app.planner.footsteps(state, goal, yaw)
        await _planned(ctx, self.value(ctx, "plan"), future, state, f"walk to {what}", float(self.value(ctx, "timeout")))


def _support_surface(ctx: TaskContext, name: str, here: np.ndarray):
    """A box's top edge facing the robot, or a platform's edge, as a pattern surface."""
    from drake_director.planning.footstep_patterns import Surface, box_edge

    try:
        affordance = ctx.app.affordances.get(name)
    except ObjectModelError:
        raise TaskFailed(f"no affordance '{name}' to step on; fit the support surfaces first") from None
    if affordance.type_name == "platform":
        return Surface(affordance.frame_pose("edge"), float(affordance.dim("size")[2]))
    if affordance.type_name == "box":
        return box_edge(affordance.pose(), affordance.dim("size"), here)
    raise TaskFailed(f"'{name}' is a {affordance.type_name}; footstep patterns step on boxes and platforms")


@dataclass(kw_only=True)
class ApprovePlan(Task):
    """Shows the plan's summary and feasibility; the operator approves
    (recorded with who and when) or rejects (the task fails)."""

    plan: str = "reach"
    timeout: float = number(0.0, minimum=0.0, unit="s", doc="0: wait for ever")

    def default_name(self) -> str:
        return f"approve {self.plan} plan"

    async def run(self, ctx: TaskContext) -> None:
        plan = _plan(ctx, self.value(ctx, "plan"))
        text = f"Approve plan {plan.plan_id}: {plan.description}?\n{plan.summary}\n{plan.feasibility_text()}"
        timeout = float(self.value(ctx, "timeout")) or None
        answer = await ctx.prompt(text, timeout=timeout, default="reject" if timeout else None)
        try:
            if answer == "accept":
                ctx.app.plans.approve(plan, by=ctx.answered_by)
                return
            ctx.app.plans.reject(plan, by=ctx.answered_by)
        except PlanCommitRefused as error:
            raise TaskFailed(str(error)) from None
        raise TaskFailed(f"plan {plan.plan_id} ({plan.description}) rejected: plan again")


@dataclass(kw_only=True)
class CommitPlan(Task):
    """Sends the approved plan to the robot. ``autonomous`` approves it
    without asking (recorded as approved by "autonomy")."""

    plan: str = "reach"
    override_infeasible: bool = False
    commits_motion = True

    def default_name(self) -> str:
        return f"commit {self.plan} plan"

    async def run(self, ctx: TaskContext) -> None:
        plan = _plan(ctx, self.value(ctx, "plan"))
        try:
            if self.autonomous and plan.state is PlanState.CANDIDATE:
                ctx.app.plans.approve(plan, by="autonomy")
            ctx.app.plans.commit(plan, by=f"task {self.name}",
                                 override_infeasible=bool(self.value(ctx, "override_infeasible")))
        except PlanCommitRefused as error:
            raise TaskFailed(str(error)) from None


@dataclass(kw_only=True)
class WaitForExecution(Task):
    """Waits for the robot to finish the plan. After ``timeout`` the operator
    is asked whether to recommit it (a lost message) or keep waiting."""

    plan: str = "reach"
    timeout: float = number(60.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"wait for {self.plan} execution"

    async def run(self, ctx: TaskContext) -> None:
        key = self.value(ctx, "plan")
        plan = _plan(ctx, key)
        if plan.state in (PlanState.CANDIDATE, PlanState.APPROVED):
            raise TaskFailed(f"plan {plan.plan_id} ({plan.description}) was not committed")
        while True:
            try:
                await ctx.result(plan.done, float(self.value(ctx, "timeout")), what="end of execution")
                break
            except TaskFailed:
                answer = await ctx.prompt(f"{plan.description} has not finished after {self.value(ctx, 'timeout'):g} s "
                                          f"({plan.state.value}, {100 * plan.progress:.0f} %). Recommit it?",
                                          ("recommit", "keep waiting", "give up"))
                if answer == "give up":
                    raise TaskFailed(f"gave up waiting for {plan.description}") from None
                if answer == "recommit":
                    try:
                        plan = ctx.app.plans.recommit(plan, by=ctx.answered_by)
                    except PlanCommitRefused as error:
                        raise TaskFailed(str(error)) from None
                    ctx.store[f"plan:{key}"] = plan
        if plan.state is not PlanState.SUCCEEDED:
            raise TaskFailed(f"{plan.description} {plan.state.value}: {plan.reason or 'no reason given'}")


@dataclass(kw_only=True)
class Gripper(Task):
    side: str = choice("left", SIDES)
    action: str = choice("close", ("open", "close"))
    settle: float = number(0.5, minimum=0.0, unit="s", doc="time the fingers need")
    commits_motion = True

    def default_name(self) -> str:
        return f"{self.action} {self.side} gripper"

    async def run(self, ctx: TaskContext) -> None:
        try:
            ctx.app.robot_link.gripper(self.value(ctx, "side"), self.value(ctx, "action") == "close")
        except ValueError as error:
            raise TaskFailed(str(error)) from None
        await ctx.sleep(float(self.value(ctx, "settle")))


@dataclass(kw_only=True)
class StopRobot(Task):
    """Halts the running plan; the robot holds its posture and balances."""

    reason: str = "operator stop"

    def default_name(self) -> str:
        return "stop the robot"

    async def run(self, ctx: TaskContext) -> None:
        ctx.app.robot_link.stop(self.value(ctx, "reason"))


@dataclass(kw_only=True)
class SetParameter(Task):
    """Sets a sequence parameter, or a property of the object-model item at
    ``target`` (a path such as "affordances/valve")."""

    parameter: str = ""
    value_to_set: Any = None
    target: str = ""

    def default_name(self) -> str:
        return f"set {self.target + '.' if self.target else ''}{self.parameter}"

    async def run(self, ctx: TaskContext) -> None:
        try:
            if self.target:
                props = ctx.app.model.find_by_path(self.target).properties
            elif ctx.params is not None:
                props = ctx.params
            else:
                raise TaskFailed("this queue has no parameters; give a target item")
            props.set(self.parameter, self.value(ctx, "value_to_set"))
        except (PropertyError, ObjectModelError) as error:
            raise TaskFailed(str(error)) from None


@dataclass(kw_only=True)
class RunSequence(Task):
    """Runs another task sequence's tasks inline, with its own parameters."""

    sequence: str = ""

    def default_name(self) -> str:
        return f"run {self.sequence}"

    async def run(self, ctx: TaskContext) -> None:
        from drake_director.core.task_sequence import SequenceError, load_sequence
        try:
            sub = load_sequence(self.value(ctx, "sequence"), ctx.app.sequence_paths if ctx.app else None)
        except SequenceError as error:
            raise TaskFailed(str(error)) from None
        child = ctx.child(sub.params)
        for path, task in sub.tasks.leaves():
            ctx.log(f"{sub.name}: {path}")
            await child.run(task)


__all__ = ["ApprovePlan", "CommitPlan", "Delay", "FitAffordance", "Gripper", "PlanFootsteps", "PlanPosture",
           "PlanReach", "RunSequence", "SetParameter", "StopRobot", "UserPrompt", "WaitFor", "WaitForExecution"]
