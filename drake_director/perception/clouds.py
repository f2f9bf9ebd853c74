"""Point cloud steps the fits share: image-box crops, planes, clusters."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import open3d as o3d
from scipy.spatial import cKDTree

from drake_director.core.fitting import FitError
from drake_director.perception.camera_model import CameraModel, bracket_box

__all__ = ["BRACKETS", "FitError", "bracket_clicks", "check_cloud", "clusters", "crop_to_image_box", "crop_to_region",
           "dominant_plane", "floor_below", "plane_frame", "plane_noise", "seed_from_click", "to_o3d", "WallAtClick",
           "wall_at_click"]


def to_o3d(points: np.ndarray) -> o3d.geometry.PointCloud:
    cloud = o3d.geometry.PointCloud()
    cloud.points = o3d.utility.Vector3dVector(np.asarray(points, dtype=float))
    return cloud


def check_cloud(points: np.ndarray, minimum: int = 50) -> np.ndarray:
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3:
        raise FitError(f"expected an N x 3 point cloud, got shape {points.shape}")
    finite = np.isfinite(points)
    if not finite.all():
        points = points[finite.all(axis=1)]
    if len(points) < minimum:
        raise FitError(f"the point cloud has {len(points)} points (at least {minimum} needed); "
                       "take a LIDAR sweep first")
    return points


def crop_to_image_box(points: np.ndarray, camera: CameraModel, a: tuple[float, float],
                      b: tuple[float, float], margin: float = 0.1, max_depth: float = 8.0) -> np.ndarray:
    """Points whose projection falls in the square two clicks bracket
    (``bracket_box``, grown by ``margin`` of its size), in front of the camera."""
    for u, v in (a, b):
        camera.pixel_to_ray(u, v)  # raises for a click outside the image
    lo, hi = bracket_box(a, b)
    grow = margin * (hi - lo) + 2.0
    lo, hi = lo - grow, hi + grow
    uv, z = camera.project(points)
    u, v = uv[:, 0], uv[:, 1]
    keep = (z > 0.05) & (z < max_depth) & (u >= lo[0]) & (u <= hi[0]) & (v >= lo[1]) & (v <= hi[1])
    return points[keep]


BRACKETS = ("corners", "left_right", "top_bottom")
"""The ways an operator brackets a round object with two clicks."""


def bracket_clicks(camera: CameraModel, centre: np.ndarray, normal: np.ndarray, half_size: float,
                   how: str = "corners") -> tuple[tuple[float, float], tuple[float, float]]:
    """Two clicks about a round object of radius ``half_size`` (centre, and
    the normal of its plane), as an operator brackets it in the image: at
    opposite corners of the square about it in its plane (``corners``: the
    inverse of crop_to_image_box), or level with its centre just left and
    right of its outline as seen (``left_right``), or straight above and
    below it (``top_bottom``). Kept inside the image."""
    if how not in BRACKETS:
        raise ValueError(f"bracket '{how}' is not one of {', '.join(BRACKETS)}")
    R = plane_frame(np.asarray(normal, dtype=float))
    if how == "corners":
        diagonal = half_size * (R[:, 0] + R[:, 1])
        uv, _ = camera.project(np.array([centre + diagonal, centre - diagonal]))
    else:
        # The outline as seen: the object's rim projected, its extremes along u or v.
        angles = np.linspace(0.0, 2.0 * np.pi, 360, endpoint=False)
        rim = centre + half_size * (np.outer(np.cos(angles), R[:, 0]) + np.outer(np.sin(angles), R[:, 1]))
        outline, _ = camera.project(rim)
        (uc, vc), = camera.project(np.asarray(centre, dtype=float)[None, :])[0]
        axis = 0 if how == "left_right" else 1
        low, high = outline[:, axis].min(), outline[:, axis].max()
        uv = np.array([[low, vc], [high, vc]]) if axis == 0 else np.array([[uc, low], [uc, high]])
    uv = np.clip(uv, 0, [camera.width - 1, camera.height - 1])
    return (float(uv[0, 0]), float(uv[0, 1])), (float(uv[1, 0]), float(uv[1, 1]))


def seed_from_click(points: np.ndarray, camera: CameraModel, click: tuple[float, float],
                    radius: float = 0.02) -> np.ndarray:
    """The first cloud point along a click's ray (within ``radius`` of it)."""
    origin, direction = camera.pixel_to_ray(*click)
    q = points - origin
    along = q @ direction
    off = np.linalg.norm(q - np.outer(along, direction), axis=1)
    hit = np.flatnonzero((off < radius + 0.01 * along) & (along > 0.1))
    if len(hit) == 0:
        raise FitError("the click's ray meets no LIDAR point; click on the object itself, "
                       "or take a new sweep")
    return points[hit[np.argmin(along[hit])]]


def crop_to_region(points: np.ndarray, region: tuple[np.ndarray, np.ndarray] | None,
                   minimum: int) -> np.ndarray:
    """The points inside a world box (low, high corners); None: all of them."""
    if region is None:
        return points
    low, high = np.asarray(region[0], dtype=float), np.asarray(region[1], dtype=float)
    inside = points[np.all((points >= low) & (points <= high), axis=1)]
    if len(inside) < minimum:
        raise FitError(f"only {len(inside)} points in the search region; move the region over the "
                       "objects or take a new sweep")
    return inside


