"""An object in the hand: where it sits in the grasp, the affordance kept
where the hand carries it, and whether the hand carried it where it was to
go (a plug into its socket). The grasp is measured once, when the hand has
closed on the object (the fitted object and the hand's pose from the
joints); from then on the object is where the hand is, so a reach can aim
the object's frame rather than the hand's (PlanReach's ``holding``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RotationMatrix

from drake_director.core.task_context import TaskContext
from drake_director.core.tasks import Task, TaskFailed, choice, number
from drake_director.tasks.common import SIDES, affordance_frame, as_task_failure, robot_state


def hand_pose(ctx: TaskContext, side: str):
    """The hand's grasp frame in the world, from the robot's joints now."""
    ik = ctx.app.kinematics
    return ik.frame_pose(ik.q_from_state(robot_state(ctx)), ctx.app.robot.hands[side].grasp_frame)


def fingers_middle(ctx: TaskContext, side: str) -> tuple[np.ndarray, np.ndarray] | None:
    """For a hand of two fingers: the middle between them and the way they
    close (world, unit), from the joints now (each finger's body frame lies
    on its inner face, as the robot files give them); None for another hand."""
    joints = ctx.app.robot.hands[side].gripper_joints
    if len(joints) != 2:
        return None
    ik = ctx.app.kinematics
    q = ik.q_from_state(robot_state(ctx))
    p1, p2 = (ik.frame_pose(q, ik.plant.GetJointByName(name).child_body().body_frame().name()).translation()
              for name in joints)
    gap = p1 - p2
    if np.linalg.norm(gap) < 1e-6:
        return None  # closed on nothing
    return 0.5 * (p1 + p2), gap / np.linalg.norm(gap)


def _turning(a: np.ndarray, b: np.ndarray) -> RotationMatrix:
    """The least rotation taking direction ``a`` onto direction ``b``."""
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    axis = np.cross(a, b)
    if np.linalg.norm(axis) < 1e-12:
        return RotationMatrix()
    return RotationMatrix(AngleAxis(float(np.arctan2(np.linalg.norm(axis), a @ b)), axis / np.linalg.norm(axis)))


def held(ctx: TaskContext, affordance: str):
    """(side, X_HO): the hand holding ``affordance`` and the object's pose in its grasp frame."""
    found = ctx.store.held.get(affordance)
    if found is None:
        raise TaskFailed(f"no hand holds {affordance}: close the gripper on it and run 'hold {affordance}' first")
    return found


@dataclass(kw_only=True)
class HoldInHand(Task):
    """The hand has closed on ``affordance``: the object's pose in its grasp
    (from the fitted object and the hand's pose now) is kept for the tasks
    that carry it."""

    side: str = choice("left", SIDES)
    affordance: str = ""
    pivot: str = ""
    """A frame of the object that stays put as the fingers close (a seated
    plug's tip, held in its socket's bore): the fingers turn the object
    about it rather than move it (empty: they move it)."""
    autonomous: bool = True  # it records, it does not move

    def default_name(self) -> str:
        return f"hold {self.affordance}"

    async def run(self, ctx: TaskContext) -> None:
        side, affordance = self.value(ctx, "side"), self.value(ctx, "affordance")
        with as_task_failure():
            held_object = ctx.app.affordances.get(affordance)
            X_WO = held_object.pose()
        closed = fingers_middle(ctx, side)
        if closed is not None and "grasp" in held_object.frames():
            # Two fingers closed on it centre it between them: along the way they close its grasp frame is
            # where the fingers' middle is (measured by the fingers' joints), not where the fit put it (the
            # plug's fit was 3 mm off up and down, and the plug moved 3.5 mm in the hand as it came out of
            # its socket, measured).
            middle, closing = closed
            grasp = held_object.frame_pose("grasp").translation()
            shift = float((middle - grasp) @ closing)
            if pivot := self.value(ctx, "pivot"):
                # A plug seated in its bore droops there (1.9 degrees, measured), and the fit carried it level:
                # turned about its tip onto the fingers' middle it droops as it does (3.1 mm at its tip).
                with as_task_failure():
                    p = held_object.frame_pose(pivot).translation()
                X_WO = RigidTransform(_turning(grasp - p, grasp - p + shift * closing), p) \
                    @ RigidTransform(-p) @ X_WO
                ctx.log(f"{affordance} centred between the fingers: turned about its {pivot}, its grasp moved "
                        f"{1000 * shift:+.1f} mm along their closing")
            else:
                X_WO = RigidTransform(shift * closing) @ X_WO
                ctx.log(f"{affordance} centred between the fingers: moved {1000 * shift:+.1f} mm along their "
                        "closing")
        X_WH = hand_pose(ctx, side)
        X_HO = X_WH.inverse() @ X_WO
        ctx.store.held[affordance] = (side, X_HO)
        ctx.log(f"{affordance} held in the {side} hand, {100 * np.linalg.norm(X_HO.translation()):.1f} cm from its "
                "grasp frame")


@dataclass(kw_only=True)
class FollowHand(Task):
    """Moves a held affordance to where the hand holding it is now (after a
    motion that carried it)."""

    affordance: str = ""
    autonomous: bool = True  # it moves the model, not the robot

    def default_name(self) -> str:
        return f"move {self.affordance} with the hand"

    async def run(self, ctx: TaskContext) -> None:
        affordance = self.value(ctx, "affordance")
        side, X_HO = held(ctx, affordance)
        with as_task_failure():
            ctx.app.affordances.get(affordance).set_pose(hand_pose(ctx, side) @ X_HO)


@dataclass(kw_only=True)
class CheckCarried(Task):
    """Whether the held object's frame (from the hand, as it holds it) is at
    an affordance's frame: within ``depth`` along that frame's x (a plug's
    way into its socket) and ``offset`` across it. Fails with ``short`` (and
    how far off it is) otherwise; ``retry_from`` is what continuing runs."""

    affordance: str = ""
    """The held object."""
    target: str = ""
    frame: str = ""
    depth: float = number(0.006, minimum=0.0, unit="m")
    offset: float = number(0.005, minimum=0.0, unit="m")
    short: str = ""
    retry_from: str = ""
    settle: float = number(0.5, minimum=0.0, unit="s", doc="wait before measuring")
    autonomous: bool = True  # it measures

    def default_name(self) -> str:
        return f"check {self.affordance} at {self.target} {self.frame}"

    async def run(self, ctx: TaskContext) -> None:
        affordance = self.value(ctx, "affordance")
        await ctx.sleep(float(self.value(ctx, "settle")))
        side, X_HO = held(ctx, affordance)
        X_TO = affordance_frame(ctx, self.value(ctx, "target"), self.value(ctx, "frame")).inverse() \
            @ hand_pose(ctx, side) @ X_HO
        along, across = float(X_TO.translation()[0]), float(np.linalg.norm(X_TO.translation()[1:]))
        where = (f"{100 * along:+.1f} cm along, {100 * across:.1f} cm across {self.value(ctx, 'target')} "
                 f"{self.value(ctx, 'frame')}")
        if abs(along) > float(self.value(ctx, "depth")) or across > float(self.value(ctx, "offset")):
            why = self.value(ctx, "short") or f"{affordance} is not at {self.value(ctx, 'target')}"
            raise TaskFailed(f"{why} (it is {where})", retry_from=self.value(ctx, "retry_from"))
        ctx.log(f"{affordance} at {where}")


__all__ = ["CheckCarried", "FollowHand", "HoldInHand", "fingers_middle", "hand_pose", "held"]
