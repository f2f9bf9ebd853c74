"""What a headless run of a manipulation task (the valve; the door, lever
and plug to come) is scored by, from the sim's ground truth: the task's
gauge (how far the valve turned), the robot standing at the end, and no
body of the robot but its hands and feet touching the world (the wall, the
frame, the valve) at any 0.1 s sample of the run.
"""

from __future__ import annotations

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
class TaskOutcome:
    task: str
    success: bool
    reasons: tuple[str, ...]
    """Why not, one line per unmet condition; empty on success."""
    measured: float | None
    standing: bool
    touching: tuple[Contact, ...]


class ManipulationWatch:
    """Watches one run of a manipulation task: ``gauge`` is its measure,
    ``goal`` its target (the change over the run) within ``tolerance``."""

    def __init__(self, task: str, gauge: Gauge, goal: float, tolerance: float, *, at_least: bool = False):
        self.task, self.gauge, self.goal, self.tolerance, self.at_least = task, gauge, goal, tolerance, at_least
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

    def support(self) -> RunSupport:
        return RunSupport(gauges=[self.gauge, Gauge("touches", "samples", self.touches)])

    def outcome(self, run: HeadlessRun, change: float | None,
                tolerances: GoalTolerances = GoalTolerances()) -> TaskOutcome:
        """Whether the run met the goal: ``change`` (the gauge's, over the run)
        at the goal, the robot standing, touching with its hands and feet only."""
        reasons = []
        unit = self.gauge.unit
        if change is None:
            reasons.append(f"this world has no {self.gauge.name}")
        elif self.at_least and change < self.goal:
            reasons.append(f"{self.gauge.name} {change:+.1f} {unit}, short of {self.goal:+.0f}")
        elif not self.at_least and abs(change - self.goal) > self.tolerance:
            reasons.append(f"{self.gauge.name} {change:+.1f} {unit}, not {self.goal:+.0f} ± {self.tolerance:g}")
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
        return TaskOutcome(self.task, not reasons, tuple(reasons), change, bool(standing), touching)


__all__ = ["ManipulationWatch", "TaskOutcome", "hand_bodies"]
