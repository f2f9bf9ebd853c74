"""Plans and sensor data in Meshcat: a candidate joint plan played on a
ghost robot (scrubbed to any time), footstep plans as foot outlines, and
LIDAR sweeps as point clouds decimated for the browser."""

from __future__ import annotations

import numpy as np
from pydrake.geometry import Box, Meshcat, Rgba
from pydrake.math import RigidTransform
from pydrake.perception import BaseField, Fields, PointCloud
from pydrake.trajectories import PiecewisePolynomial

from drake_director.robot.sole_frames import sole_rotation
from drake_director.ui.robot_drawing import RobotDrawing

FOOT_SIZE = (0.26, 0.13, 0.01)
SIDE_COLORS = {"left": Rgba(0.2, 0.5, 0.9, 0.8), "right": Rgba(0.9, 0.4, 0.2, 0.8)}


class PlanPlayback:
    """A joint plan (joint names, knot times, knot positions) on a ghost:
    ``show_at(t)`` draws the planned posture at time t (clamped to the plan)."""

    def __init__(self, ghost: RobotDrawing, q_start: np.ndarray, joint_names, times, positions):
        self.ghost, self.q_start = ghost, np.array(q_start, dtype=float)
        plant = ghost.plant
        self._index = np.array([plant.GetJointByName(n).position_start() for n in joint_names])
        times = np.asarray(times, dtype=float)
        positions = np.asarray(positions, dtype=float)
        if positions.shape != (len(times), len(self._index)):
            raise ValueError(f"a plan of {len(times)} knots for {len(self._index)} joints needs positions of "
                             f"shape {(len(times), len(self._index))}, not {positions.shape}")
        self.trajectory = PiecewisePolynomial.CubicShapePreserving(times, positions.T, True) \
            if len(times) > 2 else PiecewisePolynomial.FirstOrderHold(times, positions.T)
        self.duration = float(times[-1])

    @classmethod
    def from_message(cls, ghost: RobotDrawing, q_start: np.ndarray, msg) -> "PlanPlayback":
        """From a joint_trajectory_t."""
        return cls(ghost, q_start, list(msg.joint_name), list(msg.times), [list(r) for r in msg.positions])

    def posture(self, t: float) -> np.ndarray:
        q = self.q_start.copy()
        q[self._index] = self.trajectory.value(float(np.clip(t, 0.0, self.duration))).ravel()
        return q

    def show_at(self, t: float) -> np.ndarray:
        q = self.posture(t)
        self.ghost.show(q)
        return q


def draw_footsteps(meshcat: Meshcat, msg, path: str = "/drake_director/footsteps") -> None:
    """A footstep_plan_t as one foot outline per step, coloured by side, tilted as its surface."""
    meshcat.Delete(path)
    for k in range(msg.num_steps):
        side = msg.side[k]
        X = RigidTransform(sole_rotation(msg.yaw[k], msg.normal[k]), list(msg.position[k]))
        meshcat.SetObject(f"{path}/{k}", Box(*FOOT_SIZE), SIDE_COLORS.get(side, Rgba(0.5, 0.5, 0.5, 0.8)))
        meshcat.SetTransform(f"{path}/{k}", X @ RigidTransform([0.04, 0.0, FOOT_SIZE[2] / 2]))


def decimate_cloud(points: np.ndarray, max_points: int = 60_000, seed: int = 0) -> np.ndarray:
    """The finite points of a sweep (N x 3), at most ``max_points`` of them
    (an even random subset, so the browser stays responsive)."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    points = points[np.all(np.isfinite(points), axis=1)]
    if len(points) > max_points:
        keep = np.random.default_rng(seed).choice(len(points), max_points, replace=False)
        points = points[np.sort(keep)]
    return points


def draw_cloud(meshcat: Meshcat, points: np.ndarray, path: str = "/drake_director/lidar", *,
               max_points: int = 60_000, seed: int = 0, rgba: Rgba = Rgba(0.2, 0.8, 0.3, 1.0)) -> int:
    """A sweep (N x 3, world) drawn with at most ``max_points`` points (see
    decimate_cloud). Returns how many were drawn."""
    points = decimate_cloud(points, max_points, seed)
    cloud = PointCloud(len(points), Fields(BaseField.kXYZs))
    cloud.mutable_xyzs()[:] = points.T
    meshcat.SetObject(path, cloud, point_size=0.01, rgba=rgba)
    return len(points)
