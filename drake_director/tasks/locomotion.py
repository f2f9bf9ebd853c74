"""Walking across fitted support surfaces, a few steps per plan (the
paper's terrain, stairs and egress tasks).

Each round fits the surfaces from a fresh sweep (from where the robot now
stands), asks the operator to approve or nudge them, plans the next steps
onto them toward the course's goal, asks for the plan's approval, commits
it and waits for the robot; it ends when a plan reached the goal. A failed
round (a fit, a rejected plan, a foot that landed off its foothold) pauses
the queue with the reason; continuing re-runs the task, which refits and
plans from where the robot stands: the recovery step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
import numpy as np

from drake_director.core.affordances import Affordance
from drake_director.core.object_model import ObjectModelError
from drake_director.core.task_context import TaskContext
from drake_director.core.task_sequence import Macro, TaskSequence
from drake_director.core.tasks import Param, Task, TaskFailed, TaskGroup, choice, execute, number
from drake_director.planning.surface_footsteps import SupportTop, box_top
from drake_director.tasks.common import planned, robot_state
from drake_director.tasks.execution import ApprovePlan, CommitPlan, WaitForExecution, approve_and_execute
from drake_director.tasks.perception import FitAffordance
from drake_director.tasks.planning import PlanPosture
from drake_director.tasks.robot import StopRobot

GOALS = ("past", "highest", "off")
"""Where a crossing ends: ``past`` the farthest fitted surface (a terrain
field: on the ground beyond it), on the ``highest`` one (a stair landing),
``off`` the fitted platform the robot stands on (a vehicle's running board)."""

SURFACES_PROMPT = ("Are the fitted support surfaces on the {what}? Nudge any that is off (Alt+arrows, about a "
                   "centimetre at a time), then accept; reject to fit again.")


@dataclass(kw_only=True)
class CrossSurfaces(Task):
    """Rounds of fit, approve, plan (at most ``max_steps``), approve, walk,
    until a plan reaches the goal (see the module's docstring)."""

    plans_motion = True
    asks_operator = True
    approves_plan = True  # each round's plan is approved before it is committed
    commits_plan = True
    commits_motion = True

    surfaces: str = "surface"
    """The fitted surfaces' affordance name: ``surface``, ``surface 2``, ..."""
    fitter: str = choice("support_surfaces", ("support_surfaces", "platform"))
    goal: str = choice("past", GOALS)
    what: str = "blocks"
    """What the surfaces are, for the operator's prompt."""
    beyond: float = number(0.5, minimum=0.2, maximum=2.0, unit="m",
                           doc="past: how far beyond the farthest surface; off: beyond the platform's edge")
    max_steps: int = 10
    cell: float = number(0.0, minimum=0.0, maximum=2.0, unit="m", doc="the blocks' cell (0: each top as fitted): "
                         "the fit cuts a top a few cells long (abutting blocks tilted alike) into its blocks, each "
                         "with its own plane, so that no foot stands across a seam")
    rounds: int = 6
    region: str = ""
    """An optional search box for the fit: 'x0 y0 z0 x1 y1 z1' (world, m)."""
    refit_each_round: bool = True
    sweep_after: float = number(1.0, minimum=-1.0, unit="s", doc="the fit waits for a sweep ending this long after "
                                "the round starts (-1: the latest)")
    plan: str = "walk"
    timeout: float = number(120.0, minimum=1.0, unit="s", doc="longest wait for each plan's execution")

    def default_name(self) -> str:
        return f"cross the {self.what}"

    async def run(self, ctx: TaskContext) -> None:
        heading = None
        rounds = int(self.value(ctx, "rounds"))
        for k in range(1, rounds + 1):
            if k == 1 or bool(self.value(ctx, "refit_each_round")):
                await self._fit(ctx, k)
            state = robot_state(ctx)
            tops, ground_z = self._tops(ctx)
            if heading is None:
                heading = self._heading(ctx, state, tops)
            goal_xy, goal_yaw = self._goal(ctx, tops, heading)
            key = self.value(ctx, "plan")
            future = ctx.app.planner.surface_footsteps(state, tops, goal_xy, goal_yaw, ground_z=ground_z,
                                                       max_steps=int(self.value(ctx, "max_steps")))
            plan = await planned(ctx, key, future, state, f"{self.name}, plan {k}", 30.0)
            await execute(ApprovePlan(name=f"approve plan {k}", plan=key), ctx)
            await execute(CommitPlan(name=f"commit plan {k}", plan=key), ctx)
            await execute(WaitForExecution(name=f"walk plan {k}", plan=key, timeout=float(self.value(ctx, "timeout"))),
                          ctx)
            if plan.steps_remaining == 0:
                ctx.log(f"{self.name}: at the goal after {k} plan{'s' if k > 1 else ''}")
                return
            ctx.log(f"{self.name}: {plan.steps_remaining} steps to go after plan {k}")
        raise TaskFailed(f"{self.name}: not at the goal after {rounds} plans; check the fitted surfaces toward the "
                         "goal, then continue (it refits and plans on from here)")

    # --- the rounds' parts ---------------------------------------------------------
    async def _fit(self, ctx: TaskContext, k: int) -> None:
        fitter, name = self.value(ctx, "fitter"), self.value(ctx, "surfaces")
        hints = {}
        region = str(self.value(ctx, "region")).split()
        if region:
            if len(region) != 6:
                raise TaskFailed(f"{self.name}: the search box is 'x0 y0 z0 x1 y1 z1' (6 numbers), got "
                                 f"'{self.value(ctx, 'region')}'")
            values = [float(v) for v in region]
            hints["region"] = [values[:3], values[3:]]
        cell = float(self.value(ctx, "cell"))
        if cell > 0.0:
            hints["cell"] = cell
        await execute(FitAffordance(name=f"fit {self.value(ctx, 'what')} ({k})", fitter=fitter, affordance=name,
                                    hints=hints, sweep_after=float(self.value(ctx, "sweep_after"))), ctx)
        answer = await ctx.prompt(SURFACES_PROMPT.format(what=self.value(ctx, "what")))
        if answer != "accept":
            raise TaskFailed(f"{self.name}: the fitted surfaces were rejected; continue to fit them again")

    def _fitted(self, ctx: TaskContext) -> list[Affordance]:
        name = self.value(ctx, "surfaces")
        found, k = [], 1
        while True:
            try:
                found.append(ctx.app.affordances.get(name if k == 1 else f"{name} {k}"))
            except ObjectModelError:
                break
            k += 1
        if not found:
            raise TaskFailed(f"{self.name}: no fitted surfaces named '{name}'; fit them first")
        return found

    def _tops(self, ctx: TaskContext) -> tuple[list[SupportTop], float]:
        """The fitted tops and the ground's height (the fits' boxes reach down to it)."""
        tops, bottoms = [], []
        for affordance in self._fitted(ctx):
            if affordance.type_name not in ("box", "platform"):
                raise TaskFailed(f"{self.name}: '{affordance.name}' is a {affordance.type_name}; walking needs boxes "
                                 "or a platform to step on")
            X_BG, _ = affordance.geometries()[0]  # the box itself (a platform's hangs from its edge)
            X, size = affordance.pose() @ X_BG, np.asarray(affordance.dim("size"), dtype=float)
            top = box_top(X, size)
            tops.append(top)
            height = float(size[int(np.argmax(np.abs(X.rotation().matrix()[2])))])
            bottoms.append(float(top.X_WT.translation()[2]) - height)
        return tops, float(np.median(bottoms))

    def _heading(self, ctx: TaskContext, state, tops: list[SupportTop]) -> np.ndarray:
        """The crossing's direction, kept for all its rounds: toward the
        surfaces' middle (past, highest), or out over the platform's edge (off)."""
        if self.value(ctx, "goal") == "off":
            x = self._platform(ctx).frame_pose("edge").rotation().col(0)
            d = -np.array([x[0], x[1]])
        else:
            ik = ctx.app.kinematics
            here = ik.stance_frame(ik.q_from_state(state)).translation()[:2]
            d = np.mean([t.X_WT.translation()[:2] for t in tops], axis=0) - here
        norm = float(np.linalg.norm(d))
        if norm < 1e-6:
            raise TaskFailed(f"{self.name}: the robot stands in the middle of the surfaces; give the way across")
        return d / norm

    def _platform(self, ctx: TaskContext) -> Affordance:
        for affordance in self._fitted(ctx):
            if affordance.type_name == "platform":
                return affordance
        raise TaskFailed(f"{self.name}: stepping off needs a fitted platform (fitter 'platform')")

    def _goal(self, ctx: TaskContext, tops: list[SupportTop], heading: np.ndarray) -> tuple[np.ndarray, float]:
        yaw = math.atan2(heading[1], heading[0])
        beyond = float(self.value(ctx, "beyond"))
        goal = self.value(ctx, "goal")
        if goal == "off":
            edge = self._platform(ctx).frame_pose("edge").translation()[:2]
            return edge + beyond * heading, yaw
        centres = np.array([t.X_WT.translation()[:2] for t in tops])
        if goal == "highest":
            # Facing along the landing's side nearest the way up: square to
            # the risers below it, so neither toe nor shin meets one first.
            top = max(tops, key=lambda t: t.X_WT.translation()[2])
            R = top.X_WT.rotation().matrix()
            axes = [sign * R[:2, k] / np.linalg.norm(R[:2, k]) for k in (0, 1) for sign in (1.0, -1.0)]
            square = max(axes, key=lambda a: float(a @ heading))
            return np.asarray(top.X_WT.translation()[:2]), math.atan2(square[1], square[0])
        corners = np.vstack([t.corners()[:, :2] for t in tops])
        far = float(np.max(corners @ heading))
        lateral = np.array([-heading[1], heading[0]])
        middle = float(np.mean(centres @ lateral))
        return (far + beyond) * heading + middle * lateral, yaw


__all__ = ["CrossSurfaces", "GOALS"]


def crossing_sequence(name: str, description: str, *, what: str, goal: str, fitter: str = "support_surfaces",
                      refit_each_round: bool = True, beyond: float = 0.5, cell: float = 0.0,
                      posture: str = "arms_tucked") -> TaskSequence:
    """A locomotion task sequence (task_sequences/terrain.py, stairs.py,
    egress.py): the arms in (``posture``, a name in the robot's postures
    file: the stairs climb with the hands clear of each other), then the
    crossing; its parameters and macros."""
    tasks = TaskGroup(name, [
        TaskGroup("arms in", [
            PlanPosture(posture=Param("walk_posture"), plan="tuck"),
            *approve_and_execute("tuck"),
        ]),
        TaskGroup("cross", [
            CrossSurfaces(name=f"cross the {what}", what=what, goal=goal, fitter=fitter,
                          refit_each_round=refit_each_round, beyond=Param("beyond"), max_steps=Param("max_steps"),
                          region=Param("search_box"), sweep_after=Param("sweep_wait"), cell=Param("cell")),
        ]),
    ])
    sequence = TaskSequence(name, tasks, description=description)
    params = sequence.params
    params.add("max_steps", 10, minimum=2, maximum=20, doc="footsteps per plan (the paper walked 8 to 10)")
    params.add("beyond", beyond, minimum=0.2, maximum=2.0, step=0.05, decimals=2, unit="m",
               doc="past: how far beyond the farthest surface to stop; off: beyond the platform's edge")
    params.add("cell", cell, minimum=0.0, maximum=2.0, step=0.05, decimals=2, unit="m",
               doc="the blocks' cell: the fit cuts tops a few cells long into their blocks (0: as fitted)")
    params.add("search_box", "", doc="fit only inside 'x0 y0 z0 x1 y1 z1' (world, m); empty: the whole sweep")
    params.add("sweep_wait", 1.0, minimum=-1.0, maximum=30.0, step=0.5, decimals=1, unit="s",
               doc="each fit waits for a sweep ending this long after its round starts (-1: the latest)")
    params.add("walk_posture", posture, doc="the arms' posture while walking: clear of stairs and rails")
    sequence.macros += [
        Macro("stop", [StopRobot()], shortcut="Esc", doc="halt the running plan (a swinging foot goes down)"),
        Macro("refit", [FitAffordance(fitter=fitter, affordance="surface", autonomous=True)],
              doc=f"fit the {what} again from the latest sweep"),
    ]
    return sequence


__all__ += ["crossing_sequence"]
