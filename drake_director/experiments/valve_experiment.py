"""The paper's valve experiment (section 4.3, Table 2, Fig. 10) in simulation.

Four feature sets, each run on randomized valve trials (valve_scenarios):

1. teleoperation: the operator places the walking goal and the hand goals
   by eye and turns the valve in teleop steps about where they judge its axis;
2. affordances placed by hand, and the affordance-based planners (reach for
   a turn, turn, retract), each asked for by the operator in the UI;
3. as 2 with the automatic valve fit instead of placing it;
4. as 3 run as the task sequence: the operator only approves.

What is simulated and what is modelled: the robot, its sensors, the fits,
the planner and every motion are simulated (robot time). The operator is a
model: each action (answer, click, command, placement, teleop goal) costs
the stated seconds of operator_script.OPERATOR_COSTS, and what they place
by eye is off by the stated PLACEMENT errors (drawn per trial, seeded).
Answers come at once in the sim and their cost is added: a trial's task
time is its robot time plus its operator time (the robot would stand
balancing meanwhile, which the sim need not spend its time on).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from drake_director.core.affordances import make_affordance
from drake_director.core.object_model import ObjectModelError
from drake_director.tasks import (FitAffordance, Gripper, PlanFootsteps, PlanLookAt, PlanPosture, PlanReach,
                                  PlanRetract, PlanTeleopGoal, PlanTurn, TeleopTurn, TurnInGrasps, UserPrompt,
                                  approve_and_execute)
from drake_director.core.task_sequence import TaskSequence, load_sequence
from drake_director.core.tasks import Task, TaskGroup
from drake_director.app.headless_run import HeadlessRun, Placement
from drake_director.app.operator_script import OperatorRule, OperatorScript
from drake_director.experiments.valve_scene import RIM_RADIUS
from drake_director.perception.clouds import plane_frame

FEATURE_SETS = {
    1: "teleoperation (walking goal and hand goals placed by eye, turn in teleop steps)",
    2: "affordance placed by hand, affordance-based planners",
    3: "automatic fitting added",
    4: "task sequencing added (approvals only)",
}


@dataclass(frozen=True)
class PlacementError:
    """How far off what an operator places by eye lands (standard deviations)."""

    position: float
    """m, per axis"""
    angle_deg: float
    """about each axis"""


PLACEMENT = {
    "valve": PlacementError(0.01, 2.0),        # the valve affordance dragged onto the cloud and nudged
    "walk goal": PlacementError(0.05, 4.0),    # a walking goal on the floor in front of the valve
    "hand goal": PlacementError(0.015, 3.0),   # a teleop hand goal on the rim, judged in the 3D view
}
TELEOP_TURN_STEP_DEG = 15.0
"""Feature set 1 turns in steps this large, one teleop goal each."""


def _command(name: str) -> UserPrompt:
    return UserPrompt(name=f"operator: {name}", message=f"Operator: {name} (pick it in the UI and press it)")


_PLANNING = (PlanFootsteps, PlanLookAt, PlanReach, PlanTurn, PlanRetract, PlanPosture)


def _manual(sequence: TaskSequence, place_valve: bool) -> TaskSequence:
    """Feature sets 2 and 3: the sequence's steps, each planner and fit asked
    for by the operator (a command), the fits replaced by hand placement."""
    tasks: list[Task] = []
    for _, task in sequence.tasks.leaves():
        if isinstance(task, FitAffordance):
            if place_valve:
                tasks.append(UserPrompt(name=f"operator: place valve ({task.name})",
                                        message="Operator: place the valve affordance on the valve in the cloud"))
                continue
            tasks.append(_command(task.name))
        elif isinstance(task, _PLANNING):
            tasks.append(_command(task.name))
        elif isinstance(task, TurnInGrasps):  # each of its plans asked for in turn
            task = dataclasses.replace(task, command_each=True)
        tasks.append(task)
    return TaskSequence(f"valve (feature set {3 if not place_valve else 2})", TaskGroup("valve", tasks),
                        parameters=sequence.parameters)


def _teleop(hand: str, angle: float) -> TaskSequence:
    """Feature set 1: no affordance planners. The operator places a walking
    goal and a goal ring on the wheel by eye, then works the teleop panel
    (tasks/teleop.TeleopTurn: each hand goal solved by the whole-body IK,
    approved and executed), turning about where they judge the axis."""
    tasks: list[Task] = [
        UserPrompt(name="operator: walking goal", message="Operator: place the walking goal in front of the valve"),
        PlanFootsteps(affordance="walk goal", frame="goal", plan="walk"), *approve_and_execute("walk", 120.0),
        UserPrompt(name="operator: hand goal", message="Operator: place the hand goal ring on the wheel's rim"),
        TeleopTurn(side=hand, affordance="hand goal", angle=angle, step=TELEOP_TURN_STEP_DEG),
        UserPrompt(name="confirm release", message="The valve is turned. Open the gripper?"),
        Gripper(side=hand, action="open", settle=1.0),
        UserPrompt(name="operator: retract", message="Operator: teleop the hand back out of the wheel"),
        PlanTeleopGoal(side=hand, from_goal=True, back=0.25, plan="retract"), *approve_and_execute("retract"),
        _command("go to the stand posture"),
        PlanPosture(posture="hands_ready", plan="stand"), *approve_and_execute("stand")]
    return TaskSequence("valve (feature set 1)", TaskGroup("valve", tasks))


def feature_set(number: int, hand: str, angle: float) -> tuple[TaskSequence, OperatorScript]:
    """The queue and the operator model of a feature set."""
    if number not in FEATURE_SETS:
        raise ValueError(f"feature sets are {', '.join(map(str, FEATURE_SETS))}, not {number}")
    params = {"hand": hand, "turn_angle": float(angle), "auto_fit": number >= 3}
    commands = OperatorRule(pattern="^Operator: (?!place)", cost="command")
    if number == 4:
        return load_sequence("valve"), OperatorScript(name="operator model (set 4)", params=params)
    if number == 1:
        script = OperatorScript(name="operator model (set 1)", params={}, prompts=[
            OperatorRule(pattern="walking goal", place="walk goal", cost="teleop"),
            OperatorRule(pattern="hand goal", place="hand goal", cost="teleop"),
            OperatorRule(pattern="teleop the hand", cost="teleop"), commands])
        return _teleop(hand, angle), script
    sequence = _manual(load_sequence("valve"), place_valve=number == 2)
    for key, value in params.items():
        sequence.params.set(key, value)
    script = OperatorScript(name=f"operator model (set {number})", params=params, prompts=[
        OperatorRule(pattern="^Operator: place the valve", place="valve"), commands])
    return sequence, script


def _noisy(X: RigidTransform, error: PlacementError, rng: np.random.Generator) -> RigidTransform:
    rpy = np.radians(rng.normal(0.0, error.angle_deg, 3))
    R = RotationMatrix.MakeZRotation(rpy[2]) @ RotationMatrix.MakeYRotation(rpy[1]) @ \
        RotationMatrix.MakeXRotation(rpy[0])
    return RigidTransform(R @ X.rotation(), X.translation() + rng.normal(0.0, error.position, 3))


def _put(app, name: str, affordance) -> None:
    try:
        app.model.remove(app.affordances.get(name))
    except ObjectModelError:
        pass
    app.affordances.add(affordance)


def placements(hand: str, seed: int) -> dict[str, Placement]:
    """What the operator model places by eye in a run: the valve affordance,
    a walking goal and a hand goal, each at the truth (the sim's valve) off
    by its PLACEMENT error (drawn from the trial's own generator)."""
    from drake_director.experiments.valve_scenarios import valve_truth

    rng = np.random.default_rng(10_000 + seed)

    def truth_ring(run: HeadlessRun):
        X_WV = valve_truth(run.system.sim.plant, run.plant_context()).X_WV
        # The ring affordance's frame: z along the axis toward the robot, x up.
        R = RotationMatrix(plane_frame(X_WV.rotation().col(2)))
        return make_affordance("ring", "valve", RigidTransform(R, X_WV.translation()), radius=RIM_RADIUS - 0.01)

    def place_valve(run: HeadlessRun) -> None:
        ring = truth_ring(run)
        ring.set_pose(_noisy(ring.pose(), PLACEMENT["valve"], rng))
        _put(run.system.app, "valve", ring)

    def place_walk_goal(run: HeadlessRun) -> None:
        stance = truth_ring(run).frame_pose(f"stance_{hand}")
        goal = make_affordance("box", "walk goal", _noisy(stance, PLACEMENT["walk goal"], rng), size=(0.2, 0.1, 0.01))
        goal.add_frame("goal", RigidTransform())
        _put(run.system.app, "walk goal", goal)

    def place_hand_goal(run: HeadlessRun) -> None:
        # The goal ring: where the operator judges the rim; its frames give the
        # hand's goal before the rim and on it, and the axis the teleop turns about.
        ring = truth_ring(run)
        ring.set_pose(_noisy(ring.pose(), PLACEMENT["hand goal"], rng))
        ring.properties.set("name", "hand goal")
        _put(run.system.app, "hand goal", ring)

    return {"valve": place_valve, "walk goal": place_walk_goal, "hand goal": place_hand_goal}


@dataclass
class TrialResult:
    feature_set: int
    seed: int
    hand: str
    requested_deg: float
    turned_deg: float | None
    state: str
    message: str
    sim_time: float
    operator_time: float
    actions: int
    wall_time: float
    log: list[str]
    """The queue's log lines and failures, for the per-trial file."""

    @property
    def task_time(self) -> float:
        """Robot time plus the operator's modelled time (the robot stands meanwhile)."""
        return self.sim_time + self.operator_time

    @property
    def success(self) -> bool:
        return (self.state == "finished" and self.turned_deg is not None
                and abs(self.turned_deg - self.requested_deg) <= SUCCESS_TOLERANCE_DEG)


SUCCESS_TOLERANCE_DEG = 5.0
"""A trial succeeds when its queue finished with the valve within this of the requested turn."""


def run_trial(number: int, seed: int, *, angle: float = 360.0, out_dir=None) -> TrialResult:
    from drake_director.config.scenario import load_scenario
    from drake_director.experiments.valve_support import VALVE_TURN, valve_run_support

    hand = "left" if seed % 2 == 0 else "right"
    scenario = load_scenario("valve", trial=seed)
    sequence, script = feature_set(number, hand, angle)
    run = HeadlessRun(scenario, script, support=valve_run_support(placements(hand, seed)), out_dir=out_dir,
                      log=out_dir is not None, hold_for_operator=False)
    try:
        result = run.run(sequence, sim_limit=300.0)
    finally:
        run.close()
    events = [f"{e.time:7.2f} {e.path}: {e.message}" for e in result.events
              if e.kind == "log" or (e.kind == "task_ended" and e.message.startswith("failed"))]
    return TrialResult(number, seed, hand, angle, result.change(VALVE_TURN), result.state, result.message,
                       result.sim_time, result.operator_time, result.action_count, result.wall_time, events)


__all__ = ["FEATURE_SETS", "PLACEMENT", "SUCCESS_TOLERANCE_DEG", "TrialResult", "feature_set",
           "placements", "run_trial"]
