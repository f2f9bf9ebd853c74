"""The drill on a table from one click on it.

The click's ray meets the cloud at the drill; around that point the table
top (a horizontal plane below it) is removed and the drill's points are the
group the click landed on. The drill affordance's own geometry (an upright
grip, a head sticking out sideways on top) is then fitted to them: its
position on the table and its heading, by robust least squares of the
points' distances to the two cylinders, from several starting headings.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
from scipy.optimize import least_squares

from drake_director.core.affordances import DrillAffordance
from drake_director.perception.camera_model import CameraModel
from drake_director.perception.clouds import (
    FitError,
    check_cloud,
    clusters,
    dominant_plane,
    plane_noise,
    seed_from_click,
    to_o3d,
)

VOXEL = 0.006
ON_MODEL = 0.015
MIN_ON_MODEL = 0.85
"""Share of the object's points within ON_MODEL [m] of the fitted drill needed to call it one."""


@dataclass
class DrillFit:
    X_WD: RigidTransform
    """The drill affordance's pose: bottom centre on the table, z up, x along the head."""
    points: int
    rms: float
    on_model: float
    """Share of the points within ON_MODEL of the fitted model."""


def fit_drill(points: np.ndarray, camera: CameraModel, click: tuple[float, float], *,
              model: DrillAffordance | None = None) -> DrillFit:
    model = model or DrillAffordance("drill")
    points = check_cloud(points)
    seed = seed_from_click(points, camera, click)
    near = points[np.linalg.norm(points - seed, axis=1) < 0.35]
    near = np.asarray(to_o3d(near).voxel_down_sample(VOXEL).points)
    plane, on_plane = dominant_plane(near, 0.01)
    if abs(plane[2]) < 0.95 or on_plane.mean() < 0.2:
        raise FitError("no table top under the clicked point; the drill fit needs the drill standing "
                       "on a table")
    if plane[2] < 0:
        plane = -plane
    table_z = -plane[3] / plane[2] - (plane[0] * seed[0] + plane[1] * seed[1]) / plane[2]
    cut = max(0.01, 3.0 * plane_noise(near, plane, on_plane))
    above = near[near @ plane[:3] + plane[3] > cut]
    groups = clusters(above, eps=0.025, min_points=15) if len(above) else []
    if not groups:
        raise FitError("nothing stands on the table at the click; click on the drill")
    part = above[min(groups, key=lambda g: np.min(np.linalg.norm(above[g] - seed, axis=1)))]
    if np.min(np.linalg.norm(part - seed, axis=1)) > 0.05:
        raise FitError("the click is not on an object standing on the table; click on the drill")
    gl, gr = model.dim("grip_length"), model.dim("grip_radius")
    hl, hr = model.dim("head_length"), model.dim("head_radius")
    extent = part.max(axis=0) - part.min(axis=0)
    if extent[2] > 2 * (gl + 2 * hr) or max(extent[:2]) > 2 * hl:
        raise FitError(f"the object at the click ({extent[0]:.2f} x {extent[1]:.2f} x {extent[2]:.2f} m) "
                       "is not the size of the drill")

    def residual(x):
        cx, cy, yaw = x
        c, s = np.cos(yaw), np.sin(yaw)
        d = part - [cx, cy, table_z]
        u, v = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]   # drill frame
        z = d[:, 2]
        grip = np.hypot(u, v) - gr + np.maximum(z - gl, 0.0)
        head = np.hypot(v, z - (gl + hr)) - hr + np.maximum(np.abs(u - (hl / 2 - gr)) - hl / 2, 0.0)
        return np.minimum(np.abs(grip), np.abs(head))

    grip = part[part[:, 2] < table_z + 0.8 * gl]   # below the head: the grip's points
    centre = (grip if len(grip) else part).mean(axis=0)
    best = None
    for yaw0 in np.linspace(-np.pi, np.pi, 8, endpoint=False):
        result = least_squares(residual, [centre[0], centre[1], yaw0], loss="soft_l1", f_scale=0.004,
                               max_nfev=60)
        if best is None or result.cost < best.cost:
            best = result
    cx, cy, yaw = best.x
    r = residual(best.x)
    rms = float(np.sqrt(np.mean(r ** 2)))
    on_model = float(np.mean(r < ON_MODEL))
    if on_model < MIN_ON_MODEL:
        raise FitError(f"the points at the click do not look like the drill (only {on_model:.0%} within "
                       f"{ON_MODEL * 1e3:.0f} mm of its model); place the drill by hand")
    X_WD = RigidTransform(RollPitchYaw(0.0, 0.0, float(yaw)), [cx, cy, table_z])
    return DrillFit(X_WD, len(part), rms, on_model)
