"""The paper's valve fit: two clicks on the camera image bracket the valve
(left and right of it, above and below, or at opposite corners: the square
``bracket_box`` makes of them); the LIDAR points inside that square, off
the wall behind it, are fitted with a ring (a torus: the rim's tube about
the wheel's axis).

Steps: crop the cloud to the clicked box; remove the wall (the dominant
plane), keep what stands in front of it; take the cluster nearest the box's
centre ray; a plane and a circle give the first guess, a robust torus fit
the answer. Quality is the share of the rim's circumference that has points
on the fitted torus, and the ring must fill the box the clicks bracket: a
fit from a few stray points, a wall with no valve or a half-hidden rim is
reported as failed, never as a valve.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from scipy.optimize import least_squares

from drake_director.perception.camera_model import CameraModel, bracket_box
from drake_director.perception.clouds import (
    FitError,
    check_cloud,
    clusters,
    crop_to_image_box,
    dominant_plane,
    plane_frame,
    to_o3d,
)


@dataclass
class ValveFit:
    X_WV: RigidTransform
    """Wheel centre; z along the axis toward the sensor, x up."""
    radius: float
    coverage: float
    """Share of 16 sectors of the rim with points on the fitted torus (0..1)."""
    inliers: int
    rms: float
    """Root mean square distance [m] of the inliers from the torus."""


MIN_COVERAGE = 0.6
MIN_FILL, MAX_FILL = 0.5, 1.2
"""The rim's radius over the half size of the clicked box, at the valve."""
VOXEL = 0.008
"""Points are thinned to one per cube this size [m] before fitting."""
MAX_RING_POINTS = 1500
"""At most this many rim points go into the torus fit (evenly taken)."""


