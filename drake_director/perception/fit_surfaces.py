"""Support surfaces for walking: terrain blocks and stair treads become box
affordances that footstep patterns are placed on.

Crop to the search region; drop the ground (the most populated height);
keep the points whose surface normal is near vertical (horizontal
surfaces); cluster them; each cluster is one top surface: its plane gives the
height, the smallest rectangle around it the extent and heading. The box
reaches down to the ground, as a block or a stair's step does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import open3d as o3d
from pydrake.math import RigidTransform, RotationMatrix
from scipy.spatial import ConvexHull

from drake_director.perception.clouds import FitError, check_cloud, clusters, crop_to_region, to_o3d

VOXEL = 0.01
MAX_TILT_DEG = 15.0
"""Surfaces tilted more than this are not support surfaces."""
MIN_POINTS = 40
MIN_AREA = 0.02
"""Smallest top [m^2] reported (a foot needs about 0.03)."""


@dataclass
class SupportSurface:
    X_WB: RigidTransform
    """Box centre; z along the top's normal, x along the rectangle's long side."""
    size: tuple[float, float, float]
    top_height: float
    """Height [m] of the top above the ground."""
    points: int
    rms: float
    """RMS distance [m] of the top's points from its plane."""


def fit_support_surfaces(points: np.ndarray, *, region: tuple[np.ndarray, np.ndarray] | None = None,
                         ground_z: float | None = None) -> list[SupportSurface]:
    """``region``: (low, high) corners of a world box to search in. Returns the
    surfaces, highest first; raises FitError when there is none."""
    points = check_cloud(points)
    points = crop_to_region(points, region, MIN_POINTS)
    if ground_z is None:  # the ground: the most populated height
        z = points[:, 2]
        counts, edges = np.histogram(z, bins=np.arange(z.min(), z.max() + 0.02, 0.01))
        ground_z = float(edges[np.argmax(counts)] + 0.005)
    # Off the ground first (most of a sweep), then normals on what is left.
    cloud = to_o3d(points[points[:, 2] > ground_z + 0.03]).voxel_down_sample(VOXEL)
    if len(cloud.points) < MIN_POINTS:
        raise FitError("nothing stands on the ground in the search region; take a sweep with the "
                       "blocks in view or place the surfaces by hand")
    cloud.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=0.04, max_nn=30))
    p, n = np.asarray(cloud.points), np.asarray(cloud.normals)
    above = p[np.abs(n[:, 2]) > np.cos(np.radians(MAX_TILT_DEG))]  # horizontal surfaces
    surfaces = []
    for index in clusters(above, eps=0.03, min_points=MIN_POINTS):
        surface = _box_from_top(above[index], ground_z)
        if surface is not None:
            surfaces.append(surface)
    if not surfaces:
        raise FitError("nothing stands on the ground in the search region; take a sweep with the "
                       "blocks in view or place the surfaces by hand")
    return sorted(surfaces, key=lambda s: -s.top_height)


def _box_from_top(top: np.ndarray, ground_z: float) -> SupportSurface | None:
    centre = top.mean(axis=0)
    _, _, vt = np.linalg.svd(top - centre, full_matrices=False)
    normal = vt[2] if vt[2][2] > 0 else -vt[2]
    if normal[2] < np.cos(np.radians(MAX_TILT_DEG)):
        return None
    rms = float(np.sqrt(np.mean(((top - centre) @ normal) ** 2)))
    angle, (lo, hi) = _min_area_rectangle(top[:, :2])
    extent = hi - lo
    if extent[0] * extent[1] < MIN_AREA:
        return None
    if extent[1] > extent[0]:  # x along the long side
        angle, lo, hi = angle + np.pi / 2, np.array([lo[1], -hi[0]]), np.array([hi[1], -lo[0]])
        extent = hi - lo
    c, s = np.cos(angle), np.sin(angle)
    mid = (lo + hi) / 2
    xy = np.array([c * mid[0] - s * mid[1], s * mid[0] + c * mid[1]])
    top_z = float(centre[2] - normal[:2] @ (xy - centre[:2]) / normal[2])  # the plane above xy
    height = top_z - ground_z
    # The top's frame: z its normal, x the long side projected on it.
    x = np.array([c, s, 0.0])
    x = x - (x @ normal) * normal
    x /= np.linalg.norm(x)
    R = RotationMatrix(np.column_stack([x, np.cross(normal, x), normal]))
    X_WB = RigidTransform(R, np.array([xy[0], xy[1], top_z]) - normal * height / 2)
    return SupportSurface(X_WB, (float(extent[0]), float(extent[1]), float(height)), height, len(top), rms)


def _min_area_rectangle(xy: np.ndarray) -> tuple[float, tuple[np.ndarray, np.ndarray]]:
    """The smallest rectangle around 2D points: its angle and its (low, high)
    corners in the frame turned by that angle."""
    hull = xy[ConvexHull(xy).vertices]
    best = None
    for a, b in zip(hull, np.roll(hull, -1, axis=0)):
        angle = float(np.arctan2(b[1] - a[1], b[0] - a[0]))
        c, s = np.cos(angle), np.sin(angle)
        turned = hull @ np.array([[c, -s], [s, c]])  # rows: points in the turned frame
        lo, hi = turned.min(axis=0), turned.max(axis=0)
        area = float(np.prod(hi - lo))
        if best is None or area < best[0]:
            best = (area, angle, lo, hi)
    return best[1], (best[2], best[3])
