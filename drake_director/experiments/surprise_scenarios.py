"""Randomized surprise-task scenarios (the DRC's lever on day 1, the plug on
day 2) and their ground truth.

``lever_trial_overrides(seed)`` is the ``surprise_lever`` scenario's trial
factory: its wall a couple of metres ahead, turned a little, the lever's
pivot higher or lower and to either side on it, and the LIDAR's noise.
``lever_truth`` reads how far the lever is pulled down from a sim's plant:
what a lever trial is scored by (past 45 degrees).
``plug_trial_overrides(seed)`` is the ``surprise_plug`` scenario's: the
wall, the sockets' height and place, and the second socket 20 to 40 cm to
the robot's left of the first. ``plug_truth`` says where the plug is in
each socket and whether it is seated.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from pydrake.math import RigidTransform


def _check(what: str, ranges) -> None:
    for name, (low, high) in asdict(ranges).items():
        if not (math.isfinite(low) and math.isfinite(high) and low <= high):
            raise ValueError(f"{what} range '{name}' must be [low, high] with low <= high, got {[low, high]}")


@dataclass(frozen=True)
class WallRanges:
    """Uniform ranges of a wall-mounted object's trial (metres, degrees)."""

    distance: tuple[float, float] = (1.7, 2.3)
    """The wall's face ahead of the robot, along its heading."""
    lateral: tuple[float, float] = (-0.2, 0.2)
    """The object left (+) or right of the robot's heading line, on the wall."""
    height: tuple[float, float] = (1.0, 1.2)
    yaw_deg: tuple[float, float] = (-12.0, 12.0)
    range_noise: tuple[float, float] = (0.003, 0.008)

    def __post_init__(self):
        _check("wall", self)


@dataclass(frozen=True)
class WallTrial:
    seed: int
    distance: float
    lateral: float
    height: float
    yaw_deg: float
    range_noise: float


def draw_wall_trial(seed: int, ranges: WallRanges = WallRanges(), *, stream: int = 30_000) -> WallTrial:
    rng = np.random.default_rng(stream + seed)
    return WallTrial(seed=seed, **{name: float(rng.uniform(*span)) for name, span in asdict(ranges).items()})


def wall_overrides(trial: WallTrial, scenario: str, mount: str, standoff: float = 0.0) -> dict[str, Any]:
    """A wall scenario's data a trial changes: the wall's weld and the weld of
    ``mount`` (the object's frame, ``standoff`` out of the wall's face) on it.
    On the wall, "left of the robot" is the wall's -y (the wall faces back)."""
    lateral = -trial.lateral / max(math.cos(math.radians(trial.yaw_deg)), 1e-6)
    return {
        "directives[wall::wall].X_PC.translation": [trial.distance, 0.0, 0.0],
        "directives[wall::wall].X_PC.rotation.deg": [0.0, 0.0, 180.0 + trial.yaw_deg],
        f"directives[{mount}].X_PC.translation": [standoff, lateral, trial.height],
        "sensors.lidar.range_noise": trial.range_noise,
        "sensors.lidar.seed": trial.seed,
        "name": f"{scenario} (trial {trial.seed})",
        "description": (f"{scenario} trial {trial.seed}: wall {trial.distance:.2f} m ahead, yaw "
                        f"{trial.yaw_deg:+.1f} deg, {trial.height:.2f} m high, {trial.lateral:+.2f} m lateral"),
    }


def lever_trial_overrides(seed: int) -> dict[str, Any]:
    """The surprise_lever scenario's trial factory (its ``trials:``)."""
    return wall_overrides(draw_wall_trial(seed), "surprise_lever", "lever::panel")


@dataclass(frozen=True)
class PlugRanges:
    wall: WallRanges = WallRanges(lateral=(-0.05, 0.25))
    """The first socket's place on the wall (its lateral: the second is to the robot's left of it)."""
    spacing: tuple[float, float] = (0.2, 0.4)
    """How far the second socket is from the first."""


SOCKET_STANDOFF = 0.062
"""A socket's mouth stands this far out of the wall's face: its depth and its back (the socket affordance's)."""


def plug_trial_overrides(seed: int, ranges: PlugRanges = PlugRanges()) -> dict[str, Any]:
    """The surprise_plug scenario's trial factory (its ``trials:``)."""
    trial = draw_wall_trial(seed, ranges.wall, stream=40_000)
    spacing = float(np.random.default_rng(50_000 + seed).uniform(*ranges.spacing))
    out = wall_overrides(trial, "surprise_plug", "socket_a::socket", SOCKET_STANDOFF)
    a = out["directives[socket_a::socket].X_PC.translation"]
    out["directives[socket_b::socket].X_PC.translation"] = [SOCKET_STANDOFF, a[1] - spacing, a[2]]
    out["description"] += f", the second socket {spacing:.2f} m to its left"
    return out


@dataclass(frozen=True)
class PlugTruth:
    socket: str
    """The socket the plug is nearest (its model name), or '' when it is in none."""
    depth_error: float
    """How far the plug's tip is short of the bore's bottom [m] (negative: past it)."""
    offset: float
    """The tip's distance from the bore's axis [m]."""
    tilt_deg: float
    """The prong's angle to the bore's axis."""

    def seated(self, depth: float = 0.004, offset: float = 0.003, tilt_deg: float = 4.0) -> bool:
        """In to the bottom within ``depth``, on the axis within ``offset`` and ``tilt_deg`` (what the
        bore's 2 mm of clearance each side and its depth allow)."""
        return bool(self.socket) and abs(self.depth_error) <= depth and self.offset <= offset \
            and self.tilt_deg <= tilt_deg


SOCKETS = ("socket_a", "socket_b")


def plug_truth(plant, plant_context, socket: str) -> PlugTruth:
    """Where the plug is in ``socket`` (socket_a or socket_b), from the plant."""
    from drake_director.core.affordances import make_affordance

    depth = make_affordance("socket", "socket").dim("depth")
    X_WP = plant.GetFrameByName("plug", plant.GetModelInstanceByName("plug")).CalcPoseInWorld(plant_context)
    X_WS = plant.GetFrameByName("socket", plant.GetModelInstanceByName(socket)).CalcPoseInWorld(plant_context)
    X_SP = X_WS.inverse() @ X_WP
    tip = X_SP.translation()
    tilt = math.degrees(math.acos(float(np.clip(-X_SP.rotation().col(0)[0], -1.0, 1.0))))
    inside = -depth - 0.01 <= tip[0] <= 0.0
    return PlugTruth(socket if inside else "", float(tip[0] + depth), float(np.hypot(tip[1], tip[2])), tilt)


@dataclass(frozen=True)
class LeverTruth:
    X_WP: RigidTransform
    """The lever's pivot frame (lever::panel) in the world."""
    pulled_deg: float
    """How far the arm is pulled down from rest."""


def lever_truth(plant, plant_context) -> LeverTruth:
    instance = plant.GetModelInstanceByName("lever")
    joint = plant.GetJointByName("lever_joint", instance)
    return LeverTruth(plant.GetFrameByName("panel", instance).CalcPoseInWorld(plant_context),
                      math.degrees(joint.GetOnePosition(plant_context)))


__all__ = ["LeverTruth", "PlugRanges", "PlugTruth", "SOCKETS", "SOCKET_STANDOFF", "WallRanges", "plug_trial_overrides", "plug_truth", "WallTrial", "draw_wall_trial", "lever_trial_overrides", "lever_truth",
           "wall_overrides"]
