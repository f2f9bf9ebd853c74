"""Randomized trials of a world with an object on a wall ahead of the robot
(the valve, the surprise lever, the plug's sockets): the wall a few metres
ahead and turned, the object higher or lower and to either side on it, and
the LIDAR's noise. Each such scenario's trial factory draws a ``WallTrial``
from its seed and turns it into the overrides of its welds."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from drake_director.experiments.trial_ranges import check_spans, draw_spans


@dataclass(frozen=True)
class WallRanges:
    """Uniform ranges of a trial (metres, degrees)."""

    what: ClassVar[str] = "wall"
    """The object, for the errors' wording."""
    distance: tuple[float, float] = (1.7, 2.3)
    """The wall's face ahead of the robot, along its heading."""
    lateral: tuple[float, float] = (-0.2, 0.2)
    """The object left (+) or right of the robot's heading line, on the wall."""
    height: tuple[float, float] = (1.0, 1.2)
    """The object above the floor."""
    yaw_deg: tuple[float, float] = (-12.0, 12.0)
    """The wall turned about z (0: facing the robot)."""
    range_noise: tuple[float, float] = (0.003, 0.008)
    """LIDAR range noise (standard deviation, m)."""

    def __post_init__(self):
        check_spans(self.what, self)
        if self.distance[0] <= 0.5:
            raise ValueError(f"the wall must stand more than 0.5 m ahead of the robot, got {self.distance}")


@dataclass(frozen=True)
class WallTrial:
    seed: int
    distance: float
    lateral: float
    height: float
    yaw_deg: float
    range_noise: float


def draw_wall_trial(seed: int, ranges: WallRanges = WallRanges(), *, stream: int = 0) -> WallTrial:
    """Trial ``seed``'s values (the same seed, the same values); ``stream``
    keeps one scenario's draws apart from another's."""
    return WallTrial(seed=seed, **draw_spans(np.random.default_rng(stream + seed), ranges))


def wall_overrides(trial: WallTrial, scenario: str, mount: str, *, what: str = "", standoff: float = 0.0
                   ) -> dict[str, Any]:
    """A wall scenario's data a trial changes: the wall's weld (its face
    turned toward the robot) and the weld of ``mount`` (the object's frame,
    ``standoff`` out of the wall's face) on it. On the wall, "left of the
    robot" is the wall's -y (the wall faces back)."""
    lateral = -trial.lateral / max(math.cos(math.radians(trial.yaw_deg)), 1e-6)
    return {
        "directives[wall::wall].X_PC.translation": [trial.distance, 0.0, 0.0],
        "directives[wall::wall].X_PC.rotation.deg": [0.0, 0.0, 180.0 + trial.yaw_deg],  # keeps its !Rpy
        f"directives[{mount}].X_PC.translation": [standoff, lateral, trial.height],
        "sensors.lidar.range_noise": trial.range_noise,
        "sensors.lidar.seed": trial.seed,
        "name": f"{scenario} (trial {trial.seed})",
        "description": (f"{scenario} trial {trial.seed}: wall {trial.distance:.2f} m ahead, yaw "
                        f"{trial.yaw_deg:+.1f} deg, {what + ' ' if what else ''}{trial.height:.2f} m high, "
                        f"{trial.lateral:+.2f} m lateral"),
    }


__all__ = ["WallRanges", "WallTrial", "draw_wall_trial", "wall_overrides"]
