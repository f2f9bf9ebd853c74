"""Through the door: fit it, walk to it, unlatch it, push it open, walk through.

The paper's door task (section 5): from the robot standing a metre or two
before a latched door, fit the door from one click, walk to the stance
before its handle for the chosen hand, refit from there and fit the frame
around it (the opening's width, measured); reach for the handle in the arm
posture from which its press is feasible, grasp it, press it down past the
latch's unlatch angle (a turn about the handle's axis), and with it held
down swing the door ajar (a turn of the hand about the hinge's line). If
the door does not move, it is still latched: the queue pauses to say so.
Let the handle up and go; the second hand pushes the door wide (its arm
held compliant along the push, at most ``push_force``); with the arms in,
fit how far the door stands open, and walk through on the path the planner
chooses to keep the shoulders and arms ``clearance`` from the frame and
the door. Every motion is planned, shown and approved; ``hand`` switches
every one-handed step (the push is the other hand's, or the same hand's
when the other's shoulder stands beside the door: ``push_hand``), and the
push can be skipped when the door is open already.
"""

from typing import TYPE_CHECKING

from drake_director.core.task_sequence import TaskSequence
from drake_director.core.tasks import Param, TaskGroup
from drake_director.tasks import (PUSH_HANDS, ChoosePushHand, FinishTurn, FitAffordance, FollowTurn, Gripper,
                                  PlanApproveCommit, PlanFootsteps, PlanPassage, PlanPosture, PlanPush, PlanReach,
                                  PlanTurn, UserPrompt, add_stage_params, approve_and_execute, fit_walk_refit, let_go,
                                  planned_and_executed, stage_macros, stand)

if TYPE_CHECKING:
    from drake_director.app.headless_run import RunSupport

CLICK_HINT = ("Click on the door in the camera view (on its face, away from the handle), then press 'Clicks to "
              "tasks' and accept.")
SWING_HINT = ("Is the door fit on the open door (its leaf where the camera and the points show it)? Nudge it "
              "about its hinge if not, then accept.")
NOT_UNLATCHED = ("the door did not open: it is still latched (the handle short of its unlatch angle). Raise "
                 "handle_turn (the latch lets go past 45 degrees) and continue: the press is planned again, to "
                 "handle_turn from the handle's rest, and then the swing. If the grasp slipped off the handle "
                 "instead, open the hand and run 'press the handle' from its start")


PRESS = "plan the press, approved"
"""The step a resume after a failed unlatch goes back to."""


def _fit(name: str, sweep_after) -> list:
    return [
        FitAffordance(name=name, fitter="door", affordance="door", ask=CLICK_HINT, sweep_after=sweep_after),
        UserPrompt(name=f"approve {name}",
                   message="Is the door fit on the door, its handle on the handle? Nudge it (Alt+arrows) if not, "
                           "then accept."),
    ]


