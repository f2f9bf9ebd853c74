"""Support-surface courses drawn from a seed, with the DRC Finals' dimensions
(used by the surface footstep planner's tests and the planner benchmark)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_director.planning.surface_footsteps import SupportTop

CELL = 0.4
"""A terrain cell's top [m]: a cinder block pair."""
SOLE_Y = 0.11
"""Half the nominal stance width [m] (Atlas's soles stand 0.22 m apart)."""


@dataclass
class Course:
    tops: list[SupportTop]
    goal_xy: np.ndarray
    goal_yaw: float
    ground_z: float | None


def soles_at(x: float, y: float = 0.0, yaw: float = 0.0, z: float = 0.0) -> dict[str, RigidTransform]:
    """A square stance: the point between the soles at (x, y, z), facing yaw."""
    R = RotationMatrix.MakeZRotation(yaw)
    return {side: RigidTransform(R, [x, y, z] + R @ np.array([0.0, sign * SOLE_Y, 0.0]))
            for side, sign in (("left", 1.0), ("right", -1.0))}


def terrain_field(rng: np.random.Generator, rows: int = 4, cols: int = 3, start_gap: float = 0.7,
                  max_tilt_deg: float = 15.0) -> Course:
    """A field of cell tops ``start_gap`` m ahead of a robot at the origin
    facing +x: each cell ~0.15 m high, flat or tilted (pitch or roll) by up
    to max_tilt_deg; the goal on the ground 0.5 m past the far edge."""
    tops = []
    for r in range(rows):
        for c in range(cols):
            kind = rng.integers(0, 3)
            angle = math.radians(rng.uniform(8.0, max_tilt_deg)) * rng.choice([-1.0, 1.0])
            rpy = (0.0, angle, 0.0) if kind == 1 else (angle, 0.0, 0.0) if kind == 2 else (0.0, 0.0, 0.0)
            x = start_gap + (r + 0.5) * CELL
            y = (c - (cols - 1) / 2) * CELL
            z = 0.15 + rng.uniform(-0.01, 0.01)
            tops.append(SupportTop(RigidTransform(RollPitchYaw(*rpy), [x, y, z]), (CELL, CELL)))
    goal = np.array([start_gap + rows * CELL + 0.5, 0.0])
    return Course(tops, goal, 0.0, 0.0)


def stair_flight(rng: np.random.Generator, steps: int = 4, start_gap: float = 0.5, width: float = 1.0) -> Course:
    """``steps`` rises of 0.20-0.23 m and treads 0.28 m deep, ``start_gap`` m
    ahead of a robot at the origin facing +x; the last rise is onto a 1.2 m
    landing, where the goal stands 0.5 m in."""
    rise, run = rng.uniform(0.20, 0.23), 0.28
    tops = []
    for k in range(1, steps):
        tops.append(SupportTop(RigidTransform([start_gap + (k - 0.5) * run, 0.0, k * rise]), (run, width)))
    landing = 1.2
    x0 = start_gap + (steps - 1) * run
    tops.append(SupportTop(RigidTransform([x0 + landing / 2, 0.0, steps * rise]), (landing, width)))
    return Course(tops, np.array([x0 + 0.5, 0.0]), 0.0, 0.0)


def running_board(rng: np.random.Generator) -> Course:
    """The egress course's board: a 0.6 m deep, 1.2 m long top 0.18-0.24 m
    above the ground, the robot at the origin facing +x on it with the
    board's front edge 0.22-0.32 m ahead, turned up to 8 degrees; the goal
    on the ground 0.5 m past the edge."""
    height, edge = rng.uniform(0.18, 0.24), rng.uniform(0.22, 0.32)
    yaw = math.radians(rng.uniform(-8.0, 8.0))
    R = RotationMatrix.MakeZRotation(yaw)
    out = R @ np.array([1.0, 0.0, 0.0])  # the edge's outward normal
    centre = edge * np.array([1.0, 0.0, 0.0]) - 0.3 * out
    top = SupportTop(RigidTransform(R, [centre[0], centre[1], height]), (0.6, 1.2))
    return Course([top], (edge + 0.5) * out[:2], yaw, 0.0)


def placed_at(course: Course, soles: dict[str, RigidTransform]) -> Course:
    """The course moved to start from a stance (the point between its soles
    at the course's origin, the ground at the soles' height)."""
    mid = (soles["left"].translation() + soles["right"].translation()) / 2
    shift = RigidTransform(mid)
    ground = None if course.ground_z is None else course.ground_z + float(mid[2])
    return Course([SupportTop(shift @ t.X_WT, t.size) for t in course.tops], course.goal_xy + mid[:2],
                  course.goal_yaw, ground)
