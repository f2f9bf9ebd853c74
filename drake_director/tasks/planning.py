"""Planning tasks: each asks the planner for one plan (a reach, a retract,
a posture, a look, footsteps) and leaves it in the store under its
``plan`` key for the approval and execution tasks."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drake_director.core.object_model import ObjectModelError
from drake_director.core.task_context import TaskContext
from drake_director.core.tasks import Task, TaskFailed, choice, number
from drake_director.tasks.common import SIDES, affordance_frame, as_task_failure, planned, robot_state, turn_axis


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
    axis_frame: str = ""
    """With turn_angle: the affordance's frame whose z is the turn's axis (empty: its body's)."""
    holding: str = ""
    """An affordance the hand holds (HoldInHand): the reach takes that object's frame to ``frame``, not the hand's."""
    correct: bool = False
    """A second reach to where the first went: the goal moved by how far the
    hand (or what it holds) now is from ``frame``, measured from the joints,
    since an arm sagging under a load ends short by about as much again
    (the plug before its socket: 3.3 mm low after 6 s, measured)."""
    plan: str = "reach"
    timeout: float = number(60.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"plan reach to {self.affordance} {self.frame}"

    async def run(self, ctx: TaskContext) -> None:
        app, state = ctx.app, robot_state(ctx)
        affordance, frame = self.value(ctx, "affordance"), self.value(ctx, "frame")
        X = affordance_frame(ctx, affordance, frame)
        if carried := self.value(ctx, "holding"):
            from drake_director.tasks.holding import held

            hand, X_HO = held(ctx, carried)
            if hand != self.value(ctx, "side"):
                raise TaskFailed(f"the {hand} hand holds {carried}, not the {self.value(ctx, 'side')}")
            X = X @ X_HO.inverse()  # where the hand goes for the object to be at the frame
        if self.value(ctx, "correct"):
            from drake_director.tasks.holding import hand_pose

            X_now = hand_pose(ctx, self.value(ctx, "side"))
            if carried:
                X_now = X_now @ X_HO
            X_goal = affordance_frame(ctx, affordance, frame)
            error = X_goal @ X_now.inverse()
            X = error @ X
            short = X_goal.translation() - X_now.translation()
            ctx.log(f"aiming past where the {'held ' + carried if carried else 'hand'} is short of {affordance} "
                    f"{frame}: {1000 * np.linalg.norm(short):.1f} mm and "
                    f"{np.degrees(error.rotation().ToAngleAxis().angle()):.2f} deg")
        boxes = None
        if self.value(ctx, "avoid_collisions"):
            target = app.affordances.get(affordance)
            boxes = [a.bounding_box() for a in app.affordances.affordances()
                     if a is not target and a.properties.get("visible")]
        angle = math.radians(float(self.value(ctx, "turn_angle")))
        turn = (*turn_axis(ctx, affordance, self.value(ctx, "axis_frame")), angle) if angle else None
        standoff = float(self.value(ctx, "standoff"))
        future = app.planner.reach(state, self.value(ctx, "side"), X, base=self.value(ctx, "base"), boxes=boxes,
                                   standoff=standoff, refine=bool(self.value(ctx, "refine")), turn=turn,
                                   back=self.value(ctx, "back"))
        where = f"{standoff:.2f} m before {affordance} {frame}" if turn else f"{affordance} {frame}"
        if carried:
            where = f"{where} with {carried} in hand"
        await planned(ctx, self.value(ctx, "plan"), future, state,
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

        app, state = ctx.app, robot_state(ctx)
        side = self.value(ctx, "side")
        if side not in app.robot.hands:
            raise TaskFailed(f"no hand '{side}'; the robot has: {', '.join(app.robot.hands)}")
        ik = app.kinematics
        X = ik.frame_pose(ik.q_from_state(state), app.robot.hands[side].grasp_frame)
        distance = float(self.value(ctx, "distance"))
        X_back = RigidTransform(X.rotation(), X.translation() - distance * X.rotation().col(1))
        future = app.planner.retract(state, side, X_back)
        await planned(ctx, self.value(ctx, "plan"), future, state, f"retract the {side} hand {distance:.2f} m",
                       float(self.value(ctx, "timeout")))


@dataclass(kw_only=True)
class PlanPush(Task):
    """Plans a push: the hand from where it is (on the object) in a
    straight line along an axis of an affordance's frame (the push frame's
    approach, into the door), at most ``force`` [N]: the controller holds
    the arm compliant along it and balances against the force."""

    plans_motion = True

    side: str = choice("right", SIDES)
    affordance: str = ""
    frame: str = "push"
    axis: str = choice("y", ("x", "y", "z", "-x", "-y", "-z"))
    distance: float = number(0.3, minimum=0.01, maximum=1.0, unit="m")
    force: float = number(40.0, minimum=1.0, maximum=150.0, unit="N")
    speed: float = number(0.15, minimum=0.01, maximum=1.0, unit="m/s")
    guard: float = number(0.0, minimum=0.0, maximum=0.2, unit="m",
                          doc="non-zero: a guarded move (the arm stiff, the plan stopped once the hand lags this far)")
    hold_orientation: bool = False
    """The hand's orientation kept on the path and held while compliant
    (an object in hand pulled or pushed in along a line); else the wrist
    is free to turn with what it pushes."""
    plan: str = "push"
    timeout: float = number(60.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"plan push on {self.affordance}"

    async def run(self, ctx: TaskContext) -> None:
        state = robot_state(ctx)
        affordance, frame, axis = self.value(ctx, "affordance"), self.value(ctx, "frame"), self.value(ctx, "axis")
        R = affordance_frame(ctx, affordance, frame).rotation().matrix()
        direction = R[:, "xyz".index(axis[-1])] * (-1.0 if axis.startswith("-") else 1.0)
        side, distance = self.value(ctx, "side"), float(self.value(ctx, "distance"))
        force = float(self.value(ctx, "force"))
        future = ctx.app.planner.push(state, side, direction, distance, force, float(self.value(ctx, "speed")),
                                      float(self.value(ctx, "guard")), bool(self.value(ctx, "hold_orientation")))
        await planned(ctx, self.value(ctx, "plan"), future, state,
                       f"push {side} hand {100 * distance:.0f} cm along {affordance} {frame} {axis}, at most "
                       f"{force:.0f} N", float(self.value(ctx, "timeout")))


PUSH_HANDS = ("auto", "other", "same")


def pushing_hand(hand: str, mode: str, hinge: str) -> str:
    """The hand that pushes a door wide once ``hand`` has let go of its
    handle: "other" or "same" as said, or "auto": the other hand when it is
    on the hinge's side of ``hand`` (the door's face before its shoulder),
    else ``hand`` again. ``hinge`` is the door affordance's (its "left" is
    the hinge to the right of a robot facing the handle side: the door's +y).
    At a stance for the right hand on a handle left of the opening's middle,
    the left shoulder stands before the wall beside the door and its hand
    came 0.36 m short of the door's middle (measured: door trials 3 and 7)."""
    if hand not in SIDES or mode not in PUSH_HANDS or hinge not in SIDES:
        raise ValueError(f"a pushing hand is chosen for a hand in {SIDES}, a mode in {PUSH_HANDS} and a hinge "
                         f"in {SIDES}, not {hand!r}, {mode!r}, {hinge!r}")
    other = "right" if hand == "left" else "left"
    if mode == "auto":
        toward_hinge = "right" if hinge == "left" else "left"
        return other if other == toward_hinge else hand
    return other if mode == "other" else hand


@dataclass(kw_only=True)
class ChoosePushHand(Task):
    """Sets the parameter ``into`` to the hand that pushes the door wide
    (pushing_hand: ``hand`` and ``mode`` are parameters' names, the hinge is
    the fitted door's), and says which and why."""

    affordance: str = "door"
    hand: str = "hand"
    mode: str = "push_hand"
    into: str = "push_side"
    autonomous: bool = True  # it sets a parameter, nothing moves

    def default_name(self) -> str:
        return "choose the pushing hand"

    async def run(self, ctx: TaskContext) -> None:
        if ctx.params is None:
            raise TaskFailed("choosing the pushing hand needs the sequence's parameters")
        with as_task_failure():
            hinge = ctx.app.affordances.get(self.value(ctx, "affordance")).dim("hinge")
            hand, mode = ctx.params.get(self.value(ctx, "hand")), ctx.params.get(self.value(ctx, "mode"))
            side = pushing_hand(hand, mode, hinge)
            ctx.params.set(self.value(ctx, "into"), side, force=True)
        why = {"other": "the other hand", "same": f"the {hand} hand again, as set"}.get(mode) or (
            "the other hand: it is on the hinge's side" if side != hand else
            f"the {hand} hand again: the other's shoulder is beside the door, not before it")
        ctx.log(f"the {side} hand pushes the door ({why})")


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

        app, state = ctx.app, robot_state(ctx)
        affordance = self.value(ctx, "affordance")
        with as_task_failure():
            target = app.affordances.get(affordance).pose().translation()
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
        await planned(ctx, self.value(ctx, "plan"), future, state,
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
        state = robot_state(ctx)
        posture = self.value(ctx, "posture")
        future = ctx.app.planner.posture(state, posture, refine=bool(self.value(ctx, "refine")))
        await planned(ctx, self.value(ctx, "plan"), future, state, f"go to posture {posture}",
                       float(self.value(ctx, "timeout")))


@dataclass(kw_only=True)
class PlanFootsteps(Task):
    """Plans footsteps to an affordance's stance frame (its x axis gives the
    heading), or to goal_x, goal_y, goal_yaw when no affordance is named; or,
    with a ``pattern`` (the robot's footstep patterns: step_up, step_off...),
    the pattern's steps on support surfaces: ``affordance`` names one or more
    box or platform affordances, comma-separated, in the order walked.
    With ``midway`` (another affordance with a frame of the same name) the
    goal is halfway between the two frames, facing as the first: a stance
    from which one hand works both objects (a plug carried from one socket
    to the next, without a walk while it is in hand). With ``face_between``
    too it turns toward the point between the two objects, so that both are
    in the head camera's view and the hand's reach is shared between them
    (the head only pitches)."""

    plans_motion = True

    affordance: str = ""
    frame: str = "stance"
    midway: str = ""
    face_between: bool = False
    pattern: str = ""
    goal_x: float = 0.0
    goal_y: float = 0.0
    goal_yaw: float = number(0.0, unit="rad")
    plan: str = "walk"
    timeout: float = number(30.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"plan footsteps to {self.affordance} {self.frame}" if self.affordance else "plan footsteps"

    async def run(self, ctx: TaskContext) -> None:
        state = robot_state(ctx)
        affordance = self.value(ctx, "affordance")
        pattern = self.value(ctx, "pattern")
        if pattern:
            names = [n.strip() for n in str(affordance).split(",") if n.strip()]
            if not names:
                raise TaskFailed(f"footstep pattern {pattern} needs the support surfaces to step on: "
                                 "name their affordances")
            ik = ctx.app.kinematics
            here = ik.stance_frame(ik.q_from_state(state)).translation()
            surfaces = [support_surface(ctx, name, here) for name in names]
            future = ctx.app.planner.pattern_footsteps(state, pattern, surfaces)
            await planned(ctx, self.value(ctx, "plan"), future, state, f"{pattern} on {', '.join(names)}",
                           float(self.value(ctx, "timeout")))
            return
        if affordance:
            frame = self.value(ctx, "frame")
            X = affordance_frame(ctx, affordance, frame)
            x_axis = X.rotation().col(0)
            goal, yaw, what = X.translation()[:2], math.atan2(x_axis[1], x_axis[0]), f"{affordance} {frame}"
            if other := self.value(ctx, "midway"):
                goal = 0.5 * (goal + affordance_frame(ctx, other, frame).translation()[:2])
                what = f"between {affordance} and {other} {frame}"
                if self.value(ctx, "face_between"):
                    with as_task_failure():
                        objects = [ctx.app.affordances.get(name).pose().translation()[:2]
                                   for name in (affordance, other)]
                    ahead = 0.5 * (objects[0] + objects[1]) - goal
                    yaw = math.atan2(ahead[1], ahead[0])
                    what += ", facing between the two"
        else:
            goal = (float(self.value(ctx, "goal_x")), float(self.value(ctx, "goal_y")))
            yaw, what = float(self.value(ctx, "goal_yaw")), f"({goal[0]:.2f}, {goal[1]:.2f})"
        future = ctx.app.planner.footsteps(state, goal, yaw)
        await planned(ctx, self.value(ctx, "plan"), future, state, f"walk to {what}", float(self.value(ctx, "timeout")))


@dataclass(kw_only=True)
class PlanPassage(Task):
    """Plans footsteps through a doorway to its ``beyond`` frame with the
    robot, in the posture it stands in now, at least ``clearance`` from
    the doorway's jambs and header and from the door as fitted (open): the
    planner chooses the body's turn and line through the opening and
    checks the whole path (planning/passage.py)."""

    plans_motion = True

    doorway: str = "doorway"
    door: str = "door"
    clearance: float = number(0.05, minimum=0.01, maximum=0.3, unit="m")
    plan: str = "walk through"
    timeout: float = number(60.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"plan the walk through {self.doorway}"

    async def run(self, ctx: TaskContext) -> None:
        state = robot_state(ctx)
        doorway_name, door_name = self.value(ctx, "doorway"), self.value(ctx, "door")
        with as_task_failure():
            doorway, door = ctx.app.affordances.get(doorway_name), ctx.app.affordances.get(door_name)
        if doorway.type_name != "doorway":
            raise TaskFailed(f"'{doorway_name}' is a {doorway.type_name}, not a doorway: fit the door's frame first")
        boxes = [(affordance.pose() @ X_BG, _box_size(shape)) for affordance in (doorway, door)
                 for X_BG, shape in affordance.geometries()]
        beyond = doorway.frame_pose("beyond")
        x_axis = beyond.rotation().col(0)
        future = ctx.app.planner.passage(state, doorway.pose(), float(doorway.dim("width")) / 2, boxes,
                                         beyond.translation()[:2], math.atan2(x_axis[1], x_axis[0]),
                                         float(self.value(ctx, "clearance")))
        await planned(ctx, self.value(ctx, "plan"), future, state, f"walk through {doorway_name}",
                       float(self.value(ctx, "timeout")))


def _box_size(shape) -> tuple[float, float, float]:
    from pydrake.geometry import Box

    if not isinstance(shape, Box):
        raise TaskFailed(f"a passage keeps clear of boxes; this affordance has a {type(shape).__name__}")
    return (shape.width(), shape.depth(), shape.height())


def support_surface(ctx: TaskContext, name: str, here: np.ndarray):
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


__all__ = ["ChoosePushHand", "PUSH_HANDS", "PlanFootsteps", "PlanLookAt", "PlanPassage", "PlanPosture", "PlanPush",
           "PlanReach", "PlanRetract", "pushing_hand"]
