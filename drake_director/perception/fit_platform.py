"""The paper's platform-edge fit (its Algorithm 1), for stepping off a
vehicle's running board: the robot stands on the platform facing its edge.

1. the stance frame (between the feet; z normal to the platform, x toward
   the edge within 45 degrees);
2. remove the ground with a planar model;
3. crop to a 1 x 1 x 0.1 m box in the stance frame;
4. bin the points across the stance y axis and keep each bin's farthest
   point along x: the edge candidates. The scan lines run toward the edge,
   so the last return of a line falls short of the edge by up to one point
   spacing: half the local spacing is added back;
5. RANSAC a line through the candidates;
6. project it onto the platform plane; the affordance frame is its
   midpoint, x into the platform, y along the edge, z up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from drake_director.perception.clouds import FitError, check_cloud, dominant_plane


@dataclass
class PlatformFit:
    X_WP: RigidTransform
    """Middle of the visible edge on the top surface; x into the platform, z up."""
    edge_length: float
    """Length [m] of the edge the inliers span."""
    inliers: int
    candidates: int
    rms: float
    height: float | None = None
    """The top's height [m] above the ground in front of the edge (None: no ground in the sweep)."""


MIN_INLIERS = 8
MIN_INLIER_FRACTION = 0.5


def fit_platform(points: np.ndarray, X_WF: RigidTransform, *, crop=(1.0, 1.0, 0.1), bin_width: float = 0.02,
                 line_tolerance: float = 0.01, seed: int = 0) -> PlatformFit:
    """``X_WF``: the stance frame. Raises FitError saying what to do when no edge is found."""
    points = check_cloud(points)
    half = np.asarray(crop) / 2
    # Only the column above and below the crop box matters (the ground
    # removal is cheaper on it); then the ground goes, then the crop itself.
    p_F = (points - X_WF.translation()) @ X_WF.rotation().matrix()
    column = (np.abs(p_F[:, 0]) <= half[0]) & (np.abs(p_F[:, 1]) <= half[1]) & (p_F[:, 2] <= half[2])
    p_F, ground = _remove_ground(p_F[column])
    p_F = p_F[np.abs(p_F[:, 2]) <= half[2]]
    if len(p_F) < 20:
        raise FitError(f"only {len(p_F)} points on the platform within {crop[0]:.1f} m of the stance; "
                       "take a LIDAR sweep with the head looking at the edge")
    # Edge candidates: per bin across y, the farthest point along x.
    bins = np.floor(p_F[:, 1] / bin_width).astype(int)
    order = np.lexsort((p_F[:, 0], bins))
    sorted_bins = bins[order]
    last = np.flatnonzero(np.r_[sorted_bins[1:] != sorted_bins[:-1], True])
    first = np.r_[0, last[:-1] + 1]
    edge = []
    for a, b in zip(first, last):
        if b - a < 2:
            continue  # a lone return says nothing about where the surface ends
        xs = p_F[order[a:b + 1], 0]
        gaps = np.diff(xs[-4:])
        edge.append([xs[-1] + 0.5 * float(np.median(gaps)), p_F[order[b], 1]])
    edge = np.array(edge)
    if len(edge) < MIN_INLIERS:
        raise FitError(f"only {len(edge)} edge candidates; the edge must lie within "
                       f"{half[0]:.1f} m ahead of the stance and be seen by the LIDAR")
    direction, point, inlier = _ransac_line(edge, line_tolerance, seed)
    if inlier.sum() < MIN_INLIERS or inlier.mean() < MIN_INLIER_FRACTION:
        raise FitError(f"no straight edge: {inlier.sum()} of {len(edge)} candidates on the best line; "
                       "check the stance frame faces the edge, or place the platform by hand")
    if abs(direction[1]) < np.cos(np.radians(45)):
        raise FitError("the edge found runs toward the robot, not across its path; "
                       "turn the robot to face the edge (within 45 degrees)")
    if direction[1] < 0:
        direction = -direction
    if np.median(edge[inlier][:, 0]) > half[0] - 2 * bin_width:
        raise FitError("the surface runs on past the crop box: no edge within "
                       f"{half[0]:.1f} m ahead of the stance; step closer to the edge")
    along = (edge[inlier] - point) @ direction
    mid = point + 0.5 * (along.min() + along.max()) * direction
    surface = float(np.median(p_F[:, 2]))  # the platform plane, in the stance frame
    x_F = np.array([-direction[1], direction[0], 0.0])  # across the edge...
    if x_F[0] > 0:
        x_F = -x_F                                       # ...pointing back into the platform
    z_F = np.array([0.0, 0.0, 1.0])
    y_F = np.cross(z_F, x_F)                             # z up (x along the edge would turn it down)
    R_FP = RotationMatrix(np.column_stack([x_F, y_F, z_F]))
    X_WP = X_WF @ RigidTransform(R_FP, [mid[0], mid[1], surface])
    height = None if ground is None else float(surface - (-(ground[3] + ground[:2] @ mid) / ground[2]))
    normal = np.array([-direction[1], direction[0]])
    rms = float(np.sqrt(np.mean(((edge[inlier] - point) @ normal) ** 2)))
    return PlatformFit(X_WP, float(along.max() - along.min()), int(inlier.sum()), len(edge), rms, height)


def _remove_ground(p_F: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """Drops the points on the ground plane below the platform (a plane fitted
    to what lies well below the stance, stance frame), keeping the rest; and
    that plane (a, b, c, d: a x + b y + c z + d = 0), None when too little is seen."""
    points = p_F
    below = points[points[:, 2] < -0.1]
    if len(below) < 100:
        return points, None
    plane, _ = dominant_plane(below, 0.02)
    distance = np.abs(points @ plane[:3] + plane[3])
    return points[distance > 0.03], np.asarray(plane, dtype=float)


def _ransac_line(points: np.ndarray, tolerance: float, seed: int, iterations: int = 200):
    rng = np.random.default_rng(seed)
    best = None
    for _ in range(iterations):
        i, j = rng.choice(len(points), 2, replace=False)
        d = points[j] - points[i]
        if np.linalg.norm(d) < 1e-6:
            continue
        d /= np.linalg.norm(d)
        normal = np.array([-d[1], d[0]])
        inlier = np.abs((points - points[i]) @ normal) < tolerance
        if best is None or inlier.sum() > best.sum():
            best = inlier
    # Refine by least squares on the inliers.
    fit = points[best]
    centre = fit.mean(axis=0)
    _, _, vt = np.linalg.svd(fit - centre, full_matrices=False)
    direction = vt[0]
    normal = np.array([-direction[1], direction[0]])
    inlier = np.abs((points - centre) @ normal) < tolerance
    return direction, centre, inlier
