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
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydrake.math import RigidTransform

from drake_director.experiments.wall_trials import WallRanges, draw_wall_trial, wall_overrides


LEVER_RANGES = WallRanges()
"""The surprise lever's trial ranges (those of any object on a wall)."""


def lever_trial_overrides(seed: int) -> dict[str, Any]:
    """The surprise_lever scenario's trial factory (its ``trials:``)."""
    return wall_overrides(draw_wall_trial(seed, LEVER_RANGES, stream=30_000), "surprise_lever", "lever::panel",
                          what="lever")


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
    out = wall_overrides(trial, "surprise_plug", "socket_a::socket", what="sockets", standoff=SOCKET_STANDOFF)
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


__all__ = ["LEVER_RANGES", "LeverTruth", "PlugRanges", "PlugTruth", "SOCKETS", "SOCKET_STANDOFF",
           "lever_trial_overrides", "lever_truth", "plug_trial_overrides", "plug_truth"]
