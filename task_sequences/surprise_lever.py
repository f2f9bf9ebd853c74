"""Pull the lever: fit it, walk to it, refit, grasp it, pull it down, let it up, stand.

The DRC Finals' day-1 surprise task: a lever on a wall panel, pulled down
past 45 degrees against its return spring. From the robot standing a couple
of metres from the wall, fit the lever from one click near its pivot, walk
to its stance for the chosen hand, refit from there, reach for the grasp
near the arm's end in the posture from which the whole pull is feasible,
close the hand on it and pull it down (the hand carried about the pivot's
axis, as a valve is turned). The hand measures how far it went; a pull that
stays short (the grip slipped off the arm) pauses the queue to say so. Then
the lever is let up under control, so its spring does not snap it up into
the opening hand, the hand lets go and backs out, and the arms go to the
stand posture. Every motion is planned, shown and approved; ``hand``
switches every one-handed step.
"""

from typing import TYPE_CHECKING

from drake_director.core.task_sequence import TaskSequence
from drake_director.core.tasks import Param, TaskGroup
from drake_director.tasks import (FinishTurn, FitAffordance, Gripper, PlanApproveCommit, PlanReach, PlanTurn,
                                  UserPrompt, add_stage_params, approve_and_execute, fit_walk_refit,
                                  let_go, stage_macros, planned_and_executed, stand)

if TYPE_CHECKING:
    from drake_director.app.headless_run import RunSupport

CLICK_HINT = ("Click on the lever near its pivot (the end it turns about) in the camera view, then press 'Clicks "
              "to tasks' and accept.")
NOT_PULLED = ("the hand did not pull the lever as far as planned (its spring held the arm back, or the grasp "
              "slipped along it). Continue to pull again, to 'pull' from the lever's rest; if the grasp slipped, "
              "open the hand and run 'grasp the lever' from its start")


def _fit(name: str, sweep_after) -> list:
    return [
        FitAffordance(name=name, fitter="lever", affordance="lever", ask=CLICK_HINT, sweep_after=sweep_after),
        UserPrompt(name=f"approve {name}",
                   message="Is the lever fit on the lever, its pivot on the pivot? Nudge it (Alt+arrows) if not, "
                           "then accept."),
    ]


def make_sequence() -> TaskSequence:
    hand = Param("hand")
    tasks = TaskGroup("surprise_lever", [
        *fit_walk_refit("lever", _fit),
        TaskGroup("grasp the lever", [
            PlanReach(side=hand, affordance="lever", frame="grasp", standoff=Param("standoff"),
                      turn_angle=Param("pull"), axis_frame="handle_axis", plan="reach"),
            *approve_and_execute("reach"),
            PlanReach(name="plan approach", side=hand, affordance="lever", frame="grasp", back="fixed",
                      plan="approach"),
            *approve_and_execute("approach"),
            UserPrompt(name="confirm grasp", message="The hand is on the lever. Close the gripper?"),
            Gripper(side=hand, action="close", settle=1.0),
        ]),
        TaskGroup("pull it down", [
            PlanApproveCommit(planner=PlanTurn(name="plan the pull", side=hand, affordance="lever",
                                               axis_frame="handle_axis", angle=Param("pull"),
                                               from_rest=True, plan="pull")),
            # The spring resists more the further it goes: the pull is finished against what the hand
            # measured, to within 5 degrees (60 by default: past the 45 that counts either way).
            FinishTurn(name="finish the pull", side=hand, affordance="lever", axis_frame="handle_axis",
                       angle=Param("pull"), plan="pull", tolerance=5.0, attempts=2, short=NOT_PULLED,
                       retry_from="plan the pull, approved"),
        ]),
        TaskGroup("let it up", [
            # Back up under control, the rest of the way its spring takes once the hand opens.
            *planned_and_executed(PlanTurn(name="plan letting the lever up", side=hand, affordance="lever",
                                           axis_frame="handle_axis", angle=Param("let_up"), plan="let up"),
                                  short_ok=True),
            *let_go("The lever is pulled. Open the gripper?"),
        ]),
        stand(),
    ])
    sequence = TaskSequence("surprise_lever", tasks, description=__doc__.splitlines()[0])
    params = sequence.params
    add_stage_params(params, hand_doc="the hand that pulls the lever", what="lever")
    params.add("pull", 60.0, minimum=10.0, maximum=90.0, step=5.0, decimals=0, unit="deg",
               doc="how far to pull the lever down, to within 5 degrees (the task counts past 45)")
    params.add("let_up", -50.0, minimum=-90.0, maximum=0.0, step=5.0, decimals=0, unit="deg",
               doc="the lever let back up this far before the hand lets go (the rest its spring takes)")
    sequence.macros += [
        *stage_macros(FitAffordance(fitter="lever", affordance="lever", ask=CLICK_HINT, autonomous=True), "lever"),
    ]
    return sequence


def make_run_support() -> "RunSupport":
    """What a headless run of this sequence needs of the simulated world: the
    operator model's click on the lever and the gauge it is scored by
    (drake_director/experiments/lever_support.py)."""
    from drake_director.experiments.lever_support import lever_run_support

    return lever_run_support()