def dominant_plane(points: np.ndarray, distance: float = 0.01, iterations: int = 200,
                   seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(a, b, c, d) with unit normal (ax + by + cz + d = 0) and the inlier mask."""
    o3d.utility.random.seed(seed)
    model, inliers = to_o3d(points).segment_plane(distance, 3, iterations)
    plane = np.asarray(model, dtype=float)
    plane /= np.linalg.norm(plane[:3])
    mask = np.zeros(len(points), dtype=bool)
    mask[np.asarray(inliers, dtype=int)] = True
    return plane, mask


def plane_noise(points: np.ndarray, plane: np.ndarray, inliers: np.ndarray) -> float:
    """A robust estimate [m] of the sensor's scatter about a fitted plane
    (1.4826 x the median absolute distance of its inliers): cuts "off the
    plane" at a few of these, so noisy sweeps do not leave plane points behind."""
    distance = points[inliers] @ plane[:3] + plane[3]
    return float(1.4826 * np.median(np.abs(distance - np.median(distance)))) if len(distance) else 0.0


def clusters(points: np.ndarray, eps: float, min_points: int = 10) -> list[np.ndarray]:
    """Index arrays of the connected groups of points (gaps under ``eps``)
    with at least ``min_points`` each, largest first. DBSCAN links a cloud
    thinned to eps / 2 (its cost grows with the neighbours per point); every
    point then joins the group of its nearest thinned point."""
    if len(points) == 0:
        return []
    coarse = np.asarray(to_o3d(points).voxel_down_sample(eps / 2).points)
    labels = np.asarray(to_o3d(coarse).cluster_dbscan(eps, 3, print_progress=False))
    if len(labels) == 0 or labels.max() < 0:
        return []
    _, nearest = cKDTree(coarse).query(points)
    fine = labels[nearest]
    found = [np.flatnonzero(fine == k) for k in range(labels.max() + 1)]
    return sorted((f for f in found if len(f) >= min_points), key=len, reverse=True)


def plane_frame(normal: np.ndarray, up: np.ndarray = np.array([0.0, 0.0, 1.0])) -> np.ndarray:
    """Rotation (columns x, y, z) with z = normal and x as close to ``up`` as it can be."""
    z = normal / np.linalg.norm(normal)
    x = up - (up @ z) * z
    if np.linalg.norm(x) < 1e-6:  # facing straight up or down: any x
        x = np.array([1.0, 0.0, 0.0]) - z[0] * z
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def floor_below(points: np.ndarray, where: np.ndarray, plane: np.ndarray, what: str) -> float:
    """The floor's height in front of a wall (``plane``, its normal toward
    the sensor) near ``where`` on it: the lowest level of the points there
    (what a wall object's stance frames stand on)."""
    ahead = points @ plane[:3] + plane[3]
    horizontal = np.linalg.norm((points - where)[:, :2], axis=1)
    low = points[(ahead > 0.1) & (horizontal < 2.0) & (points[:, 2] < where[2] - 0.4)]
    if len(low) < 30:
        raise FitError(f"no floor seen in front of {what} (its height is measured from it); "
                       "take a new sweep with the head lowered")
    return float(np.percentile(low[:, 2], 10))


@dataclass
class WallAtClick:
    """A wall face around a click (a wall object's fit starts here): the
    click's point, the thinned points around it, the face's plane (its
    normal toward the sensor), the sensor's scatter about it, and the face's
    axes (x out of it, z up, y = z x x) with the click's foot on it."""

    seed: np.ndarray
    local: np.ndarray
    plane: np.ndarray
    noise: float
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    origin: np.ndarray

    def offset(self, p: np.ndarray) -> np.ndarray:
        """How far points stand in front of the face [m]."""
        return p @ self.plane[:3] + self.plane[3]

    def in_face(self, p: np.ndarray) -> np.ndarray:
        """Points' (y, z) in the face, from the click's foot."""
        return np.column_stack([(p - self.origin) @ self.y, (p - self.origin) @ self.z])

    def object_at_click(self, off_face: tuple[float, float], *, eps: float, min_points: int, near: float,
                        nothing: str) -> np.ndarray:
        """The largest group of points standing ``off_face`` (m, in front of
        the face, past 4 times the sensor's scatter) that comes within
        ``near`` of the click's foot: the object clicked on. FitError
        ``nothing`` when none does."""
        offset = self.offset(self.local)
        ahead = self.local[(offset > max(off_face[0], 4.0 * self.noise)) & (offset < off_face[1])]
        groups = clusters(ahead, eps=eps, min_points=min_points) if len(ahead) >= min_points else []
        found = [ahead[g] for g in groups if np.min(np.linalg.norm(self.in_face(ahead[g]), axis=1)) < near]
        if not found:
            raise FitError(nothing)
        return max(found, key=len)


def wall_at_click(points: np.ndarray, camera: CameraModel, click: tuple[float, float], *, voxel: float,
                  search: float, distance: float, what: str) -> WallAtClick:
    """The wall face at a click on ``what`` (an object on it), fitted on the
    points within ``search`` of the click's, thinned to ``voxel``."""
    seed = seed_from_click(points, camera, click)
    near = points[np.linalg.norm(points - seed, axis=1) < search + 0.1]
    near = np.asarray(to_o3d(near).voxel_down_sample(voxel).points)
    local = near[np.linalg.norm(near - seed, axis=1) < search]
    if len(local) < 50:
        raise FitError("too few points around the click to find the wall's face; take a new sweep")
    plane, on_plane = dominant_plane(local, distance)
    if (camera.X_WC.translation() @ plane[:3] + plane[3]) < 0:
        plane = -plane
    if abs(plane[2]) > 0.2:
        raise FitError(f"the clicked surface is not upright; click on {what}")
    x = plane[:3] / np.linalg.norm(plane[:3])
    z = np.array([0.0, 0.0, 1.0]) - x[2] * x
    z /= np.linalg.norm(z)
    origin = seed - (seed @ x + plane[3]) * x
    return WallAtClick(seed, local, plane, plane_noise(local, plane, on_plane), x, np.cross(z, x), z, origin)
