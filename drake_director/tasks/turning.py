"""Turning tasks: a grasped wheel, handle or lever turned about its
affordance's axis, planned, then finished against what the robot's joints
say it turned; and a turn longer than one grasp reaches, made in grasps
(the DRC's valve: a full turn)."""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from drake_director.core.plan_lifecycle import Plan, PlanState
from drake_director.core.task_context import TaskContext
from drake_director.core.tasks import Task, TaskFailed, choice, execute, number
from drake_director.tasks.common import SIDES, OutOfReachFailure, as_task_failure, planned, robot_state, turn_axis
from drake_director.tasks.execution import WaitForExecution, check_ended, plan_approve_commit
from drake_director.tasks.flow import UserPrompt
from drake_director.tasks.planning import PlanReach, PlanRetract
from drake_director.tasks.robot import Gripper


@dataclass(kw_only=True)
class PlanTurn(Task):
    """Plans the grasping hand's turn about an affordance's axis (a wheel's, a crank's):
    ``angle`` in degrees, positive counter-clockwise as the robot sees it
    (the right-hand rule about the axis, which points at the robot).
    With ``from_rest`` the angle is measured from the object's rest, where
    the hand was when it first turned it since the gripper closed on it
    (TaskStore.turn_rests): the turn goes to ``angle`` past the rest however
    far the hand has gone already, so planning it again after a press that
    fell short presses the rest of the way (and FinishTurn measures from the
    rest too)."""

    plans_motion = True

    side: str = choice("left", SIDES)
    affordance: str = ""
    axis_frame: str = ""
    """The affordance's frame whose z is the axis (empty: its body's)."""
    angle: float = number(90.0, minimum=-360.0, maximum=360.0, unit="deg")
    from_rest: bool = False
    force: float = number(0.0, minimum=0.0, maximum=150.0, unit="N",
                          doc="non-zero: the hand pushes with at most this along the turn (the arm gives beyond it)")
    plan: str = "turn"
    timeout: float = number(60.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"plan turn of {self.affordance}"

    async def run(self, ctx: TaskContext) -> None:
        state = robot_state(ctx)
        affordance, side, angle = self.value(ctx, "affordance"), self.value(ctx, "side"), float(self.value(ctx, "angle"))
        center, axis = turn_axis(ctx, affordance, self.value(ctx, "axis_frame"))
        hand = hand_about(ctx, state, side, center, axis)
        turn, what = math.radians(angle), f"turn {affordance} {angle:+.0f} deg with the {side} hand"
        if self.value(ctx, "from_rest"):
            start = ctx.store.turn_rests.setdefault((affordance, self.value(ctx, "axis_frame")), hand)
            turn -= angle_between(start, hand, axis)
            what = (f"turn {affordance} to {angle:+.0f} deg from its rest ({math.degrees(turn):+.0f} more) "
                    f"with the {side} hand")
        else:
            start = hand
        ctx.store.turn_starts[affordance] = start
        force = float(self.value(ctx, "force"))
        if force > 0.0:
            what += f", at most {force:.0f} N"
        future = ctx.app.planner.turn(state, side, center, axis, turn, force)
        await planned(ctx, self.value(ctx, "plan"), future, state, what, float(self.value(ctx, "timeout")))


def turned_about(X, center, axis, angle: float):
    """The pose ``X`` turned ``angle`` [rad] about the axis through ``center``
    (an affordance moved as the object turned; a teleop goal moved round a rim)."""
    from pydrake.common.eigen_geometry import AngleAxis
    from pydrake.math import RigidTransform, RotationMatrix

    R = RotationMatrix(AngleAxis(angle, axis))
    return RigidTransform(R @ X.rotation(), center + R.matrix() @ (X.translation() - center))


def _about(p: np.ndarray, center: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """A point's unit direction from the axis, in the plane normal to it."""
    p = p - center
    p = p - (p @ axis) * axis
    return p / max(float(np.linalg.norm(p)), 1e-9)


def angle_between(start: np.ndarray, now: np.ndarray, axis: np.ndarray) -> float:
    """rad from ``start`` to ``now`` about ``axis`` (right-handed, within a half turn)."""
    return math.atan2(float(np.cross(start, now) @ axis), float(start @ now))


def hand_about(ctx: TaskContext, state, side: str, center: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Where the grasp frame is about the axis: its unit direction from the
    axis, in the plane normal to it."""
    ik = ctx.app.kinematics
    return _about(ik.frame_pose(ik.q_from_state(state), ctx.app.robot.hands[side].grasp_frame).translation(),
                  center, axis)


async def _turn_ended(ctx: TaskContext, plan: Plan, timeout: float) -> None:
    if plan.state in (PlanState.CANDIDATE, PlanState.APPROVED):
        raise TaskFailed(f"plan {plan.plan_id} ({plan.description}) was not committed")
    await ctx.result(plan.done, timeout, what=f"end of {plan.description}")
    check_ended(ctx, plan, short_ok=True)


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
    axis_frame: str = ""
    """The affordance's frame whose z is the axis (empty: its body's), as the turn's."""
    angle: float = number(90.0, minimum=-360.0, maximum=360.0, unit="deg")
    plan: str = "turn"
    """The committed turn to wait for first (its end, however it ended)."""
    tolerance: float = number(2.0, minimum=0.1, unit="deg")
    attempts: int = 3
    short: str = ""
    """What the operator is told when it stays short (empty: a grasp's check); what it turned is added."""
    retry_from: str = ""
    """The task continuing runs from when it stays short (empty: this one): TaskFailed.retry_from."""
    force: float = number(0.0, minimum=0.0, maximum=150.0, unit="N", doc="the turn's force limit (PlanTurn's)")
    settle: float = number(0.5, minimum=0.0, unit="s", doc="wait before measuring")
    timeout: float = number(60.0, minimum=0.1, unit="s")
    autonomous: bool = True
    commits_motion = True

    def default_name(self) -> str:
        return f"finish turn of {self.affordance}"

    async def run(self, ctx: TaskContext) -> None:
        affordance, side = self.value(ctx, "affordance"), self.value(ctx, "side")
        start = ctx.store.turn_starts.get(affordance)
        if start is None:
            raise TaskFailed(f"no turn of {affordance} was planned: run its PlanTurn first")
        center, axis = turn_axis(ctx, affordance, self.value(ctx, "axis_frame"))
        wanted = math.radians(float(self.value(ctx, "angle")))
        tolerance = math.radians(float(self.value(ctx, "tolerance")))
        timeout = float(self.value(ctx, "timeout"))
        await _turn_ended(ctx, ctx.store.plan(self.value(ctx, "plan")), timeout)
        for attempt in range(int(self.value(ctx, "attempts")) + 1):
            await ctx.sleep(float(self.value(ctx, "settle")))
            state = robot_state(ctx)
            now = hand_about(ctx, state, side, center, axis)
            done = angle_between(start, now, axis)
            if abs(wanted) > math.pi:  # past half a turn the direction alone is ambiguous
                done += 2 * math.pi * round((wanted - done) / (2 * math.pi))
            remainder = wanted - done
            ctx.store.turns_done[affordance] = done
            if abs(remainder) <= tolerance:
                ctx.log(f"turned {math.degrees(done):+.1f} deg of {math.degrees(wanted):+.0f}")
                return
            if attempt == int(self.value(ctx, "attempts")):
                break
            ctx.log(f"turned {math.degrees(done):+.1f} deg of {math.degrees(wanted):+.0f}: "
                    f"turning {math.degrees(remainder):+.1f} deg more")
            future = ctx.app.planner.turn(state, side, center, axis, remainder, float(self.value(ctx, "force")))
            plan = await planned(ctx, "turn_rest", future, state, f"the rest of the {affordance} turn "
                                  f"({math.degrees(remainder):+.1f} deg)", float(self.value(ctx, "timeout")))
            with as_task_failure():
                ctx.app.plans.approve(plan, by="autonomy")
                ctx.app.plans.commit(plan, by=f"task {self.name}")
            await _turn_ended(ctx, plan, timeout)
        turned = f"{math.degrees(done):+.1f} deg of {math.degrees(wanted):+.0f}"
        retry = self.value(ctx, "retry_from")
        if self.value(ctx, "short"):
            raise TaskFailed(f"{self.value(ctx, 'short')} (turned {turned})", retry_from=retry)
        raise TaskFailed(f"the {affordance} turned {turned} after {self.value(ctx, 'attempts')} corrections; check "
                         "the grasp, then turn the rest with teleop or run the turn again", retry_from=retry)


@dataclass(kw_only=True)
class FollowTurn(Task):
    """Moves an affordance as its last finished turn moved the object (a door
    swung about its hinge by the hand that holds it): rotated about the axis
    of its ``axis_frame`` by what the hand measured, so that what is planned
    next (the handle let up, a push) is planned on the object where it is."""

    affordance: str = ""
    axis_frame: str = ""
    autonomous: bool = True  # it moves the model, not the robot

    def default_name(self) -> str:
        return f"move {self.affordance} as it turned"

    async def run(self, ctx: TaskContext) -> None:
        affordance = self.value(ctx, "affordance")
        done = ctx.store.turns_done.get(affordance)
        if done is None:
            raise TaskFailed(f"no finished turn of {affordance} to follow: run its FinishTurn first")
        center, axis = turn_axis(ctx, affordance, self.value(ctx, "axis_frame"))
        with as_task_failure():
            item = ctx.app.affordances.get(affordance)
            item.set_pose(turned_about(item.pose(), center, axis, done))
        ctx.log(f"{affordance} moved {math.degrees(done):+.1f} deg about its {self.value(ctx, 'axis_frame') or 'axis'}")


@dataclass(kw_only=True)
class TurnInGrasps(Task):
    """Turns ``angle`` in as many grasps as it takes (the regrasp cycle):
    each grasp reaches for the rim in the posture from which its part of the
    turn is feasible, goes in, closes, turns, finishes the part against the
    hand's measured turn (FinishTurn) and, while some is left, opens and
    backs out for the next. A part is at most ``per_grasp``; when the planner
    finds the arm cannot turn that far from here, it tries ``shrink`` times
    as far, down to ``min_grasp``: as far as the wrist allows. Only the last
    part is finished to ``tolerance``; the last grasp stays closed (the
    sequence's release follows). A failure pauses with how far the turn has
    gone; continuing goes on from there.

    Each plan is approved by the operator, each grasp confirmed; with
    ``command_each`` the operator also asks for each plan (the valve
    experiment's feature sets 2 and 3, where nothing is planned unasked)."""

    plans_motion = True
    asks_operator = True
    approves_plan = True
    commits_plan = True
    commits_motion = True

    side: str = choice("left", SIDES)
    affordance: str = ""
    axis_frame: str = ""
    """The affordance's frame whose z is the axis (empty: its body's)."""
    angle: float = number(360.0, minimum=-720.0, maximum=720.0, unit="deg")
    per_grasp: float = number(120.0, minimum=10.0, maximum=180.0, unit="deg",
                              doc="the most one grasp turns")
    min_grasp: float = number(30.0, minimum=5.0, maximum=180.0, unit="deg",
                              doc="a grasp that cannot turn this far fails the task")
    shrink: float = number(0.75, minimum=0.3, maximum=0.95, doc="a part the arm cannot turn is tried this much shorter")
    standoff: float = number(0.12, minimum=0.05, maximum=0.3, unit="m",
                             doc="pregrasp distance from the rim, and how far the hand backs out between grasps")
    tolerance: float = number(2.0, minimum=0.1, unit="deg", doc="the last part is finished to within this")
    max_grasps: int = 8
    command_each: bool = False
    timeout: float = number(60.0, minimum=0.1, unit="s", doc="longest wait for each motion")

    def default_name(self) -> str:
        return f"turn {self.affordance} in grasps"

    async def run(self, ctx: TaskContext) -> None:
        affordance, side = self.value(ctx, "affordance"), self.value(ctx, "side")
        wanted = math.radians(float(self.value(ctx, "angle")))
        tolerance = math.radians(float(self.value(ctx, "tolerance")))
        key = f"{self.name}: {affordance}"
        done = ctx.store.turn_progress.get(key, 0.0)
        if done:
            ctx.log(f"{self.name}: going on from {math.degrees(done):+.1f} deg")
        for grasp in range(1, int(self.value(ctx, "max_grasps")) + 1):
            remainder = wanted - done
            if abs(remainder) <= 2 * tolerance:
                break
            if self._holding(ctx):
                await self._let_go(ctx, grasp)
            part = await self._grasp(ctx, grasp, remainder)
            await self._turn(ctx, grasp, part, last=abs(remainder - part) <= 2 * tolerance)
            done += ctx.store.turns_done[affordance]
            ctx.store.turn_progress[key] = done
            ctx.log(f"{self.name}: grasp {grasp} turned {math.degrees(ctx.store.turns_done[affordance]):+.1f} deg, "
                    f"{math.degrees(done):+.1f} of {math.degrees(wanted):+.0f} so far")
        else:
            raise TaskFailed(f"{self.name}: {math.degrees(done):+.1f} deg of {math.degrees(wanted):+.0f} after "
                             f"{self.value(ctx, 'max_grasps')} grasps; check the grasp, then continue (it goes on "
                             "from here)")
        ctx.store.turn_progress.pop(key, None)
        ctx.log(f"{self.name}: turned {math.degrees(done):+.1f} deg of {math.degrees(wanted):+.0f}")

    # --- one grasp's parts -------------------------------------------------------
    def _holding(self, ctx: TaskContext) -> bool:
        """A resumed turn: the hand may still hold the rim from the grasp that failed."""
        return f"{self.name}: {self.value(ctx, 'affordance')}" in ctx.store.turn_progress

    async def _ask(self, ctx: TaskContext, what: str) -> None:
        if bool(self.value(ctx, "command_each")):
            await execute(UserPrompt(name=f"operator: {what}",
                                     message=f"Operator: {what} (pick it in the UI and press it)"), ctx)

    async def _approved(self, ctx: TaskContext, plan: str, what: str, make) -> None:
        """Plans (``make()``), asks for approval and commits ``plan``, made again
        if the arm settled meanwhile (a grasp closing moves the wrist)."""
        async def ask_and_make():
            await self._ask(ctx, f"plan the {what}")
            await make()
        await plan_approve_commit(ctx, plan, ask_and_make, by=f"task {self.name}", approval=f"approve {what}")

    async def _motion(self, ctx: TaskContext, plan: str, what: str, make) -> None:
        await self._approved(ctx, plan, what, make)
        await execute(WaitForExecution(name=f"wait for {what}", plan=plan, timeout=float(self.value(ctx, "timeout"))),
                      ctx)

    async def _let_go(self, ctx: TaskContext, grasp: int) -> None:
        side = self.value(ctx, "side")
        await execute(Gripper(name=f"open for grasp {grasp}", side=side, action="open", settle=1.0), ctx)
        retract = PlanRetract(name=f"plan back out for grasp {grasp}", side=side,
                              distance=float(self.value(ctx, "standoff")), plan="regrasp_retract")
        await self._motion(ctx, "regrasp_retract", f"back out for grasp {grasp}", lambda: execute(retract, ctx))

    def _parts(self, ctx: TaskContext, remainder: float) -> Iterator[float]:
        """The parts to try, longest first: at most per_grasp, shrinking to min_grasp."""
        part = min(abs(remainder), math.radians(float(self.value(ctx, "per_grasp"))))
        shortest = min(abs(remainder), math.radians(float(self.value(ctx, "min_grasp"))))
        while True:
            yield math.copysign(part, remainder)
            if part <= shortest + 1e-9:
                return
            part = max(shortest, part * float(self.value(ctx, "shrink")))

    async def _longest(self, ctx: TaskContext, remainder: float, make, what: str) -> float:
        """The longest part of ``remainder`` that ``make(part)`` plans."""
        failure = ""
        for part in self._parts(ctx, remainder):
            try:
                await make(part)
                return part
            except OutOfReachFailure as error:  # (any other failure, a planner error say, pauses)
                failure = str(error)
                ctx.log(f"{self.name}: the arm cannot turn {math.degrees(part):+.0f} deg {what}")
        raise TaskFailed(f"{self.name}: no grasp turns even {self.value(ctx, 'min_grasp'):g} deg {what} ({failure}); "
                         "step closer to or more squarely in front of the axis, or open the hand, then continue")

    async def _grasp(self, ctx: TaskContext, grasp: int, remainder: float) -> float:
        """Reaches and closes on the rim; the part of the turn the reach was planned for."""
        side, affordance = self.value(ctx, "side"), self.value(ctx, "affordance")
        standoff = float(self.value(ctx, "standoff"))
        chosen = [remainder]

        def reach(part: float):
            return execute(PlanReach(name=f"plan reach for grasp {grasp} ({math.degrees(part):+.0f} deg)",
                                     side=side, affordance=affordance, frame="grasp", standoff=standoff,
                                     turn_angle=math.degrees(part), axis_frame=self.value(ctx, "axis_frame"),
                                     plan="regrasp_reach"), ctx)

        async def make() -> None:
            chosen[0] = await self._longest(ctx, remainder, reach, "from a grasp here")

        await self._motion(ctx, "regrasp_reach", f"reach for grasp {grasp}", make)
        approach = PlanReach(name=f"plan approach for grasp {grasp}", side=side, affordance=affordance,
                             frame="grasp", back="fixed", plan="regrasp_approach")
        await self._motion(ctx, "regrasp_approach", f"approach for grasp {grasp}", lambda: execute(approach, ctx))
        await execute(UserPrompt(name=f"confirm grasp {grasp}",
                                 message="The hand is on the rim. Close the gripper?"), ctx)
        key = f"{self.name}: {affordance}"
        ctx.store.turn_progress.setdefault(key, 0.0)  # from here on a resumed turn lets go first
        await execute(Gripper(name=f"close for grasp {grasp}", side=side, action="close", settle=1.0), ctx)
        return chosen[0]

    async def _turn(self, ctx: TaskContext, grasp: int, part: float, last: bool) -> None:
        """Turns the grasp's part; only the last is finished to the tolerance
        (an earlier one's shortfall or overshoot is the next one's to make up)."""
        side, affordance = self.value(ctx, "side"), self.value(ctx, "affordance")
        chosen = [part]

        def turn(tried: float):
            return execute(PlanTurn(name=f"plan turn of grasp {grasp} ({math.degrees(tried):+.0f} deg)", side=side,
                                    affordance=affordance, axis_frame=self.value(ctx, "axis_frame"),
                                    angle=math.degrees(tried), plan="regrasp_turn"), ctx)

        async def make() -> None:
            chosen[0] = await self._longest(ctx, part, turn, "from where the hand closed")

        await self._approved(ctx, "regrasp_turn", f"turn of grasp {grasp}", make)
        target = math.degrees(chosen[0])
        # Measured only, but the last: the next part makes up what this one missed.
        tolerance = float(self.value(ctx, "tolerance")) if last else 0.5 * abs(target)
        await execute(FinishTurn(name=f"finish turn of grasp {grasp}", side=side, affordance=affordance,
                                 axis_frame=self.value(ctx, "axis_frame"), angle=target, plan="regrasp_turn",
                                 tolerance=tolerance, settle=1.0,
                                 timeout=float(self.value(ctx, "timeout"))), ctx)

__all__ = ["FinishTurn", "FollowTurn", "PlanTurn", "TurnInGrasps", "angle_between", "hand_about", "turned_about"]
