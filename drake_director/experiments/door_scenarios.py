"""Randomized door scenarios and their ground truth.

``trial_overrides(seed)`` is the door scenario's trial factory (its
``trials:``; ``load_scenario("door", trial=seed)``): the door's wall a
metre or two ahead of the robot, turned and shifted a little, and the
LIDAR's noise. ``door_truth`` reads the door's pose, how far it is open and
how far its handle is pressed from a sim's plant: what a door trial is
scored by (open past 70 degrees, the robot through the frame).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydrake.math import RigidTransform

from drake_director.experiments.trial_ranges import check_spans, draw_spans


@dataclass(frozen=True)
class DoorRanges:
    """Uniform ranges of a trial (metres, degrees)."""

    distance: tuple[float, float] = (1.3, 1.8)
    """The door's face ahead of the robot, along its heading."""
    lateral: tuple[float, float] = (-0.15, 0.15)
    """The door's middle left (+) or right of the robot's heading line."""
    yaw_deg: tuple[float, float] = (-12.0, 12.0)
    """The wall turned about z (0: square to the robot)."""
    range_noise: tuple[float, float] = (0.003, 0.008)

    def __post_init__(self):
        check_spans("door", self)
        if self.distance[0] <= 0.8:
            raise ValueError(f"the door must stand more than 0.8 m ahead of the robot, got {self.distance}")


@dataclass(frozen=True)
class DoorTrial:
    seed: int
    distance: float
    lateral: float
    yaw_deg: float
    range_noise: float


def draw_door(seed: int, ranges: DoorRanges = DoorRanges()) -> DoorTrial:
    return DoorTrial(seed=seed, **draw_spans(np.random.default_rng(20_000 + seed), ranges))


def door_overrides(trial: DoorTrial) -> dict[str, Any]:
    """The door scenario's data a trial changes: the weld of the door's frame
    (its x out of the face the robot sees, turned to face the robot)."""
    return {
        "directives[door::door_frame].X_PC.translation": [trial.distance, trial.lateral, 0.0],
        "directives[door::door_frame].X_PC.rotation.deg": [0.0, 0.0, 180.0 + trial.yaw_deg],
        "sensors.lidar.range_noise": trial.range_noise,
        "sensors.lidar.seed": trial.seed,
        "name": f"door (trial {trial.seed})",
        "description": (f"door trial {trial.seed}: door {trial.distance:.2f} m ahead, {trial.lateral:+.2f} m "
                        f"lateral, yaw {trial.yaw_deg:+.1f} deg"),
    }


def trial_overrides(seed: int) -> dict[str, Any]:
    """The door scenario's trial factory (its ``trials:``)."""
    return door_overrides(draw_door(seed))


@dataclass(frozen=True)
class DoorTruth:
    X_WF: RigidTransform
    """The door closed (door::door_frame): x out of the face the robot starts on, y toward the hinge."""
    opened_deg: float
    """How far the door is open about its hinge (0: shut)."""
    handle_deg: float
    """How far the handle is pressed down (0: at rest)."""

    def beyond_threshold(self, p_W: np.ndarray) -> float:
        """How far a point is past the door's threshold, into the room (m; negative: in front)."""
        return float(-(self.X_WF.inverse() @ np.asarray(p_W, dtype=float))[0])


def door_truth(plant, plant_context) -> DoorTruth:
    instance = plant.GetModelInstanceByName("door")
    hinge = plant.GetJointByName("hinge", instance)
    handle = plant.GetJointByName("handle_joint", instance)
    X_WF = plant.GetFrameByName("door_frame", instance).CalcPoseInWorld(plant_context)
    return DoorTruth(X_WF, math.degrees(-hinge.GetOnePosition(plant_context)),
                     math.degrees(handle.GetOnePosition(plant_context)))


__all__ = ["DoorRanges", "DoorTrial", "DoorTruth", "door_overrides", "door_truth", "draw_door", "trial_overrides"]
