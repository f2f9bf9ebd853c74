"""Move the plug: fit it and the empty socket, grasp it, pull it out, carry it over, push it in, let go, stand.

The DRC Finals' day-2 surprise task: a plug on a cable seated in one socket,
to be pulled out and pushed into a second socket 20 to 40 cm away. From the
robot standing a couple of metres from the wall, fit the plug from one click
on its grip and the empty socket from one click on it, walk to the plug's
and the socket's stances for the chosen hand (halfway: the hand works both
from there, so the plug is never carried on a walk) and refit it there. Reach for the grip and close the hand
on it; from then on the plug is where the hand holds it (HoldInHand), so the
motions that carry it aim the plug, not the hand. Pull it straight out along
its axis, the arm compliant along the pull; look at the second socket and
refit it; bring the plug onto the socket's axis a few centimetres
out of its mouth, coming in along the axis, and push it in with at most
``insert_force``, a guarded move (stopped when the plug is held back). The hand measures whether the plug
went in to the bottom; if not, the queue pauses to say so, and continuing
(after a nudge of the socket fit) brings it onto the axis and pushes again.
Then let go, back out and stand. Every motion is planned, shown and
approved; ``hand`` switches every one-handed step.
"""

from typing import TYPE_CHECKING

from drake_director.core.task_sequence import TaskSequence
from drake_director.core.tasks import Param, TaskGroup, Template
from drake_director.tasks import (CheckCarried, CommitPlan, Delay, FitAffordance, FollowHand, Gripper, HoldInHand,
                                  PlanFootsteps, PlanLookAt, PlanPush, PlanReach, UserPrompt,
                                  WaitForExecution, add_stage_params, approve_and_execute, let_go, stage_macros,
                                  planned_and_executed, stand)
from drake_director.tasks.execution import PlanApproveCommit

if TYPE_CHECKING:
    from drake_director.app.headless_run import RunSupport

PLUG_HINT = ("Click on the plug in the camera view (on its grip, standing out of its socket), then press 'Clicks "
             "to tasks' and accept.")
SOCKET_HINT = ("Click on the empty socket in the camera view (on its rim), then press 'Clicks to tasks' and "
               "accept.")
NOT_SEATED = ("the plug did not go in to the bottom of the socket (it met the socket's face or rim: the socket fit "
              "or the grasp is off the axis). Nudge the socket fit onto the socket and continue: the plug is "
              "brought onto its axis again and pushed in")
TO_SOCKET = "plan the plug to the socket, approved"
"""The step a resume after a failed insertion goes back to."""


def _fit_plug(name: str, sweep_after) -> list:
    return [
        FitAffordance(name=name, fitter="plug", affordance="plug", ask=PLUG_HINT, sweep_after=sweep_after),
        UserPrompt(name=f"approve {name}",
                   message="Is the plug fit on the plug in its socket? Nudge it (Alt+arrows) if not, then accept."),
    ]


def _fit_socket(name: str, sweep_after) -> list:
    return [
        FitAffordance(name=name, fitter="socket", affordance="socket", ask=SOCKET_HINT, sweep_after=sweep_after),
        UserPrompt(name=f"approve {name}",
                   message="Is the socket fit on the empty socket, its mouth on the mouth? Nudge it (Alt+arrows) "
                           "if not, then accept."),
    ]


def _look_at(affordance: str) -> list:
    return [PlanLookAt(affordance=affordance, plan="look"),
            CommitPlan(plan="look", autonomous=True),  # the head only: the operator's view, not the robot's pose
            WaitForExecution(plan="look", timeout=30.0)]


