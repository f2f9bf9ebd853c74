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

from drake_director.control.plans import SHORT_OF_POSTURE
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

    asks_operator = True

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
    affordance of that name. A fit below its quality threshold fails.

    The operator's hints (clicks) are the queue's ``hints:<affordance>``,
    used once. With ``ask`` and no hints yet, the operator is asked for them
    first; with ``automatic`` the fitter's ``<fitter>_auto`` form runs
    without hints. ``sweep_after`` >= 0 waits for a LIDAR sweep that ends
    that long after the task starts (one taken from where the robot now is)."""

    fitter: str = ""
    affordance: str = ""
    hints: dict[str, Any] = field(default_factory=dict)
    automatic: bool = False
    ask: str = ""
    sweep_after: float = number(-1.0, minimum=-1.0, unit="s", doc="-1: the latest sweep will do")
    timeout: float = number(60.0, minimum=0.1, unit="s", doc="longest wait for the sweep")

    def default_name(self) -> str:
        return f"fit {self.affordance}"

    async def run(self, ctx: TaskContext) -> None:
        app = ctx.app
        name = self.value(ctx, "fitter")
        affordance = self.value(ctx, "affordance")
        if self.value(ctx, "automatic"):
            name = f"{name}_auto"
        if name not in app.fitters:
            raise TaskFailed(f"no fitter '{name}'; registered: {', '.join(app.fitters) or 'none'}")
        key = f"hints:{affordance}"
        ask = self.value(ctx, "ask")
        if ask and not self.value(ctx, "automatic") and key not in ctx.store:
            if await ctx.prompt(ask) != "accept":
                raise TaskFailed(f"no hints for the fit of {affordance}: {ask}")
        hints = {**self.hints, **ctx.store.pop(key, {})}
        after = float(self.value(ctx, "sweep_after"))
        if getattr(app.fitters[name], "uses_sensors", False):
            hints.setdefault("newer_than", await _sensor_data(ctx, after, float(self.value(ctx, "timeout")),
                                                              camera="camera" not in hints))
        with app.busy:
            result = await asyncio.to_thread(app.fitters[name], app, hints)
        if result.affordance is None:
            raise TaskFailed(f"fit of {affordance} failed: {result.message or 'nothing found'}")
        if not result.ok:
            raise TaskFailed(f"fit of {affordance} failed: quality {result.quality:.3g} below "
                             f"{result.threshold:.3g}. {result.message}".strip())
        place_fit(app, affordance, result.affordance)
        for k, other in enumerate(result.others, start=2):
            place_fit(app, f"{affordance} {k}", other)
        ctx.store[f"fit:{affordance}"] = result
        ctx.log(f"fitted {affordance}: quality {result.quality:.3g}. {result.message}".strip())


async def _sensor_data(ctx: TaskContext, after: float, timeout: float, camera: bool) -> int:
    """Waits, on the robot's time, for a LIDAR sweep (one ending ``after``
    seconds from now when >= 0) and a camera frame; returns the sweep utime
    a fit must be newer than."""
    sensors = ctx.app.sensors
    newer = _state(ctx).utime + int(after * 1e6) if after >= 0.0 else -1
    if sensors.latest_cloud() is None:
        sensors.request("lidar")
    await ctx.wait_for(lambda: (c := sensors.latest_cloud()) is not None and c.utime > newer, timeout,
                       what="a LIDAR sweep from here" if after >= 0.0 else "a LIDAR sweep")
    if camera:
        if sensors.latest_image() is None:
            sensors.request("head_camera")
        await ctx.wait_for(lambda: sensors.latest_image() is not None, timeout, what="a head camera frame")
    return newer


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

    plans_motion = True

    side: str = choice("left", SIDES)
    affordance: str = ""
    frame: str = "grasp"
    standoff: float = number(0.0, minimum=0.0, unit="m")
    avoid_collisions: bool = False
    refine: bool = False
    """Smooth the plan by trajectory optimization (not with avoid_collisions)."""
    base: str = choice("fixed", ("fixed", "free", "xyz_only", "z_only", "limited"))
    back: str = choice("free", ("fixed", "free", "limited"))
    turn_angle: float = number(0.0, minimum=-360.0, maximum=360.0, unit="deg",
                               doc="non-zero: stop at the pregrasp (standoff > 0) in the arm posture from "
                                   "which the grasp and then this turn about the affordance's axis are feasible")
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
        angle = math.radians(float(self.value(ctx, "turn_angle")))
        turn = (*_turn_axis(ctx, affordance), angle) if angle else None
        standoff = float(self.value(ctx, "standoff"))
        future = app.planner.reach(state, self.value(ctx, "side"), X, base=self.value(ctx, "base"), boxes=boxes,
                                   standoff=standoff, refine=bool(self.value(ctx, "refine")), turn=turn,
                                   back=self.value(ctx, "back"))
        where = f"{standoff:.2f} m before {affordance} {frame}" if turn else f"{affordance} {frame}"
        await _planned(ctx, self.value(ctx, "plan"), future, state,
                       f"reach {self.value(ctx, 'side')} hand to {where}", float(self.value(ctx, "timeout")))


@dataclass(kw_only=True)
class PlanRetract(Task):
    """Plans the hand straight back out of a grasp: its grasp frame moved
    ``distance`` against the approach (out of the palm), orientation kept."""

    plans_motion = True

    side: str = choice("left", SIDES)
    distance: float = number(0.12, minimum=0.0, unit="m")
    plan: str = "retract"
    timeout: float = number(60.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"plan {self.side} hand retract"

    async def run(self, ctx: TaskContext) -> None:
        from pydrake.math import RigidTransform

        app, state = ctx.app, _state(ctx)
        side = self.value(ctx, "side")
        if side not in app.robot.hands:
            raise TaskFailed(f"no hand '{side}'; the robot has: {', '.join(app.robot.hands)}")
        ik = app.kinematics
        X = ik.frame_pose(ik.q_from_state(state), app.robot.hands[side].grasp_frame)
        distance = float(self.value(ctx, "distance"))
        X_back = RigidTransform(X.rotation(), X.translation() - distance * X.rotation().col(1))
        future = app.planner.reach(state, side, X_back, base="fixed", back="fixed")
        await _planned(ctx, self.value(ctx, "plan"), future, state, f"retract the {side} hand {distance:.2f} m",
                       float(self.value(ctx, "timeout")))


def _turn_axis(ctx: TaskContext, affordance: str) -> tuple[np.ndarray, np.ndarray]:
    """An affordance's turning axis: its body z through its origin (a ring's
    axis, pointing at the robot)."""
    try:
        X = ctx.app.affordances.get(affordance).pose()
    except ObjectModelError as error:
        raise TaskFailed(str(error)) from None
    return X.translation(), X.rotation().col(2)


@dataclass(kw_only=True)
class PlanTurn(Task):
    """Plans the grasping hand's turn about an affordance's axis (a valve's):
    ``angle`` in degrees, positive counter-clockwise as the robot sees it
    (the right-hand rule about the axis, which points at the robot)."""

    plans_motion = True

    side: str = choice("left", SIDES)
    affordance: str = ""
    angle: float = number(90.0, minimum=-360.0, maximum=360.0, unit="deg")
    plan: str = "turn"
    timeout: float = number(60.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"plan turn of {self.affordance}"

    async def run(self, ctx: TaskContext) -> None:
        state = _state(ctx)
        affordance, side, angle = self.value(ctx, "affordance"), self.value(ctx, "side"), float(self.value(ctx, "angle"))
        center, axis = _turn_axis(ctx, affordance)
        ctx.store[f"turn_start:{affordance}"] = _hand_about(ctx, state, side, center, axis)
        future = ctx.app.planner.turn(state, side, center, axis, math.radians(angle))
        await _planned(ctx, self.value(ctx, "plan"), future, state,
                       f"turn {affordance} {angle:+.0f} deg with the {side} hand", float(self.value(ctx, "timeout")))


def _hand_about(ctx: TaskContext, state, side: str, center: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Where the grasp frame is about the axis: its unit direction from the
    axis, in the plane normal to it."""
    ik = ctx.app.kinematics
    p = ik.frame_pose(ik.q_from_state(state), ctx.app.robot.hands[side].grasp_frame).translation() - center
    p = p - (p @ axis) * axis
    return p / max(float(np.linalg.norm(p)), 1e-9)


async def _turn_ended(ctx: TaskContext, plan: Plan, timeout: float) -> None:
    if plan.state in (PlanState.CANDIDATE, PlanState.APPROVED):
        raise TaskFailed(f"plan {plan.plan_id} ({plan.description}) was not committed")
    await ctx.result(plan.done, timeout, what=f"end of {plan.description}")
    _check_ended(ctx, plan, short_ok=True)


@dataclass(kw_only=True)
class FinishTurn(Task):
    """Completes an approved turn: waits for the committed ``plan`` to end,
    then, since the hand holds the rim, how far it has gone about the axis
    (from the robot's joints) is how far the wheel has. A turn's posture is
    the wheel's to decide, so a plan that ended short of its final posture
    is no failure here; a refused, stopped or fallen one is.
    a shortfall (the arm yielding to the wheel's drag, the grip settling on
    the rim) over ``tolerance`` is turned in further plans of the remainder,
    at most ``attempts`` of them. Each is the approved turn's own completion,
    so it commits without another approval."""

    side: str = choice("left", SIDES)
    affordance: str = ""
    angle: float = number(90.0, minimum=-360.0, maximum=360.0, unit="deg")
    plan: str = "turn"
    """The committed turn to wait for first (its end, however it ended)."""
    tolerance: float = number(2.0, minimum=0.1, unit="deg")
    attempts: int = 3
    settle: float = number(0.5, minimum=0.0, unit="s", doc="wait before measuring")
    timeout: float = number(60.0, minimum=0.1, unit="s")
    autonomous: bool = True
    commits_motion = True

    def default_name(self) -> str:
        return f"finish turn of {self.affordance}"

    async def run(self, ctx: TaskContext) -> None:
        affordance, side = self.value(ctx, "affordance"), self.value(ctx, "side")
        start = ctx.store.get(f"turn_start:{affordance}")
        if start is None:
            raise TaskFailed(f"no turn of {affordance} was planned: run its PlanTurn first")
        center, axis = _turn_axis(ctx, affordance)
        wanted = math.radians(float(self.value(ctx, "angle")))
        tolerance = math.radians(float(self.value(ctx, "tolerance")))
        timeout = float(self.value(ctx, "timeout"))
        await _turn_ended(ctx, _plan(ctx, self.value(ctx, "plan")), timeout)
        for attempt in range(int(self.value(ctx, "attempts")) + 1):
            await ctx.sleep(float(self.value(ctx, "settle")))
            state = _state(ctx)
            now = _hand_about(ctx, state, side, center, axis)
            done = math.atan2(float(np.cross(start, now) @ axis), float(start @ now))
            if abs(wanted) > math.pi:  # past half a turn the direction alone is ambiguous
                done += 2 * math.pi * round((wanted - done) / (2 * math.pi))
            remainder = wanted - done
            if abs(remainder) <= tolerance:
                ctx.log(f"turned {math.degrees(done):+.1f} deg of {math.degrees(wanted):+.0f}")
                return
            if attempt == int(self.value(ctx, "attempts")):
                break
            ctx.log(f"turned {math.degrees(done):+.1f} deg of {math.degrees(wanted):+.0f}: "
                    f"turning {math.degrees(remainder):+.1f} deg more")
            future = ctx.app.planner.turn(state, side, center, axis, remainder)
            plan = await _planned(ctx, "turn_rest", future, state, f"the rest of the {affordance} turn "
                                  f"({math.degrees(remainder):+.1f} deg)", float(self.value(ctx, "timeout")))
            try:
                ctx.app.plans.approve(plan, by="autonomy")
                ctx.app.plans.commit(plan, by=f"task {self.name}")
            except PlanCommitRefused as error:
                raise TaskFailed(str(error)) from None
            await _turn_ended(ctx, plan, timeout)
        raise TaskFailed(f"the {affordance} turned {math.degrees(done):+.1f} deg of {math.degrees(wanted):+.0f} "
                         f"after {self.value(ctx, 'attempts')} corrections; check the grasp, then turn the rest "
                         "with teleop or run the turn again")


@dataclass(kw_only=True)
class PlanLookAt(Task):
    """Plans the neck so that the head camera looks at an affordance (its
    centre on the image's middle row, as far as the neck's range allows)."""

    plans_motion = True

    affordance: str = ""
    camera: str = "head_camera"
    plan: str = "look"
    timeout: float = number(30.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"look at {self.affordance}"

    async def run(self, ctx: TaskContext) -> None:
        from drake_director.planning.constraints import IkRequest

        app, state = ctx.app, _state(ctx)
        affordance = self.value(ctx, "affordance")
        try:
            target = app.affordances.get(affordance).pose().translation()
        except ObjectModelError as error:
            raise TaskFailed(str(error)) from None
        robot = app.robot
        sensor = robot.sensors.get(self.value(ctx, "camera"))
        necks = robot.joint_groups.get("neck", [])
        if sensor is None or len(necks) != 1:
            raise TaskFailed("looking at an affordance needs a camera sensor and a one-joint 'neck' group "
                             "in the robot file")
        ik = app.kinematics
        q = ik.q_from_state(state)
        pitch = float(ik.look_at_pitch(q, necks[0], sensor.frame, target))
        request = IkRequest(q_seed=q, base="fixed", feet={}, balance=False,
                            joint_locks=[n for n in robot.joint_names if n != necks[0]],
                            joint_targets={necks[0]: pitch})
        future = app.planner.ik(state, request)
        await _planned(ctx, self.value(ctx, "plan"), future, state,
                       f"point the head at {affordance} ({necks[0]} {pitch:.2f} rad)", float(self.value(ctx, "timeout")))


@dataclass(kw_only=True)
class PlanPosture(Task):
    """Plans a move to a posture of the robot's posture library."""

    plans_motion = True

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

    plans_motion = True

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

    asks_operator = True
    approves_plan = True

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

    commits_plan = True
    commits_motion = True

    plan: str = "reach"
    override_infeasible: bool = False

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
    short_ok: bool = False
    """A motion against something (a wheel, a door): ending short of the last
    posture is no failure (the controller reports it, the task goes on)."""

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
        _check_ended(ctx, plan, bool(self.value(ctx, "short_ok")))


def _check_ended(ctx: TaskContext, plan: Plan, short_ok: bool) -> None:
    if plan.state is PlanState.SUCCEEDED:
        return
    if short_ok and plan.state is PlanState.FAILED and plan.reason.startswith(SHORT_OF_POSTURE):
        ctx.log(f"{plan.description} ended short of its posture ({plan.reason})")
        return
    raise TaskFailed(f"{plan.description} {plan.state.value}: {plan.reason or 'no reason given'}")


def approve_and_execute(plan: str, timeout: float = 60.0, short_ok: bool = False) -> list[Task]:
    """The steps after planning ``plan``: the operator approves, it is
    committed, the robot executes it (see WaitForExecution for short_ok)."""
    return [ApprovePlan(plan=plan), CommitPlan(plan=plan),
            WaitForExecution(plan=plan, timeout=timeout, short_ok=short_ok)]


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
        target = self.value(ctx, "target")
        try:
            if target:
                props = ctx.app.model.find_by_path(target).properties
            elif ctx.params is not None:
                props = ctx.params
            else:
                raise TaskFailed("this queue has no parameters; give a target item")
            props.set(self.value(ctx, "parameter"), self.value(ctx, "value_to_set"))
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


__all__ = ["approve_and_execute", "ApprovePlan", "CommitPlan", "Delay", "FinishTurn", "FitAffordance", "Gripper", "PlanFootsteps", "PlanLookAt",
           "PlanPosture", "PlanReach", "PlanRetract", "PlanTurn", "RunSequence", "SetParameter", "StopRobot", "UserPrompt", "WaitFor", "WaitForExecution"]
