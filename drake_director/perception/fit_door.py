"""A door and its lever handle from one click on the door.

The click's ray meets the cloud on the door; the plane through the points
around it is the door's face. The face's points connected to the click (the
wall sits in front of a recessed door, the frame's gap separates them) span
the door's width and height. What stands a few centimetres off the face
inside the door is the lever; its far end from the door's middle is the
pivot, and the hinge is on the other side.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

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

VOXEL = 0.01
FRAME_CLEARANCE = 0.03
"""The lever is looked for this far [m] inside the door's sides."""
FACE_TOLERANCE = 0.015
HANDLE_OFF_FACE = (0.025, 0.12)
"""How far [m] in front of the door's face the lever's points lie."""


@dataclass
class DoorFit:
    X_WD: RigidTransform
    """The door affordance's pose: middle of the bottom edge on the face the
    robot sees, x out of it (toward the robot), z up, y along the width
    toward the hinge for a left hinge (as the affordance defines it)."""
    width: float
    height: float
    hinge: str
    handle: np.ndarray
    """The lever's pivot in the world."""
    handle_height: float
    handle_inset: float
    handle_standoff: float
    face_points: int
    handle_points: int


def fit_door(points: np.ndarray, camera: CameraModel, click: tuple[float, float], *,
             handle_length: float = 0.12) -> DoorFit:
    """``handle_length``: the lever's length [m] (the door model's)."""
    points = check_cloud(points)
    seed = seed_from_click(points, camera, click)
    near = points[np.linalg.norm(points - seed, axis=1) < 2.5]
    near = np.asarray(to_o3d(near).voxel_down_sample(VOXEL).points)
    local = near[np.linalg.norm(near - seed, axis=1) < 0.3]
    if len(local) < 30:
        raise FitError("too few points around the click to find the door's face; take a new sweep")
    plane, on_plane = dominant_plane(local, 0.01)
    tolerance = max(FACE_TOLERANCE, 2.5 * plane_noise(local, plane, on_plane))
    normal = plane[:3]
    if (camera.X_WC.translation() @ normal + plane[3]) < 0:
        plane, normal = -plane, -plane[:3]
    if abs(normal[2]) > 0.2:
        raise FitError("the clicked surface is not upright; click on the door itself")
    offset = near @ normal + plane[3]
    face = near[np.abs(offset) < tolerance]
    groups = clusters(face, eps=0.04, min_points=50)
    if not groups:
        raise FitError("no door face at the click; click on the door itself")
    panel = face[min(groups, key=lambda g: np.min(np.linalg.norm(face[g] - seed, axis=1)))]
    if np.min(np.linalg.norm(panel - seed, axis=1)) > 0.05:
        raise FitError("the click is not on a flat face; click on the door itself")
    # Face axes: x out of it, z up (in the face), y = z x x.
    x = normal / np.linalg.norm(normal)
    z = np.array([0.0, 0.0, 1.0]) - x[2] * x
    z /= np.linalg.norm(z)
    y = np.cross(z, x)
    origin = seed - (seed @ x + plane[3]) * x
    uv = np.column_stack([(panel - origin) @ y, (panel - origin) @ z])
    lo, hi = np.percentile(uv, 0.5, axis=0), np.percentile(uv, 99.5, axis=0)
    width, height = hi - lo
    if not (0.5 <= width <= 1.5 and 1.5 <= height <= 2.6):
        raise FitError(f"the face at the click is {width:.2f} x {height:.2f} m, not a door; "
                       "click on the door, not the wall, or place the door by hand")
    # The lever: in front of the face, inside the door's outline (kept clear
    # of the frame, which stands in front of the door too).
    uv_all = np.column_stack([(near - origin) @ y, (near - origin) @ z])
    margin = np.array([FRAME_CLEARANCE, 0.3])
    inside = np.all((uv_all > lo + margin) & (uv_all < hi - margin), axis=1)
    ahead = (offset > HANDLE_OFF_FACE[0]) & (offset < HANDLE_OFF_FACE[1]) & inside
    lever_groups = clusters(near[ahead], eps=0.03, min_points=8) if ahead.sum() >= 8 else []
    if not lever_groups:
        raise FitError("no handle found on the door; look at the door from nearer, or place it by hand")
    lever = near[ahead][lever_groups[0]]
    lv = np.column_stack([(lever - origin) @ y, (lever - origin) @ z])
    centre_u = 0.5 * (lo[0] + hi[0])
    mean_u = lv[:, 0].mean()
    # The pivot: the lever's end away from the door's middle, half the lever's
    # length (the door model's) from its centre; the hinge is across.
    lever_centre = 0.5 * (np.percentile(lv[:, 0], 5) + np.percentile(lv[:, 0], 95))
    half_lever = 0.5 * handle_length
    pivot_u = lever_centre + half_lever if mean_u > centre_u else lever_centre - half_lever
    handle_on_plus_y = mean_u > centre_u
    hinge = "right" if handle_on_plus_y else "left"  # the affordance: a left hinge has the handle on -y
    # Seen from the side and the front, the lever's returns straddle its axis.
    standoff = float(np.median(lever @ x + plane[3]))
    bottom = origin + centre_u * y + lo[1] * z
    handle = origin + pivot_u * y + float(np.median(lv[:, 1])) * z + standoff * x
    X_WD = RigidTransform(RotationMatrix(np.column_stack([x, np.cross(z, x), z])), bottom)
    inset = float(0.5 * width - abs(pivot_u - centre_u))
    return DoorFit(X_WD, float(width), float(height), hinge, handle, float(np.median(lv[:, 1]) - lo[1]),
                   inset, standoff, len(panel), len(lever))