def make_sequence() -> TaskSequence:
    hand = Param("hand")
    tasks = TaskGroup("surprise_plug", [
        # From afar both sockets are in view; from the plug's stance the empty one is not.
        TaskGroup("fit from afar", [*_fit_plug("fit plug", -1.0), *_fit_socket("fit socket", -1.0)]),
        TaskGroup("walk to the sockets", [
            # Halfway between the plug's stance and the socket's: the hand works both from there, so the
            # plug is never carried on a walk. Turned toward the point between them, both are in the head
            # camera's view (facing the wall, the right hand's stance left the plug's grip outside it).
            PlanFootsteps(affordance="plug", frame=Template("stance_{hand}"), midway="socket", face_between=True,
                          plan="walk"),
            *approve_and_execute("walk", timeout=120.0),
        ]),
        TaskGroup("refit from the stance", [
            *_look_at("plug"),
            *_fit_plug("refit plug", Param("sweep_wait")),
        ]),
        TaskGroup("grasp the plug", [
            PlanReach(side=hand, affordance="plug", frame="grasp", standoff=Param("standoff"), plan="reach"),
            *approve_and_execute("reach"),
            UserPrompt(name="confirm grasp", message="The hand is on the plug's grip. Close the gripper?"),
            Gripper(side=hand, action="close", settle=1.0),
            HoldInHand(side=hand, affordance="plug", pivot="tip"),  # its tip held in the bore as the hand closes
        ]),
        TaskGroup("pull it out", [
            # Straight out along the prong, the arm compliant along the pull, the hand's orientation held
            # (left free, the wrist let the plug come out turned 29 degrees: measured).
            *planned_and_executed(PlanPush(name="plan the pull", side=hand, affordance="plug", frame="grasp",
                                           axis="-y", distance=Param("pull_distance"), force=Param("pull_force"),
                                           speed=0.1, hold_orientation=True, plan="pull")),
            FollowHand(affordance="plug"),
        ]),
        TaskGroup("refit the socket", [
            *_look_at("socket"),
            *_fit_socket("refit socket", Param("sweep_wait")),
        ]),
        TaskGroup("insert it", [
            # The plug onto the socket's axis insert_standoff out of its mouth, coming in along the axis.
            PlanApproveCommit(planner=PlanReach(name="plan the plug to the socket", side=hand, affordance="socket",
                                                frame="pre_insert", standoff=Param("insert_approach"),
                                                holding="plug", plan="to socket")),
            WaitForExecution(plan="to socket"),
            # The arm ends a reach within a few centimetres, sagging under its load, and its integral action
            # then takes it onto the plan's end: the insertion starts from where the hand is (measured: 1.7 cm
            # low, the plug met the socket's face).
            Delay(name="let the arm settle on the axis", seconds=Param("settle_time")),
            # It sags under the plug short of the axis (3.3 mm low after 6 s, measured): a second reach aims
            # past it by that much, measured from the joints.
            PlanApproveCommit(planner=PlanReach(name="plan the plug onto the axis again", side=hand,
                                                affordance="socket", frame="pre_insert", holding="plug",
                                                correct=True, plan="onto axis")),
            WaitForExecution(plan="onto axis"),
            Delay(name="let the arm settle again", seconds=Param("settle_time")),
            # In to the bottom and a little past, with at most insert_force: a guarded move, the arm stiff on
            # its plan and the plug's tip led in by the chamfer from a few millimetres off the axis (6.5 mm
            # low went in: measured); compliant, the arm sagged 9 mm under the plug and it met the rim.
            PlanApproveCommit(planner=PlanPush(name="plan the insertion", side=hand, affordance="socket",
                                               frame="mouth", axis="-x", distance=Param("insert_distance"),
                                               force=Param("insert_force"), speed=0.05, guard=0.015,
                                               plan="insert")),
            WaitForExecution(plan="insert", short_ok=True),
            FollowHand(affordance="plug"),
            CheckCarried(name="check the plug is in", affordance="plug", target="socket", frame="seated",
                         # At the bottom the bore holds the prong on its axis: across, the check sees only the
                         # fits' and the grasp's errors (9 mm with the plug seated to 0.3 mm: measured), so the
                         # depth decides; a plug on the face or the rim stops 5 cm short.
                         depth=0.006, offset=0.015, short=NOT_SEATED, retry_from=TO_SOCKET),
        ]),
        TaskGroup("release", let_go("The plug is in. Open the gripper?")),
        stand(),
    ])
    sequence = TaskSequence("surprise_plug", tasks, description=__doc__.splitlines()[0])
    params = sequence.params
    add_stage_params(params, hand_doc="the hand that moves the plug", what="plug's grip")
    params.add("pull_distance", 0.1, minimum=0.06, maximum=0.2, step=0.01, decimals=2, unit="m",
               doc="how far to pull the plug straight out (its prong is 5.4 cm long)")
    params.add("pull_force", 40.0, minimum=5.0, maximum=150.0, step=5.0, decimals=0, unit="N",
               doc="the most the pull pulls with")
    params.add("insert_approach", 0.08, minimum=0.0, maximum=0.2, step=0.01, decimals=2, unit="m",
               doc="the plug comes onto the socket's axis this far before the insertion's start, then in along it")
    params.add("insert_distance", 0.083, minimum=0.03, maximum=0.15, step=0.005, decimals=3, unit="m",
               doc="how far the insertion pushes (the socket's standoff and depth, and a little past the bottom)")
    params.add("settle_time", 2.0, minimum=0.0, maximum=10.0, step=0.5, decimals=1, unit="s",
               doc="how long the arm holds the plug before the socket before the insertion starts")
    params.add("insert_force", 40.0, minimum=5.0, maximum=150.0, step=5.0, decimals=0, unit="N",
               doc="the most the insertion pushes with")
    sequence.macros += [
        *stage_macros(FitAffordance(fitter="socket", affordance="socket", ask=SOCKET_HINT, autonomous=True),
                      "empty socket"),
    ]
    return sequence


def make_run_support() -> "RunSupport":
    """What a headless run of this sequence needs of the simulated world: the
    operator model's clicks on the plug and the socket and the gauge it is
    scored by (drake_director/experiments/plug_support.py)."""
    from drake_director.experiments.plug_support import plug_run_support

    return plug_run_support()
