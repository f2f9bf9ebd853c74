"""Teleoperation as tasks: a hand's goal set in the teleop panel where the
operator judges it (core/teleop.py), solved by the planner's whole-body IK
into a candidate plan; and a turn made in teleop steps, in as many grasps as
the arm needs. This is how the paper's feature set 1 worked (no affordance
planners: the operator moved goals by eye and approved each whole-body
solution), and what the valve experiment's feature set 1 runs."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform

from drake_director.core.plan_lifecycle import PlanOutOfReach
from drake_director.core.task_context import TaskContext
from drake_director.core.tasks import Task, TaskFailed, choice, execute, number
from drake_director.tasks.common import (REFUSALS, SIDES, OutOfReachFailure, affordance_frame, robot_state,
                                         turn_axis)
from drake_director.tasks.execution import WaitForExecution, plan_approve_commit
from drake_director.tasks.flow import UserPrompt
from drake_director.tasks.robot import Gripper
from drake_director.tasks.turning import angle_between, hand_about, turned_about


@dataclass(kw_only=True)
class PlanTeleopGoal(Task):
    """The ``side`` hand's teleop goal set where the operator puts it, and
    the teleop panel's whole-body IK solution to it as the candidate plan
    ``plan``: at ``frame`` of ``affordance`` (a goal placed by eye), or with
    ``from_goal`` where the hand's last teleop goal was; then turned
    ``angle`` about the affordance's axis and moved ``back`` against the
    goal's approach (its y: out of the palm). A goal the IK cannot reach
    (refused as out of reach, or solved infeasible) fails as out of reach,
    so a turn in steps stops there."""

    plans_motion = True

    side: str = choice("left", SIDES)
    affordance: str = ""
    frame: str = ""
    axis_frame: str = ""
    """The affordance's frame whose z is the axis ``angle`` turns about (empty: its body's)."""
    from_goal: bool = False
    angle: float = number(0.0, minimum=-180.0, maximum=180.0, unit="deg")
    back: float = number(0.0, minimum=0.0, maximum=0.5, unit="m")
    max_joint_move: float = number(0.0, minimum=0.0, maximum=6.3, unit="rad",
                                   doc="non-zero: a solution moving a joint further is out of reach (the IK "
                                   "found the goal only by swinging the arm round another way)")
    limit_margin: float = number(0.0, minimum=0.0, maximum=1.0, unit="rad",
                                 doc="non-zero: a solution this close to a joint's limit is out of reach (a "
                                 "wrist rolled to its stop: the next step would start there, and the "
                                 "controller refuses a plan from outside the limits)")
    plan: str = "teleop"
    timeout: float = number(60.0, minimum=0.1, unit="s")

    def default_name(self) -> str:
        return f"teleop {self.side} hand goal"

    async def run(self, ctx: TaskContext) -> None:
        teleop, side = ctx.app.teleop, self.value(ctx, "side")
        if side not in teleop.settings.hands:
            raise TaskFailed(f"no hand '{side}'; the robot has: {', '.join(teleop.settings.hands)}")
        affordance = self.value(ctx, "affordance")
        if self.value(ctx, "from_goal"):
            X = teleop.settings.goals.get(side)
            if X is None:
                raise TaskFailed(f"the {side} hand has no teleop goal yet: set one at an affordance first")
        else:
            X = affordance_frame(ctx, affordance, self.value(ctx, "frame"))
        what = []
        if angle := math.radians(float(self.value(ctx, "angle"))):
            X = turned_about(X, *turn_axis(ctx, affordance, self.value(ctx, "axis_frame")), angle)
            what.append(f"turned {math.degrees(angle):+.0f} deg about {affordance}")
        if back := float(self.value(ctx, "back")):
            X = RigidTransform(X.rotation(), X.translation() - back * X.rotation().col(1))
            what.append(f"{100 * back:.0f} cm back")
        robot_state(ctx)  # (the solve needs the robot's state: say so as a task failure)
        teleop.set_goal(side, X)
        description = f"teleop {side} hand goal" + (f" ({', '.join(what)})" if what else "")
        try:
            plan = await ctx.result(teleop.solve(), float(self.value(ctx, "timeout")),
                                    what=f"{description} solution from the planner")
        except PlanOutOfReach as refused:
            raise OutOfReachFailure(str(refused)) from None
        except REFUSALS as refused:
            raise TaskFailed(str(refused)) from None
        if not plan.feasible:
            raise OutOfReachFailure(f"{description}: the whole-body IK found no feasible posture ({plan.summary})")
        _check_step(ctx, plan, description, float(self.value(ctx, "max_joint_move")),
                    float(self.value(ctx, "limit_margin")))
        ctx.store.plans[self.value(ctx, "plan")] = plan
        ctx.log(f"{description}: {plan.summary}")


def _check_step(ctx: TaskContext, plan, description: str, max_move: float, margin: float) -> None:
    """A step's solution is out of reach when it swings a joint further than
    ``max_move`` or ends within ``margin`` of a joint's limit (0: unchecked)."""
    names = plan.trajectory.joint_name
    positions = np.asarray(plan.trajectory.positions, dtype=float)
    if max_move and len(positions):
        moves = np.abs(positions[-1] - positions[0])
        if moves.max(initial=0.0) > max_move:
            raise OutOfReachFailure(f"{description}: the solution swings {names[int(np.argmax(moves))]} "
                                    f"{moves.max():.2f} rad, more than the {max_move:.2f} a step may (the arm is at "
                                    "the end of its reach here)")
    if margin and len(positions):
        ik = ctx.app.kinematics
        lower, upper = ik.plant.GetPositionLowerLimits(), ik.plant.GetPositionUpperLimits()
        for name, q in zip(names, positions[-1]):
            i = ik.q_index(name)
            if q < lower[i] + margin or q > upper[i] - margin:
                raise OutOfReachFailure(f"{description}: {name} ends {q:.2f} rad, within {margin:.2f} of its "
                                        f"limits [{lower[i]:.2f}, {upper[i]:.2f}] (the arm is at the end of its "
                                        "travel here)")


