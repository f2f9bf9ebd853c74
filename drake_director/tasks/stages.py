"""Stages the manipulation task sequences share (the valve's, the door's):
fit the object from afar, walk to it and refit; let go and back out; stand;
and the parameters those stages read."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from drake_director.core.properties import PropertySet
from drake_director.core.task_sequence import Macro
from drake_director.core.tasks import Param, Task, TaskGroup, Template
from drake_director.tasks.execution import CommitPlan, WaitForExecution, approve_and_execute
from drake_director.tasks.flow import UserPrompt
from drake_director.tasks.planning import PlanFootsteps, PlanLookAt, PlanPosture, PlanRetract
from drake_director.tasks.robot import Gripper, StopRobot


def fit_walk_refit(affordance: str, fit: Callable[[str, Any], list]) -> list[TaskGroup]:
    """Fit the object from afar, walk to its ``stance_<hand>`` frame, point
    the head at it and refit from there after a fresh sweep (``sweep_wait``).
    ``fit(name, sweep_after)`` gives a fit's tasks (the fit and its approval)."""
    return [
        TaskGroup("fit from afar", fit(f"fit {affordance}", -1.0)),
        TaskGroup(f"walk to the {affordance}", [
            PlanFootsteps(affordance=affordance, frame=Template("stance_{hand}"), plan="walk"),
            *approve_and_execute("walk", timeout=120.0),
        ]),
        TaskGroup("refit from the stance", [
            PlanLookAt(affordance=affordance, plan="look"),
            CommitPlan(plan="look", autonomous=True),  # the head only: the operator's view, not the robot's pose
            WaitForExecution(plan="look", timeout=30.0),
            *fit(f"refit {affordance}", Param("sweep_wait")),
        ]),
    ]


def let_go(message: str) -> list[Task]:
    """The operator confirms, the hand (``hand``) opens and backs out ``retreat`` (approved)."""
    return [
        UserPrompt(name="confirm release", message=message),
        Gripper(side=Param("hand"), action="open", settle=1.0),
        PlanRetract(side=Param("hand"), distance=Param("retreat"), plan="retract"),
        *approve_and_execute("retract"),
    ]


def stand() -> TaskGroup:
    """The arms to ``stand_posture`` (approved)."""
    return TaskGroup("stand", [
        PlanPosture(posture=Param("stand_posture"), plan="stand"),
        *approve_and_execute("stand"),
    ])


def add_stage_params(params: PropertySet, *, hand_doc: str, what: str) -> None:
    """The parameters the shared stages read: ``hand``, ``standoff``,
    ``retreat``, ``sweep_wait``, ``stand_posture`` (``what``: the object, for the docs)."""
    params.add("hand", "left", choices=("left", "right"), doc=hand_doc)
    params.add("standoff", 0.12, minimum=0.05, maximum=0.3, step=0.01, decimals=2, unit="m",
               doc=f"pregrasp distance from the {what}, along the approach")
    params.add("retreat", 0.12, minimum=0.05, maximum=0.4, step=0.01, decimals=2, unit="m",
               doc=f"how far the hand backs out of the {what} before the arms go to the stand posture")
    params.add("sweep_wait", 6.0, minimum=0.0, maximum=30.0, step=0.5, decimals=1, unit="s",
               doc="the refit waits for a LIDAR sweep ending this long after the head moved (one sweep)")
    params.add("stand_posture", "hands_ready", doc="the posture to end in")


def stage_macros(refit: Task, what: str) -> list[Macro]:
    """The buttons every manipulation sequence has: stop (Esc), refit
    ``what`` (``refit``, an autonomous fit: the operator's button press is
    the decision), open the hand."""
    return [
        Macro("stop", [StopRobot()], shortcut="Esc", doc="halt the running plan"),
        Macro(f"refit{'' if what in ('', refit.affordance) else ' ' + what}", [refit],
              doc=f"fit the {what or refit.affordance} again from the latest sweep"),
        Macro("open hand", [Gripper(side=Param("hand"), action="open", autonomous=True)]),
    ]


__all__ = ["add_stage_params", "fit_walk_refit", "let_go", "stage_macros", "stand"]
