"""The paper's generic affordances: segment the cloud into objects and give
each one its convex hull, so anything can be planned around or reached for.

Crop to the search region; drop the ground (a plane fitted to the lowest
points); group what is left by proximity; each group large enough becomes
a hull, its points taken relative to their centroid.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform
from scipy.spatial import ConvexHull, QhullError

from drake_director.perception.clouds import (
    FitError,
    check_cloud,
    clusters,
    crop_to_region,
    dominant_plane,
    plane_noise,
    to_o3d,
)

VOXEL = 0.01
MIN_POINTS = 30
MIN_HEIGHT = 0.06
"""An object reaches at least this high [m] above the ground."""
GAP = 0.04
"""Points closer than this [m] belong to the same object."""


@dataclass
class ObjectHull:
    X_WB: RigidTransform
    """At the points' centroid, world-aligned."""
    vertices: np.ndarray
    """Hull vertices in the body frame (N x 3)."""
    points: int
    extent: np.ndarray
    """Axis-aligned size of the hull [m]."""


def fit_object_hulls(points: np.ndarray, *, region: tuple[np.ndarray, np.ndarray] | None = None,
                     max_size: float = 2.5) -> list[ObjectHull]:
    """The objects standing on the ground in ``region`` (low, high world
    corners), largest first. Groups bigger than ``max_size`` (walls) are left
    out. Raises FitError when there is none."""
    points = check_cloud(points)
    points = crop_to_region(points, region, MIN_POINTS)
    points = np.asarray(to_o3d(points).voxel_down_sample(VOXEL).points)
    if len(points) < MIN_POINTS:
        raise FitError(f"only {len(points)} points in the search region; move it over the objects")
    lowest = points[points[:, 2] < np.percentile(points[:, 2], 30)]
    plane, on_plane = dominant_plane(lowest, 0.03)
    height = np.full(len(points), np.inf)
    if abs(plane[2]) > 0.95:  # a horizontal plane under everything: the ground
        plane = plane if plane[2] > 0 else -plane
        cut = max(0.025, 3.0 * plane_noise(lowest, plane, on_plane))
        height = points @ plane[:3] + plane[3]
        keep = height > cut
        points, height = points[keep], height[keep]
    hulls = []
    for index in clusters(points, eps=GAP, min_points=MIN_POINTS):
        group = points[index]
        extent = group.max(axis=0) - group.min(axis=0)
        if np.max(extent) > max_size or np.max(height[index]) < MIN_HEIGHT:
            continue  # a wall, or speckle of the ground's noise
        # Range noise throws single points off the surface; a hull takes its
        # extremes, so those go first.
        _, kept = to_o3d(group).remove_statistical_outlier(nb_neighbors=12, std_ratio=2.0)
        group = group[np.asarray(kept, dtype=int)]
        centroid = group.mean(axis=0)
        local = group - centroid
        try:
            vertices = local[ConvexHull(local).vertices]
        except QhullError:  # flat: a sheet of points has no volume
            continue
        hulls.append(ObjectHull(RigidTransform(centroid), vertices, len(group), extent))
    if not hulls:
        raise FitError("no object stands out from the ground in the search region")
    return hulls
