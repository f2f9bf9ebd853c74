"""What a headless run of a manipulation task (the valve, the door; the
lever and plug to come) is scored by, from the sim's ground truth: the
task's goals on its gauges (how far the valve turned; how far the door
opened and the pelvis went past its threshold), the robot standing at the
end, and no body of the robot but its hands and feet touching the world
(the wall, the frame, the valve) at any 0.1 s sample of the run.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import MultibodyPlant

from drake_director.app.headless_run import Gauge, HeadlessRun, RunSupport
from drake_director.config.robot_config import RobotConfig
from drake_director.experiments.course_truth import Contact, GoalTolerances, course_contacts


def hand_bodies(plant: MultibodyPlant, robot: RobotConfig) -> set[str]:
    """The hands' links and every body they carry (the fingers)."""
    instance = plant.GetBodyByName(robot.base_link).model_instance()
    parent = {}
    for index in plant.GetJointIndices(instance):
        joint = plant.get_joint(index)
        parent[joint.child_body().name()] = joint.parent_body().name()
    hands = {hand.link for hand in robot.hands.values()}
    found = set(hands)
    for body in parent:
        b = body
        while b in parent and b not in hands:
            b = parent[b]
        if b in hands:
            found.add(body)
    return found


@dataclass(frozen=True)
class Goal:
    """What a gauge must show for a run to succeed: its change over the run
    (or, ``final``, its value at the end) within ``tolerance`` of
    ``target``, or (``at_least``) no less than it."""

    gauge: Gauge
    target: float
    tolerance: float = 0.0
    at_least: bool = False
    final: bool = False

    def value(self, run: HeadlessRun, change: Callable[[Gauge], float | None]) -> float | None:
        return self.gauge.read(run) if self.final else change(self.gauge)

    def unmet(self, value: float | None) -> str | None:
        """Why ``value`` misses the goal (None: it meets it)."""
        name, unit = self.gauge.name, self.gauge.unit
        if value is None:
            return f"this world has no {name}"
        shown = f"{value:.2f}" if abs(self.target) < 10 else f"{value:+.1f}"
        if self.at_least and value < self.target:
            return f"{name} {shown} {unit}, short of {self.target:g}"
        if not self.at_least and abs(value - self.target) > self.tolerance:
            return f"{name} {shown} {unit}, not {self.target:+g} ± {self.tolerance:g}"
        return None


@dataclass(frozen=True)
class TaskOutcome:
    task: str
    success: bool
    reasons: tuple[str, ...]
    """Why not, one line per unmet condition; empty on success."""
    measured: float | None
    standing: bool
    touching: tuple[Contact, ...]


class ManipulationWatch:
    """Watches one run of a manipulation task: its ``goals`` (the first one's
    gauge is the task's measure, ``gauge``)."""

    def __init__(self, task: str, goals: Sequence[Goal]):
        if not goals:
            raise ValueError(f"the {task} task needs a goal to be scored by")
        self.task, self.goals = task, tuple(goals)
        self.gauge = self.goals[0].gauge
        self.touched: set[Contact] = set()
        self.touch_samples = 0
        self._allowed: set[str] | None = None

    def _allowed_bodies(self, run: HeadlessRun) -> set[str]:
        if self._allowed is None:
            robot = run.system.sim.robot
            self._allowed = hand_bodies(run.system.sim.plant, robot) | {f.link for f in robot.feet.values()}
        return self._allowed

    def touches(self, run: HeadlessRun) -> float:
        """Samples so far in which a body other than the hands and feet touched the world."""
        allowed = self._allowed_bodies(run)
        bad = {c for c in course_contacts(run.system.sim.plant, run.plant_context(), run.system.sim.robot)
               if c.robot_body not in allowed}
        if bad:
            self.touched |= bad
            self.touch_samples += 1
        return float(self.touch_samples)

    def support(self, task_support: RunSupport | None = None) -> RunSupport:
        """The run support that feeds this watch: the task's own (its clicks
        and gauges), with the goals' gauges and the touches added."""
        support = task_support or RunSupport()
        gauges = [*support.gauges, *(goal.gauge for goal in self.goals), Gauge("touches", "samples", self.touches)]
        support.gauges = list({g.name: g for g in gauges}.values())
        return support

    def outcome(self, run: HeadlessRun, change: Callable[[Gauge], float | None],
                tolerances: GoalTolerances = GoalTolerances()) -> TaskOutcome:
        """Whether the run met its goals (``change``: a gauge's change over
        the run, RunResult.change), the robot standing, touching with its
        hands and feet only; ``measured`` is the first goal's value."""
        values = [goal.value(run, change) for goal in self.goals]
        reasons = [why for goal, value in zip(self.goals, values) if (why := goal.unmet(value)) is not None]
        plant, context, robot = run.system.sim.plant, run.plant_context(), run.system.sim.robot
        pelvis = plant.GetBodyByName(robot.base_link).EvalPoseInWorld(context).translation()
        feet = float(np.mean([plant.GetFrameByName(f.sole_frame).CalcPoseInWorld(context).translation()[2]
                              for f in robot.feet.values()]))
        standing = pelvis[2] - feet >= tolerances.standing
        if not standing:
            reasons.append(f"not standing: the pelvis is {pelvis[2] - feet:.2f} m above the feet")
        self.touches(run)
        touching = tuple(sorted(self.touched, key=lambda c: (c.robot_body, c.other)))
        if touching:
            reasons.append("touched the world with more than the hands and feet: "
                           + ", ".join(f"{c.robot_body} on {c.other}" for c in touching))
        return TaskOutcome(self.task, not reasons, tuple(reasons), values[0], bool(standing), touching)


__all__ = ["Goal", "ManipulationWatch", "TaskOutcome", "hand_bodies"]
