"""Turn the valve: fit it, walk to it, refit, turn it in grasps, let go, stand.

The paper's valve task (sections 3.2 and 4.3) as the DRC Finals set it: a
full turn counter-clockwise. The robot starts standing a few metres from the
valve wall. Every motion is planned from the fitted valve, shown as a ghost
and approved before it is committed; the head follows the valve on its own,
so the refit sees it from the new stance. One grasp turns the wheel at most
about 150 degrees (the wrist's range), so the turn is made in grasps of
``per_grasp``: reach, close, turn, open, back out, again (TurnInGrasps).
"""

from typing import TYPE_CHECKING

from drake_director.tasks import (CommitPlan, FitAffordance, PlanPosture, TurnInGrasps, UserPrompt, WaitForExecution,
                                  add_stage_params, fit_walk_refit, let_go, stage_macros, stand)
from drake_director.core.task_sequence import Macro, TaskSequence
from drake_director.core.tasks import Param, TaskGroup

if TYPE_CHECKING:
    from drake_director.app.headless_run import RunSupport

CLICK_HINT = ("Click just outside the valve's rim on either side in the camera view: left and right of it, above "
              "and below, or at opposite corners (the dashed square is where the fit looks). Then press "
              "'Clicks to tasks' and accept.")


def _fit(name: str, sweep_after) -> list:
    return [
        FitAffordance(name=name, fitter="valve", affordance="valve", automatic=Param("auto_fit"), ask=CLICK_HINT,
                      sweep_after=sweep_after),
        UserPrompt(name=f"approve {name}",
                   message="Is the valve fit on the valve? Nudge it (Alt+arrows) if not, then accept."),
    ]


def make_sequence() -> TaskSequence:
    hand = Param("hand")
    tasks = TaskGroup("valve", [
        *fit_walk_refit("valve", _fit),
        TaskGroup("turn", [
            # Reach, grasp, turn, and while some of the turn is left let go and
            # grasp again: the DRC's full turn is more than one grasp reaches.
            TurnInGrasps(side=hand, affordance="valve", angle=Param("turn_angle"), per_grasp=Param("per_grasp"),
                         standoff=Param("standoff")),
        ]),
        TaskGroup("release", let_go("The valve is turned. Open the gripper?")),
        stand(),
    ])
    sequence = TaskSequence("valve", tasks, description=__doc__.splitlines()[0])
    params = sequence.params
    add_stage_params(params, hand_doc="the hand that turns the valve", what="rim")
    params.add("turn_angle", 360.0, minimum=-720.0, maximum=720.0, step=5.0, decimals=0, unit="deg",
               doc="how far to turn; positive is counter-clockwise as the robot sees the valve (the DRC: 360)")
    params.add("per_grasp", 120.0, minimum=30.0, maximum=150.0, step=5.0, decimals=0, unit="deg",
               doc="the most one grasp turns (less where the wrist cannot: it is tried shorter)")
    params.add("auto_fit", False, doc="fit the valve without clicks (it is found in the camera's view)")
    # A button press is the operator's decision, hence autonomous.
    sequence.macros += [
        *stage_macros(FitAffordance(fitter="valve", affordance="valve", automatic=Param("auto_fit"), ask=CLICK_HINT,
                                    autonomous=True), "valve"),
        Macro("stand", [PlanPosture(posture=Param("stand_posture"), plan="macro"),
                        CommitPlan(plan="macro", autonomous=True), WaitForExecution(plan="macro")],
              doc="go to the stand posture"),
    ]
    return sequence


def make_run_support() -> "RunSupport":
    """What a headless run of this sequence needs of the simulated world: the
    operator model's clicks on the valve and the turn the run is scored by
    (drake_director/experiments/valve_support.py)."""
    from drake_director.experiments.valve_support import valve_run_support

    return valve_run_support()
