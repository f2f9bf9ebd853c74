"""Robot tasks: direct commands that need no plan (the gripper, a stop)."""

from __future__ import annotations

from dataclasses import dataclass

from drake_director.core.robot_link import StopUnconfirmed
from drake_director.core.task_context import TaskContext
from drake_director.core.tasks import Task, TaskFailed, choice, number
from drake_director.tasks.common import SIDES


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
        ctx.store.turn_rests.clear()  # a new hold (or none): what the hand turns next rests where it is
        if self.value(ctx, "action") == "open":  # what the hand held it holds no more
            side = self.value(ctx, "side")
            for name in [name for name, (hand, _) in ctx.store.held.items() if hand == side]:
                del ctx.store.held[name]
        await ctx.sleep(float(self.value(ctx, "settle")))


@dataclass(kw_only=True)
class StopRobot(Task):
    """Halts the running plan; the robot holds its posture and balances.
    Done once the robot's plan status confirms the stop (the stop repeats
    until then); fails, saying so, if it never does."""

    reason: str = "operator stop"

    def default_name(self) -> str:
        return "stop the robot"

    async def run(self, ctx: TaskContext) -> None:
        link = ctx.app.robot_link
        confirmed = link.stop(self.value(ctx, "reason"))
        try:
            await ctx.result(confirmed, link.stop_timeout + 1.0, what="confirmation of the stop")
        except StopUnconfirmed as e:
            raise TaskFailed(str(e)) from None


__all__ = ["Gripper", "StopRobot"]
