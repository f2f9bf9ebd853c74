"""Randomized valve scenarios, and their ground truth (the paper's valve
experiment: valve height, distance and yaw vary between trials, and so
does the sensor noise).

``trial_overrides(seed)`` is the valve scenario's trial factory (its
``trials:``; ``load_scenario("valve", trial=seed)``, ``--trial SEED``): the
overrides that move its wall (a few metres ahead of the robot, turned by a
yaw) and place the valve on it (height, lateral offset), and set the LIDAR's
noise. ``randomize_valve(seed)`` gives that scenario with the drawn values.
``valve_truth`` reads the valve's pose and joint angle from a sim's plant:
what checks compare fits and turns with.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

from pydrake.math import RigidTransform

from drake_director.config.scenario import Scenario, load_scenario
from drake_director.experiments.wall_trials import WallRanges, WallTrial, draw_wall_trial, wall_overrides


@dataclass(frozen=True)
class ValveRanges(WallRanges):
    """Uniform ranges of a valve trial (metres, degrees)."""

    what: ClassVar[str] = "valve"
    distance: tuple[float, float] = (1.8, 2.6)
    """Wall face ahead of the robot's stance, along its heading."""
    lateral: tuple[float, float] = (-0.3, 0.3)
    """Valve left (+) or right of the robot's heading line, on the wall."""
    height: tuple[float, float] = (0.95, 1.25)
    """Valve centre above the floor."""
    yaw_deg: tuple[float, float] = (-20.0, 20.0)
    """The wall turned about z (0: facing the robot)."""


ValveTrial = WallTrial


def draw_trial(seed: int, ranges: ValveRanges = ValveRanges()) -> ValveTrial:
    """Trial ``seed``'s values (the same seed, the same values)."""
    return draw_wall_trial(seed, ranges)


def overrides_of(trial: ValveTrial) -> dict[str, Any]:
    """The valve scenario's data a trial changes (config/scenario.py: overrides)."""
    return wall_overrides(trial, "valve", "valve::mount", what="valve")


def trial_overrides(seed: int) -> dict[str, Any]:
    """The valve scenario's trial factory (its ``trials:``): trial ``seed``'s overrides."""
    return overrides_of(draw_trial(seed))


def randomize_valve(seed: int, ranges: ValveRanges = ValveRanges(), base: str | None = None,
                    scenario: str = "valve") -> tuple[Scenario, ValveTrial]:
    """The valve scenario of trial ``seed`` (the same seed, the same world),
    with the values drawn; ``load_scenario(scenario, trial=seed)`` is the
    same world for the default ranges."""
    trial = draw_trial(seed, ranges)
    return load_scenario(scenario, base=base, overrides=overrides_of(trial)), trial


@dataclass(frozen=True)
class ValveTruth:
    X_WV: RigidTransform
    """The valve centre frame (valve::valve_center) in the world."""
    angle: float
    """The valve joint's angle [rad]."""


def valve_truth(plant, plant_context) -> ValveTruth:
    """The valve's pose and angle, read from a sim's plant."""
    instance = plant.GetModelInstanceByName("valve")
    frame = plant.GetFrameByName("valve_center", instance)
    joint = plant.GetJointByName("valve_joint", instance)
    return ValveTruth(frame.CalcPoseInWorld(plant_context), float(joint.GetOnePosition(plant_context)))


__all__ = ["ValveRanges", "ValveTrial", "ValveTruth", "draw_trial", "overrides_of", "randomize_valve",
           "trial_overrides", "valve_truth"]
