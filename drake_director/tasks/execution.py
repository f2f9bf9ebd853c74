"""Execution tasks: the operator approves a plan, it is committed to the
robot, and the robot's end of it is awaited and judged."""

from __future__ import annotations

from collections.abc import Awaitable, Callable, Sequence
from dataclasses import dataclass

from drake_director.core.plan_lifecycle import Plan, PlanStartMoved, PlanState, ReasonCode
from drake_director.core.task_context import TaskContext
from drake_director.core.tasks import Task, TaskFailed, execute, number
from drake_director.tasks.common import REFUSALS, as_task_failure, robot_state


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
        plan = ctx.store.plan(self.value(ctx, "plan"))
        text = f"Approve plan {plan.plan_id}: {plan.description}?\n{plan.summary}\n{plan.feasibility_text()}"
        timeout = float(self.value(ctx, "timeout")) or None
        answer = await ctx.prompt(text, timeout=timeout, default="reject" if timeout else None)
        with as_task_failure():
            if answer == "accept":
                ctx.app.plans.approve(plan, by=ctx.answered_by)
                return
            ctx.app.plans.reject(plan, by=ctx.answered_by)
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
        plan = ctx.store.plan(self.value(ctx, "plan"))
        with as_task_failure():
            if self.autonomous and plan.state is PlanState.CANDIDATE:
                ctx.app.plans.approve(plan, by="autonomy")
            ctx.app.plans.commit(plan, by=f"task {self.name}",
                                 override_infeasible=bool(self.value(ctx, "override_infeasible")))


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
        plan = ctx.store.plan(key)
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
                    with as_task_failure():
                        plan = ctx.app.plans.recommit(plan, by=ctx.answered_by)
                    ctx.store.plans[key] = plan
        check_ended(ctx, plan, bool(self.value(ctx, "short_ok")))


def check_ended(ctx: TaskContext, plan: Plan, short_ok: bool) -> None:
    """A plan's end as the task's outcome: success, or with ``short_ok`` an
    end short of its last posture (a motion against something); else the
    failure with the robot's reason."""
    if plan.state is PlanState.SUCCEEDED:
        return
    if short_ok and plan.state is PlanState.FAILED and plan.reason_code is ReasonCode.SHORT_OF_POSTURE:
        ctx.log(f"{plan.description} ended short of its posture ({plan.reason})")
        return
    raise TaskFailed(f"{plan.description} {plan.state.value}: {plan.reason or 'no reason given'}")


SETTLED_SPEED = 0.05
"""rad/s: a plan's joints moving slower than this are still (made again from there, it starts there)."""
SETTLE_WAIT = 2.0
"""s: the most a plan made again waits for its joints to come still."""


async def settled(ctx: TaskContext, joints: Sequence[str] | None = None) -> None:
    """Until ``joints`` (every joint: None) move slower than SETTLED_SPEED,
    at most SETTLE_WAIT: an arm held compliant by a push goes on settling for
    a while after it (measured: a plan made again 0.02 s after the first,
    the wrist still 0.056 rad on from its start)."""
    deadline = ctx.clock.now() + SETTLE_WAIT
    while ctx.clock.now() < deadline:
        state = robot_state(ctx)
        speeds = [abs(v) for n, v in zip(state.joint_name, state.joint_velocity) if joints is None or n in joints]
        if not speeds or max(speeds) < SETTLED_SPEED:
            return
        await ctx.sleep(0.1)


async def plan_approve_commit(ctx: TaskContext, plan: str, make: Callable[[], Awaitable[object]], *,
                              by: str, approval: str = "") -> None:
    """Plans (``make()``, which stores ``plan``), asks for its approval and
    commits it; when the robot moved since it was made (a closing grasp or a
    sprung handle settling the wrist while the operator looked), waits for
    the plan's joints to come still, makes it once more from there and asks
    again."""
    for attempt in (1, 2):
        if attempt == 2:
            made = ctx.store.plan(plan).trajectory
            await settled(ctx, set(made.joint_name) if made is not None else None)
        await make()
        await execute(ApprovePlan(name=approval or f"approve {plan} plan", plan=plan), ctx)
        try:
            ctx.app.plans.commit(ctx.store.plan(plan), by=by)
            return
        except PlanStartMoved as moved:
            if attempt == 2:
                raise TaskFailed(str(moved)) from None
            ctx.log(f"{moved}: planning it again from here")
        except REFUSALS as refused:
            raise TaskFailed(str(refused)) from None


@dataclass(kw_only=True)
class PlanApproveCommit(Task):
    """Its ``planner`` task, the approval and the commit of that plan, made
    again from where the robot is (and approved again) when it moved while
    the operator looked (plan_approve_commit)."""

    plans_motion = True
    asks_operator = True
    approves_plan = True
    commits_plan = True
    commits_motion = True

    planner: Task | None = None

    def default_name(self) -> str:
        return f"{self.planner.name if self.planner else 'plan'}, approved"

    async def run(self, ctx: TaskContext) -> None:
        if self.planner is None or not self.planner.plans_motion:
            raise TaskFailed(f"{self.name}: give the planning task to approve")
        key = self.planner.value(ctx, "plan")
        await plan_approve_commit(ctx, key, lambda: execute(self.planner, ctx), by=f"task {self.name}")


def approve_and_execute(plan: str, timeout: float = 60.0, short_ok: bool = False) -> list[Task]:
    """The steps after planning ``plan``: the operator approves, it is
    committed, the robot executes it (see WaitForExecution for short_ok)."""
    return [ApprovePlan(plan=plan), CommitPlan(plan=plan),
            WaitForExecution(plan=plan, timeout=timeout, short_ok=short_ok)]


def planned_and_executed(planner: Task, timeout: float = 60.0, short_ok: bool = False) -> list[Task]:
    """``planner``, approved, committed (made again if the robot moved while
    it was approved) and executed."""
    return [PlanApproveCommit(planner=planner),
            WaitForExecution(plan=planner.plan, timeout=timeout, short_ok=short_ok)]


__all__ = ["ApprovePlan", "CommitPlan", "PlanApproveCommit", "WaitForExecution", "approve_and_execute", "check_ended",
           "plan_approve_commit", "planned_and_executed"]
