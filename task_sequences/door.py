"""Open the door: fit it, walk to it, refit, press the handle, open it ajar, let go, stand.

The paper's door task (section 5), its first half: from the robot standing
a metre or two before a latched door, fit the door from one click, walk to
the stance before its handle for the chosen hand, refit from there, reach
for the handle in the arm posture from which its press is feasible, grasp
it, press it down past the latch's unlatch angle (a turn about the handle's
axis), and with it held down swing the door ajar (a turn of the hand about
the hinge's line). If the door does not move, it is still latched: the
queue pauses to say so. Every motion is planned, shown and approved.
Pushing it wide with the second hand and the walk through the frame are
still to come.
"""

from typing import TYPE_CHECKING

from drake_director.core.task_sequence import Macro, TaskSequence
from drake_director.core.tasks import Param, TaskGroup
from drake_director.tasks import (FinishTurn, FitAffordance, FollowTurn, Gripper, PlanApproveCommit, PlanReach,
                                  PlanTurn, StopRobot, UserPrompt, add_stage_params, approve_and_execute,
                                  fit_walk_refit, let_go, planned_and_executed, stand)

if TYPE_CHECKING:
    from drake_director.app.headless_run import RunSupport

CLICK_HINT = ("Click on the door in the camera view (on its face, away from the handle), then press 'Clicks to "
              "tasks' and accept.")
NOT_UNLATCHED = ("the door did not open: it is still latched (the handle short of its unlatch angle, or the "
                 "grasp slipped off it). Open the hand, run 'press the handle' again with a larger handle_turn, "
                 "then continue")


def _fit(name: str, sweep_after) -> list:
    return [
        FitAffordance(name=name, fitter="door", affordance="door", ask=CLICK_HINT, sweep_after=sweep_after),
        UserPrompt(name=f"approve {name}",
                   message="Is the door fit on the door, its handle on the handle? Nudge it (Alt+arrows) if not, "
                           "then accept."),
    ]


def make_sequence() -> TaskSequence:
    hand = Param("hand")
    tasks = TaskGroup("door", [
        *fit_walk_refit("door", _fit),
        TaskGroup("press the handle", [
            PlanReach(side=hand, affordance="door", frame="grasp", standoff=Param("standoff"),
                      turn_angle=Param("handle_turn"), axis_frame="handle_axis", plan="reach"),
            *approve_and_execute("reach"),
            PlanReach(name="plan approach", side=hand, affordance="door", frame="grasp", back="fixed",
                      plan="approach"),
            *approve_and_execute("approach"),
            UserPrompt(name="confirm grasp", message="The hand is on the handle. Close the gripper?"),
            Gripper(side=hand, action="close", settle=1.0),
            PlanApproveCommit(planner=PlanTurn(name="plan the press", side=hand, affordance="door",
                                               axis_frame="handle_axis", angle=Param("handle_turn"), plan="press")),
            # The handle's spring resists: the press is finished against what the hand measured,
            # to within 8 degrees (60 by default: well past the latch's 45 either way).
            FinishTurn(name="finish the press", side=hand, affordance="door", axis_frame="handle_axis",
                       angle=Param("handle_turn"), plan="press", tolerance=8.0),
        ]),
        TaskGroup("open it ajar", [
            # The hand, the handle held down, carried about the hinge's line: the door swings with it.
            PlanApproveCommit(planner=PlanTurn(name="plan the swing", side=hand, affordance="door",
                                               axis_frame="hinge_axis", angle=Param("ajar"), plan="swing")),
            FinishTurn(name="finish the swing", side=hand, affordance="door", axis_frame="hinge_axis",
                       angle=Param("ajar"), plan="swing", tolerance=5.0, attempts=1, short=NOT_UNLATCHED),
        ]),
        TaskGroup("let go", [
            # The fitted door swung as the hand measured; the handle let up about its axis where it now is
            # (the door past the latch's throw), so that it does not spring up into the opening hand.
            FollowTurn(affordance="door", axis_frame="hinge_axis"),
            *planned_and_executed(PlanTurn(name="plan letting the handle up", side=hand, affordance="door",
                                           axis_frame="handle_axis", angle=Param("handle_up"), plan="handle_up"),
                                  short_ok=True),
            *let_go("The door is ajar. Open the gripper?"),
        ]),
        stand(),
    ])
    sequence = TaskSequence("door", tasks, description=__doc__.splitlines()[0])
    params = sequence.params
    add_stage_params(params, hand_doc="the hand that presses the handle", what="handle")
    params.add("handle_turn", 60.0, minimum=10.0, maximum=68.0, step=5.0, decimals=0, unit="deg",
               doc="how far to press the handle down, to within 8 degrees (the latch lets go past 45)")
    params.add("ajar", 20.0, minimum=5.0, maximum=40.0, step=5.0, decimals=0, unit="deg",
               doc="how far to swing the door open with the handle held down")
    params.add("handle_up", -45.0, minimum=-68.0, maximum=0.0, step=5.0, decimals=0, unit="deg",
               doc="the handle let up this far before the hand lets go (the rest its spring takes)")
    sequence.macros += [
        Macro("stop", [StopRobot()], shortcut="Esc", doc="halt the running plan"),
        Macro("refit", [FitAffordance(fitter="door", affordance="door", ask=CLICK_HINT, autonomous=True)],
              doc="fit the door again from the latest sweep"),
        Macro("open hand", [Gripper(side=hand, action="open", autonomous=True)]),
    ]
    return sequence


def make_run_support() -> "RunSupport":
    """What a headless run of this sequence needs of the simulated world: the
    operator model's click on the door and the gauges it is scored by
    (drake_director/experiments/door_support.py)."""
    from drake_director.experiments.door_support import door_run_support

    return door_run_support()