def fit_valve(points: np.ndarray, camera: CameraModel, click_a: tuple[float, float],
              click_b: tuple[float, float], *, tube_radius: float = 0.015,
              radius_range: tuple[float, float] = (0.06, 0.5), min_coverage: float = MIN_COVERAGE
              ) -> ValveFit:
    """Raises FitError with what to do when no valve is found inside the box."""
    points = check_cloud(points)
    box = crop_to_image_box(points, camera, click_a, click_b)
    box = np.asarray(to_o3d(box).voxel_down_sample(VOXEL).points)
    if len(box) < 30:
        raise FitError(f"only {len(box)} LIDAR points fall inside the clicked box; click two points "
                       "on either side of the valve, or take a new sweep")
    sensor = camera.X_WC.translation()
    front = box
    plane, on_plane = dominant_plane(box, 0.015)
    if on_plane.mean() > 0.3:  # a wall behind the valve: keep what stands off it toward us
        offset = box @ plane[:3] + plane[3]
        toward = np.sign(sensor @ plane[:3] + plane[3])
        front = box[(toward * offset > 0.03) & (toward * offset < 0.5)]
    if len(front) < 20:
        raise FitError("nothing stands in front of the wall inside the clicked box; "
                       "click on either side of the valve itself")
    found = clusters(front, eps=0.05, min_points=8)
    if not found:
        raise FitError("the points in the box form no object; take a new sweep or click closer around the valve")
    o, d = camera.pixel_to_ray(*np.mean([click_a, click_b], axis=0))

    def distance_to_ray(idx):
        q = front[idx].mean(axis=0) - o
        return np.linalg.norm(q - (q @ d) * d)

    candidates = [c for c in found[:4] if len(c) >= 0.2 * len(found[0])]
    part = front[min(candidates, key=distance_to_ray)]

    # First guess: the cluster's plane, its centroid in that plane (hub,
    # spokes and rim are all symmetric about the axis) and the rim as the
    # densest ring of in-plane distances (the rim has far more points per
    # centimetre of radius than the spokes); then circle refits on the rim.
    mean = part.mean(axis=0)
    _, _, vt = np.linalg.svd(part - mean, full_matrices=False)
    n = vt[2] if (sensor - mean) @ vt[2] > 0 else -vt[2]
    c = mean
    rho = np.linalg.norm(_in_plane(part - c, n), axis=1)
    counts, edges = np.histogram(rho, bins=np.arange(0.0, radius_range[1] + 0.01, 0.01))
    R = float(edges[np.argmax(counts)] + 0.005)
    for _ in range(3):
        rho = np.linalg.norm(_in_plane(part - c, n), axis=1)
        ring = part[np.abs(rho - R) < 0.03]
        if len(ring) < 10:
            raise FitError("no ring shape among the points in the box; click on either side of the valve")
        c, R = _circle_in_plane(ring, c, n)
    part = ring[:: max(1, len(ring) // MAX_RING_POINTS)]
    c, n, R = _torus_fit(part, c, n, R, tube_radius)
    if not radius_range[0] <= R <= radius_range[1]:
        raise FitError(f"the object in the box is not a valve: its rim radius would be {R:.2f} m "
                       f"(expected {radius_range[0]:.2f}..{radius_range[1]:.2f})")
    residual = _torus_residual(part, c, n, R, tube_radius)
    inlier = np.abs(residual) < 0.01
    coverage = _coverage(part[inlier], c, n)
    if (sensor - c) @ n < 0:
        n = -n
    # The clicks bracket the valve: a ring much smaller than the box is a
    # fit to part of it (a half-hidden rim, spokes), not the valve.
    lo, hi = bracket_box(click_a, click_b)
    half_box_px = 0.5 * float(hi[0] - lo[0])
    _, depth = camera.project(c[None, :])
    box_radius = half_box_px * float(depth[0]) / (0.5 * (camera.fx + camera.fy))
    if not MIN_FILL * box_radius <= R <= MAX_FILL * box_radius:
        raise FitError(f"the fitted ring (radius {R:.2f} m) does not fill the clicked box (half size "
                       f"{box_radius:.2f} m there); click just outside the rim on either side, "
                       "or place the valve by hand")
    X_WV = RigidTransform(RotationMatrix(plane_frame(n)), c)
    fit = ValveFit(X_WV, float(R), coverage, int(inlier.sum()),
                   float(np.sqrt(np.mean(residual[inlier] ** 2))) if inlier.any() else float("inf"))
    if coverage < min_coverage:
        raise FitError(f"only {coverage:.0%} of a rim was found (at least {min_coverage:.0%} needed); "
                       "take a sweep from where the whole valve is visible, or place the valve by hand")
    return fit


def valve_clicks(points: np.ndarray, camera: CameraModel, *, max_depth: float = 5.0,
                 radius_range: tuple[float, float] = (0.06, 0.5)) -> tuple[tuple[float, float], tuple[float, float]]:
    """Where an operator would click to bracket the valve, found without one
    (the automatic fit): in the camera's view, the large planes (floor,
    wall) are removed; what stands a few centimetres to half a metre in
    front of a wall and forms a flat, round object of a valve's size is the
    candidate, the one nearest the image centre if several. Raises FitError
    when nothing in view looks like a valve."""
    points = check_cloud(points)
    uv, z = camera.project(points)
    seen = (z > 0.1) & (z < max_depth) & (uv[:, 0] >= 0) & (uv[:, 0] < camera.width) \
        & (uv[:, 1] >= 0) & (uv[:, 1] < camera.height)
    rest = np.asarray(to_o3d(points[seen]).voxel_down_sample(VOXEL).points)
    if len(rest) < 100:
        raise FitError(f"only {len(rest)} LIDAR points in the camera's view; take a sweep facing the valve")
    sensor = camera.X_WC.translation()
    walls = []
    seen_count = len(rest)
    for _ in range(3):  # floor and wall(s): planes holding a large share of all that is seen
        if len(rest) < 0.15 * seen_count:
            break
        plane, on = dominant_plane(rest, 0.02)
        if on.sum() < 0.15 * seen_count:
            break
        if np.linalg.norm(np.ptp(rest[on], axis=0)) < 2.0 * radius_range[1] + 0.2:
            break  # a plane no wider than a valve is an object's face (the valve's own), not a wall
        if abs(plane[2]) < 0.3:
            walls.append(plane * np.sign(sensor @ plane[:3] + plane[3]))  # positive toward the sensor
        rest = rest[~on]
    if not walls:
        raise FitError("no wall in the camera's view; face the valve's wall, or click on either side "
                       "of the valve")
    offsets = np.stack([rest @ w[:3] + w[3] for w in walls], axis=1)
    front = rest[np.any((offsets > 0.03) & (offsets < 0.5), axis=1)]
    candidates = []
    for idx in clusters(front, eps=0.05, min_points=30)[:8]:
        part = front[idx]
        mean = part.mean(axis=0)
        spread = np.linalg.svd(part - mean, compute_uv=False) / np.sqrt(len(part))
        rim = np.sqrt(2.0) * spread[0]  # a ring's standard deviation along a diameter is R / sqrt(2)
        if not radius_range[0] <= rim <= radius_range[1]:
            continue
        if spread[2] > 0.35 * spread[1] or spread[1] < 0.6 * spread[0]:
            continue  # not flat and round
        uv, depth = camera.project(mean[None, :])
        u, v = uv[0]
        candidates.append((float(np.hypot(u - camera.cx, v - camera.cy)), float(u), float(v), float(depth[0]), rim))
    if not candidates:
        raise FitError("nothing in front of the wall looks like a valve; click on either side of it")
    # A square in the image, not in the valve's plane: the fit checks that the
    # ring fills the clicked box as seen, and a wheel seen obliquely is narrower.
    _, u, v, depth, rim = min(candidates)
    half = 1.15 * rim * 0.5 * (camera.fx + camera.fy) / depth
    clamp = (lambda x, n: float(np.clip(x, 0.0, n - 1.0)))
    return ((clamp(u - half, camera.width), clamp(v - half, camera.height)),
            (clamp(u + half, camera.width), clamp(v + half, camera.height)))


def fit_valve_automatically(points: np.ndarray, camera: CameraModel, **kwargs) -> tuple[ValveFit, tuple]:
    """The fit from the clicks valve_clicks finds; returns the fit and them."""
    clicks = valve_clicks(points, camera)
    return fit_valve(points, camera, *clicks, **kwargs), clicks


def _in_plane(q: np.ndarray, n: np.ndarray) -> np.ndarray:
    return q - np.outer(q @ n, n)


def _circle_in_plane(points: np.ndarray, origin: np.ndarray, n: np.ndarray) -> tuple[np.ndarray, float]:
    """Algebraic (Kasa) circle fit of the points projected on the plane."""
    R_WP = plane_frame(n)
    uv = (points - origin) @ R_WP[:, :2]
    A = np.column_stack([2 * uv, np.ones(len(uv))])
    b = np.sum(uv ** 2, axis=1)
    (u0, v0, k), *_ = np.linalg.lstsq(A, b, rcond=None)
    radius = float(np.sqrt(max(k + u0 ** 2 + v0 ** 2, 1e-12)))
    return origin + R_WP[:, 0] * u0 + R_WP[:, 1] * v0, radius


def _torus_residual(points, c, n, R, r):
    q = points - c
    h = q @ n
    rho = np.linalg.norm(q - np.outer(h, n), axis=1)
    return np.sqrt((rho - R) ** 2 + h ** 2) - r


def _torus_fit(points, c0, n0, R0, r):
    """Robust least squares of the points' distances to a torus (centre c,
    unit axis n, radius R, tube r), with the analytic Jacobian."""
    R_WP = plane_frame(n0)
    e = R_WP[:, :2]

    def unpack(x):
        m = n0 + e @ x[3:5]
        return c0 + x[:3], m / np.linalg.norm(m), x[5], np.linalg.norm(m)

    def parts(x):
        c, n, R, norm_m = unpack(x)
        q = points - c
        h = q @ n
        rho = np.maximum(np.linalg.norm(q - np.outer(h, n), axis=1), 1e-9)
        D = np.maximum(np.sqrt((rho - R) ** 2 + h ** 2), 1e-9)
        return c, n, R, norm_m, q, h, rho, D

    def residual(x):
        *_, D = parts(x)
        return D - r

    def jacobian(x):
        c, n, R, norm_m, q, h, rho, D = parts(x)
        w_hat = (q - np.outer(h, n)) / rho[:, None]
        J = np.empty((len(points), 6))
        J[:, :3] = -(((rho - R) / D)[:, None] * w_hat + (h / D)[:, None] * n)
        dn = (np.eye(3) - np.outer(n, n)) @ e / norm_m   # dn/d(x3, x4)
        J[:, 3:5] = ((h * R / (rho * D))[:, None] * q) @ dn
        J[:, 5] = -(rho - R) / D
        return J

    result = least_squares(residual, np.array([0, 0, 0, 0, 0, R0], dtype=float), jac=jacobian,
                           loss="soft_l1", f_scale=0.005, max_nfev=100)
    c, n, R, _ = unpack(result.x)
    return c, n, R


def _coverage(points: np.ndarray, c: np.ndarray, n: np.ndarray, sectors: int = 16) -> float:
    if len(points) == 0:
        return 0.0
    R_WP = plane_frame(n)
    uv = (points - c) @ R_WP[:, :2]
    angle = np.arctan2(uv[:, 1], uv[:, 0])
    hit = np.unique(np.floor((angle + np.pi) / (2 * np.pi) * sectors).astype(int) % sectors)
    return len(hit) / sectors