def make_sequence() -> TaskSequence:
    hand, pusher = Param("hand"), Param("push_side")
    tasks = TaskGroup("door", [
        *fit_walk_refit("door", _fit),
        TaskGroup("fit the frame", [
            # From the same sweep, the door still shut: the wall's face and the opening around the door.
            FitAffordance(name="fit the doorway", fitter="doorway", affordance="doorway", hints={"door": "door"}),
            UserPrompt(name="approve the doorway",
                       message="Is the doorway fit on the frame around the door? Nudge it if not, then accept."),
        ]),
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
                                               axis_frame="handle_axis", angle=Param("handle_turn"),
                                               from_rest=True, plan="press")),
            # The handle's spring resists: the press is finished against what the hand measured,
            # to within 8 degrees (60 by default: well past the latch's 45 either way).
            FinishTurn(name="finish the press", side=hand, affordance="door", axis_frame="handle_axis",
                       angle=Param("handle_turn"), plan="press", tolerance=8.0),
        ]),
        TaskGroup("open it ajar", [
            # The hand, the handle held down, carried about the hinge's line: the door swings with it.
            # With at most swing_force along it: a door still latched holds the hand back instead of
            # the robot being pushed over by its own stiff arm (measured: it fell).
            PlanApproveCommit(planner=PlanTurn(name="plan the swing", side=hand, affordance="door",
                                               axis_frame="hinge_axis", angle=Param("ajar"),
                                               force=Param("swing_force"), plan="swing")),
            FinishTurn(name="finish the swing", side=hand, affordance="door", axis_frame="hinge_axis",
                       angle=Param("ajar"), plan="swing", tolerance=5.0, attempts=1, short=NOT_UNLATCHED,
                       force=Param("swing_force"), retry_from=PRESS),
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
        TaskGroup("push it open", [
            # The other hand, or the handle's hand again when the other's shoulder stands beside the door
            # (push_hand "auto": the right hand on a handle left of the middle; ChoosePushHand).
            ChoosePushHand(affordance="door"),
            # The pushing hand's palm on the door's face, then a push along its approach (into the door)
            # with the arm held compliant along it: the door swings on by itself once it is moving.
            # The arm alone (the back held): leaning and turning the torso toward the push put the CoM at
            # the heels and the robot fell back once the plan let go of the base (measured).
            PlanReach(name="plan reach to the push", side=pusher, affordance="door", frame="push_approach",
                      standoff=Param("standoff"), back="fixed", plan="reach to push"),
            *approve_and_execute("reach to push"),
            *planned_and_executed(PlanPush(side=pusher, affordance="door", frame="push_approach",
                                           distance=Param("push_distance"), force=Param("push_force"),
                                           speed=Param("push_speed"), plan="push")),
            # Back out of the doorway the way it went in, to where the push started (the fitted door is
            # still the ajar one): an arm left reaching through the doorway caught the open door as it
            # came down for the walk, and the robot fell (measured).
            # Planned again if the arm settled while the operator looked (it is compliant after a push).
            *planned_and_executed(PlanReach(name="plan the hand back", side=pusher, affordance="door",
                                            frame="push_approach", back="fixed", plan="back off")),
        ]),
        TaskGroup("walk through", [
            # Back from the wall first: the arms coming down from the door swing the hands forward
            # (the elbows straighten) and, 0.54 m from the wall, into it (measured).
            PlanFootsteps(name="plan the step back", affordance="doorway", frame="before", plan="step back"),
            *approve_and_execute("step back", timeout=120.0),
            # By way of the hands before the chest: an arm straight from where the push left it, reaching
            # across to the door's middle, to hanging swung its hand down into the thigh (measured: the
            # right hand, after a push with the handle's hand).
            PlanPosture(name="plan the hands in", posture="hands_ready", plan="hands in"),
            *approve_and_execute("hands in"),
            PlanPosture(name="plan the arms in", posture=Param("pass_posture"), plan="arms in"),
            *approve_and_execute("arms in"),
            FitAffordance(name="fit the door's swing", fitter="door_swing", affordance="door",
                          hints={"door": "door", "doorway": "doorway"}, sweep_after=Param("sweep_wait")),
            UserPrompt(name="approve the swing", message=SWING_HINT),
            PlanPassage(doorway="doorway", door="door", clearance=Param("clearance"), plan="walk through"),
            *approve_and_execute("walk through", timeout=240.0),
        ]),
        stand(),
    ])
    sequence = TaskSequence("door", tasks, description=__doc__.splitlines()[0])
    params = sequence.params
    add_stage_params(params, hand_doc="the hand that presses the handle", what="handle")
    params.add("handle_turn", 60.0, minimum=10.0, maximum=68.0, step=5.0, decimals=0, unit="deg",
               doc="how far to press the handle down, to within 8 degrees (the latch lets go past 45)")
    params.add("ajar", 8.0, minimum=5.0, maximum=40.0, step=1.0, decimals=0, unit="deg",
               doc="how far to swing the door open with the handle held down (past the latch's 1.5-degree "
                   "throw; much past 8 the hand's back swings into the jamb beside the handle)")
    params.add("swing_force", 40.0, minimum=5.0, maximum=150.0, step=5.0, decimals=0, unit="N",
               doc="the most the hand pushes with as it swings the door (a latched door holds it back)")
    params.add("handle_up", -45.0, minimum=-68.0, maximum=0.0, step=5.0, decimals=0, unit="deg",
               doc="the handle let up this far before the hand lets go (the rest its spring takes)")
    params.add("push_hand", "auto", choices=PUSH_HANDS,
               doc="the hand that pushes the door wide: the other hand, the handle's hand again, or auto: the "
                   "other when it is on the hinge's side, else the handle's (the other shoulder beside the door)")
    params.add("push_side", "right", choices=("left", "right"), read_only=True,
               doc="the hand that pushes, as chosen from push_hand when the push begins")
    params.add("push_distance", 0.36, minimum=0.1, maximum=0.6, step=0.02, decimals=2, unit="m",
               doc="how far the pushing hand pushes, from PUSH_APPROACH off the door's face")
    params.add("push_force", 40.0, minimum=5.0, maximum=150.0, step=5.0, decimals=0, unit="N",
               doc="the most the push presses with (the arm gives along the push beyond it)")
    params.add("push_speed", 0.45, minimum=0.05, maximum=0.8, step=0.05, decimals=2, unit="m/s",
               doc="the push's hand speed: fast enough that the door swings on to its stop")
    params.add("pass_posture", "arms_down", doc="the posture the robot walks through in (narrow turned sideways)")
    params.add("clearance", 0.05, minimum=0.02, maximum=0.2, step=0.01, decimals=2, unit="m",
               doc="the least distance the walk keeps between the robot and the frame and door")
    sequence.macros += [
        *stage_macros(FitAffordance(fitter="door", affordance="door", ask=CLICK_HINT, autonomous=True), "door"),
    ]
    return sequence


def make_run_support() -> "RunSupport":
    """What a headless run of this sequence needs of the simulated world: the
    operator model's click on the door and the gauges it is scored by
    (drake_director/experiments/door_support.py)."""
    from drake_director.experiments.door_support import door_run_support

    return door_run_support()