def _at_a_stop(ctx: TaskContext, state, side: str, margin: float) -> str:
    """Which joint of the ``side`` arm is within ``margin`` of a limit, and where ("": none)."""
    ik = ctx.app.kinematics
    q = ik.q_from_state(state)
    lower, upper = ik.plant.GetPositionLowerLimits(), ik.plant.GetPositionUpperLimits()
    for name in ctx.app.robot.arm_joints(side):
        i = ik.q_index(name)
        if np.isfinite(lower[i]) and q[i] < lower[i] + margin or np.isfinite(upper[i]) and q[i] > upper[i] - margin:
            return f"{name} at {q[i]:.2f} rad, within {margin:.2f} of its limits [{lower[i]:.2f}, {upper[i]:.2f}]"
    return ""


@dataclass(kw_only=True)
class TeleopTurn(Task):
    """Turns ``angle`` about ``affordance``'s axis (a goal ring placed where
    the operator judges the wheel) in teleop steps of ``step``: the hand's
    goal before the rim, onto it, the gripper closed, then the goal turned
    a step at a time about the judged axis, each solution approved and
    executed, until a step is out of the arm's reach; then open, back out
    ``standoff`` and grasp again at the same place on the rim (the wheel
    has turned under it), until the hand has turned the whole angle, as
    the operator counts it from the hand (about the judged axis). The last
    grasp stays closed (the sequence's release follows). Resumed after a
    failure, it goes on from what it had turned."""

    plans_motion = True
    asks_operator = True
    approves_plan = True
    commits_plan = True
    commits_motion = True

    side: str = choice("left", SIDES)
    affordance: str = ""
    axis_frame: str = ""
    angle: float = number(360.0, minimum=-720.0, maximum=720.0, unit="deg")
    step: float = number(30.0, minimum=5.0, maximum=90.0, unit="deg", doc="the most one teleop step turns")
    standoff: float = number(0.12, minimum=0.05, maximum=0.3, unit="m",
                             doc="the goal before the rim, and how far the hand backs out between grasps")
    tolerance: float = number(2.0, minimum=0.1, unit="deg", doc="done when this close, as the operator counts")
    back: str = choice("fixed", ("fixed", "limited", "free"))
    """The back's teleop mode while turning: fixed, the arm alone turns the wheel and where its reach
    ends the grasp does (left free, the IK twisted the back on step after step and the robot fell)."""
    max_joint_move: float = number(0.6, minimum=0.05, maximum=6.3, unit="rad",
                                   doc="a turn step's solution moving a joint further ends the grasp")
    limit_margin: float = number(0.1, minimum=0.0, maximum=1.0, unit="rad",
                                 doc="a turn step's solution this close to a joint's limit ends the grasp")
    max_grasps: int = 8
    timeout: float = number(60.0, minimum=0.1, unit="s", doc="longest wait for each motion")

    def default_name(self) -> str:
        return f"teleop turn of {self.affordance}"

    async def run(self, ctx: TaskContext) -> None:
        affordance = self.value(ctx, "affordance")
        wanted = math.radians(float(self.value(ctx, "angle")))
        tolerance = math.radians(float(self.value(ctx, "tolerance")))
        key = f"{self.name}: {affordance}"
        done = ctx.store.turn_progress.get(key, 0.0)
        try:
            ctx.app.teleop.set_mode("back", self.value(ctx, "back"))
        except ValueError as error:  # a robot with no back
            ctx.log(f"{self.name}: {error}")
        for grasp in range(1, int(self.value(ctx, "max_grasps")) + 1):
            if abs(wanted - done) <= tolerance:
                break
            if key in ctx.store.turn_progress:  # the hand holds the rim from the last grasp (or a failed one)
                await self._let_go(ctx, grasp)
            await self._grasp(ctx, grasp)
            ctx.store.turn_progress[key] = done
            turned = await self._steps(ctx, grasp, wanted - done)
            done += turned
            ctx.store.turn_progress[key] = done
            ctx.log(f"{self.name}: grasp {grasp} turned {math.degrees(turned):+.1f} deg, "
                    f"{math.degrees(done):+.1f} of {math.degrees(wanted):+.0f} so far")
        else:
            raise TaskFailed(f"{self.name}: {math.degrees(done):+.1f} deg of {math.degrees(wanted):+.0f} after "
                             f"{self.value(ctx, 'max_grasps')} grasps; check the grasp, then continue (it goes on "
                             "from here)")
        ctx.store.turn_progress.pop(key, None)
        ctx.log(f"{self.name}: turned {math.degrees(done):+.1f} deg of {math.degrees(wanted):+.0f}")

    def _goal(self, ctx: TaskContext, name: str, plan: str, **goal) -> PlanTeleopGoal:
        return PlanTeleopGoal(name=name, side=self.value(ctx, "side"), affordance=self.value(ctx, "affordance"),
                              axis_frame=self.value(ctx, "axis_frame"), plan=plan,
                              timeout=float(self.value(ctx, "timeout")), **goal)

    async def _teleop(self, ctx: TaskContext, what: str, goal: PlanTeleopGoal) -> None:
        """The operator moves the goal (a prompt: the teleop action), the solution approved and executed."""
        async def make() -> None:
            await execute(UserPrompt(name=f"operator: {what}", message=f"Operator: teleop the hand: {what}"), ctx)
            await execute(goal, ctx)

        await plan_approve_commit(ctx, goal.plan, make, by=f"task {self.name}", approval=f"approve {what}")
        await execute(WaitForExecution(name=f"wait for {what}", plan=goal.plan, short_ok=True,
                                       timeout=float(self.value(ctx, "timeout"))), ctx)

    async def _grasp(self, ctx: TaskContext, grasp: int) -> None:
        standoff = float(self.value(ctx, "standoff"))
        await self._teleop(ctx, f"goal before the rim for grasp {grasp}",
                           self._goal(ctx, f"teleop before the rim for grasp {grasp}", "teleop_reach",
                                      frame="grasp", back=standoff))
        await self._teleop(ctx, f"goal onto the rim for grasp {grasp}",
                           self._goal(ctx, f"teleop onto the rim for grasp {grasp}", "teleop_approach",
                                      frame="grasp"))
        await execute(UserPrompt(name=f"confirm grasp {grasp}", message="The hand is on the rim. Close the gripper?"),
                      ctx)
        await execute(Gripper(name=f"close for grasp {grasp}", side=self.value(ctx, "side"), action="close",
                              settle=1.0), ctx)

    async def _steps(self, ctx: TaskContext, grasp: int, remainder: float) -> float:
        """Turn steps of this grasp until the remainder is turned or the arm
        reaches no further; what the hand turned about the judged axis."""
        side, affordance = self.value(ctx, "side"), self.value(ctx, "affordance")
        center, axis = turn_axis(ctx, affordance, self.value(ctx, "axis_frame"))
        start = hand_about(ctx, robot_state(ctx), side, center, axis)
        step, tolerance = math.radians(float(self.value(ctx, "step"))), math.radians(float(self.value(ctx, "tolerance")))
        turned, k = 0.0, 0
        while abs(remainder - turned) > tolerance:
            k += 1
            part = math.copysign(min(step, abs(remainder - turned)), remainder)
            try:
                await self._teleop(ctx, f"turn step {k} of grasp {grasp} ({math.degrees(part):+.0f} deg)",
                                   self._goal(ctx, f"teleop turn step {k} of grasp {grasp}", "teleop_turn",
                                              from_goal=True, angle=math.degrees(part),
                                              max_joint_move=float(self.value(ctx, "max_joint_move")),
                                              limit_margin=float(self.value(ctx, "limit_margin"))))
            except OutOfReachFailure as error:
                ctx.log(f"{self.name}: grasp {grasp} reaches no further ({error})")
                break
            state = robot_state(ctx)
            turned = _unwrapped(turned, angle_between(start, hand_about(ctx, state, side, center, axis), axis))
            if stop := _at_a_stop(ctx, state, side, float(self.value(ctx, "limit_margin"))):
                ctx.log(f"{self.name}: grasp {grasp} reaches no further ({stop})")
                break
        if k == 1 and turned == 0.0:
            raise TaskFailed(f"{self.name}: grasp {grasp} could not turn the hand at all; step closer to or more "
                             "squarely in front of the wheel, then continue")
        return turned

    async def _let_go(self, ctx: TaskContext, grasp: int) -> None:
        await execute(Gripper(name=f"open for grasp {grasp}", side=self.value(ctx, "side"), action="open",
                              settle=1.0), ctx)
        await self._teleop(ctx, f"hand back out for grasp {grasp}",
                           self._goal(ctx, f"teleop back out for grasp {grasp}", "teleop_back", from_goal=True,
                                      back=float(self.value(ctx, "standoff"))))


def _unwrapped(previous: float, now: float) -> float:
    """``now`` (within a half turn) taken to the turn nearest ``previous``."""
    return now + 2 * math.pi * round((previous - now) / (2 * math.pi))


__all__ = ["PlanTeleopGoal", "TeleopTurn"]
