"""The two-click valve fit on randomized scenes, the camera model behind the
clicks, the LIDAR sweep it fits to, and the failures it must report."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from drake_director.perception.camera_model import CameraModel
from drake_director.perception.clouds import BRACKETS, FitError, bracket_clicks
from drake_director.perception.fit_valve import fit_valve
from drake_director.perception.lidar import SpinningLidar
from drake_director.experiments.fit_trials import run_trials
from drake_director.experiments.valve_scene import random_valve_scene, sweep
from drake_director.config.sensor_settings import CameraSettings, LidarSettings

TRIALS = [20, pytest.param(40, marks=pytest.mark.long)]
"""Scenes: the first 20 in the default suite, all 40 with `-m long`."""
POSITION_TOLERANCE = 0.01
ANGLE_TOLERANCE_DEG = 2.0


def valve_error(fit, scene) -> tuple[float, float]:
    position = float(np.linalg.norm(fit.X_WV.translation() - scene.centre))
    angle = math.degrees(math.acos(np.clip(fit.X_WV.rotation().col(2) @ scene.axis, -1.0, 1.0)))
    return position, angle


@pytest.mark.parametrize("trials", TRIALS)
def test_the_valve_is_fitted_within_a_centimetre_and_two_degrees_in_95_percent_of_random_scenes(trials):
    results = run_trials("valve", trials)
    report = [f"trial {k}: {r.message or r.errors}" for k, r in enumerate(results) if not r.ok]
    assert sum(r.ok for r in results) >= 0.95 * trials, "\n".join(report)


@pytest.fixture(scope="module")
def scene_and_cloud():
    rng = np.random.default_rng(7)
    scene = random_valve_scene(rng)
    return scene, sweep(scene, LidarSettings(seed=1)), scene.clicks(rng)


def test_bad_input_is_a_clear_failure_never_a_wrong_pose(scene_and_cloud):
    scene, points, (a, b) = scene_and_cloud
    with pytest.raises(FitError, match="take a LIDAR sweep"):
        fit_valve(np.zeros((0, 3)), scene.camera, a, b)
    with pytest.raises(FitError, match="take a LIDAR sweep"):
        fit_valve(points[:10], scene.camera, a, b)
    with pytest.raises(FitError, match="N x 3"):
        fit_valve(points[:, :2], scene.camera, a, b)
    with pytest.raises(ValueError, match="outside the 640 x 480 image"):
        fit_valve(points, scene.camera, (-50.0, 10.0), b)
    # Clicks on bare wall beside the valve: nothing stands in front of it.
    uv, _ = scene.camera.project(np.array([scene.centre]))
    side = 1 if uv[0, 0] < scene.camera.width / 2 else -1
    u0 = uv[0, 0] + side * 170
    with pytest.raises(FitError, match="in front of the wall|form no object|no ring shape|does not fill"):
        fit_valve(points, scene.camera, (u0 - 25, uv[0, 1] - 25), (u0 + 25, uv[0, 1] + 25))
    # Half or three quarters of the rim hidden: too little of a ring to stand behind.
    R = scene.camera.X_WC.rotation().matrix()
    lateral, vertical = (points - scene.centre) @ R[:, 0], (points - scene.centre) @ R[:, 1]
    near = np.linalg.norm(points - scene.centre, axis=1) < 0.3
    for hidden in (lateral < 0.02, (lateral < 0.02) | (vertical < 0.02)):
        with pytest.raises(FitError, match="does not fill the clicked box|of a rim was found"):
            fit_valve(points[~(near & hidden)], scene.camera, a, b)
    # A box far larger than the valve is not a bracket of it either.
    centre_px, _ = scene.camera.project(np.array([scene.centre]))
    u, v = centre_px[0]
    with pytest.raises(FitError, match="does not fill the clicked box"):
        fit_valve(points, scene.camera, (max(u - 220, 0), max(v - 220, 0)), (min(u + 220, 639), min(v + 220, 479)))
    # The same cloud and clicks, whole, fit fine: the failures were the inputs'.
    fit = fit_valve(points, scene.camera, a, b)
    position, angle = valve_error(fit, scene)
    assert position <= POSITION_TOLERANCE and angle <= ANGLE_TOLERANCE_DEG
    # The ring affordance's convention: z along the axis toward the sensor, x up.
    assert fit.X_WV.rotation().col(2) @ (scene.X_WS.translation() - fit.X_WV.translation()) > 0
    assert fit.X_WV.rotation().col(0)[2] > 0.9


def test_a_click_becomes_the_ray_through_what_was_clicked():
    X_WC = RigidTransform(RollPitchYaw(-1.9, 0.1, -1.4), [0.2, -0.1, 1.6])
    camera = CameraModel.from_settings(CameraSettings(), X_WC)
    rng = np.random.default_rng(3)
    targets = X_WC @ np.vstack([rng.uniform(-1, 1, 30), rng.uniform(-0.7, 0.7, 30), rng.uniform(0.5, 5, 30)])
    uv, depth = camera.project(targets.T)
    assert np.all(depth > 0)
    for (u, v), p in zip(uv, targets.T):
        if not (0 <= u < 640 and 0 <= v < 480):
            continue
        origin, direction = camera.pixel_to_ray(u, v)
        assert abs(np.linalg.norm(direction) - 1) < 1e-12
        q = p - origin
        assert np.linalg.norm(q - (q @ direction) * direction) < 1e-9  # the point is on the ray
    # The image centre looks along the optical axis.
    _, d = camera.pixel_to_ray(camera.cx, camera.cy)
    np.testing.assert_allclose(d, X_WC.rotation().col(2), atol=1e-12)


def test_sweeps_cover_half_a_turn_and_interleave_and_returns_lie_on_the_surfaces(scene_and_cloud):
    scene, _, _ = scene_and_cloud
    settings = LidarSettings(range_noise=0.0, dropout=0.0)
    lidar = SpinningLidar(settings, scene.world)
    assert abs(settings.sweep_duration - 6.0125) < 1e-9
    lines = int(math.ceil(settings.lines_per_sweep))
    # Lines are taken every 1/40 s; the second sweep's lines are those after its start.
    first = settings.spin_rate * np.arange(lines) / settings.line_rate
    second = settings.spin_rate * np.arange(lines, 2 * lines) / settings.line_rate
    step = settings.spin_rate / settings.line_rate
    # The next sweep's planes (mod pi: a plane and its half-turn are the same
    # plane) fall half way between this one's.
    offset = np.mod(second - first[0], math.pi) / step
    np.testing.assert_allclose(np.mod(offset, 1.0), 0.5, atol=1e-6)
    points = lidar.sweep(scene.X_WS, scene.poses)
    assert len(points) > 50_000
    ground = np.abs(points[:, 2]) < 1e-4
    wall = np.abs((points - scene.centre) @ scene.wall_normal - (-0.1)) < 1e-4  # mount 0.1 behind the wheel
    assert ground.mean() > 0.3 and wall.sum() > 5_000
    noisy = SpinningLidar(LidarSettings(range_noise=0.01, dropout=0.2, seed=4), scene.world)
    sparse = noisy.sweep(scene.X_WS, scene.poses)
    assert 0.75 < len(sparse) / len(points) < 0.85  # a fifth dropped
    on_ground = sparse[np.abs(sparse[:, 2]) < 0.05]
    assert 0.003 < np.std(on_ground[:, 2]) < 0.02  # range noise shows up as scatter


def test_the_automatic_fit_finds_the_valve_without_clicks_in_random_scenes():
    from drake_director.perception.fit_valve import fit_valve_automatically
    rng = np.random.default_rng(31)
    failures = []
    for k in range(12):
        scene = random_valve_scene(rng)
        points = sweep(scene, LidarSettings(seed=k, range_noise=0.003 + 0.005 * rng.random()))
        try:
            fit, clicks = fit_valve_automatically(points, scene.camera)
        except FitError as error:
            failures.append(f"scene {k}: {error}")
            continue
        position, angle = valve_error(fit, scene)
        if position > POSITION_TOLERANCE or angle > ANGLE_TOLERANCE_DEG:
            failures.append(f"scene {k}: off by {position * 1e3:.1f} mm, {angle:.2f} deg")
        # Its clicks bracket the valve's image as an operator's would.
        uv, _ = scene.camera.project(np.array([scene.centre]))
        u, v = uv[0]
        assert min(clicks[0][0], clicks[1][0]) < u < max(clicks[0][0], clicks[1][0])
        assert min(clicks[0][1], clicks[1][1]) < v < max(clicks[0][1], clicks[1][1])
    assert len(failures) <= 1, "\n".join(failures)


def test_the_automatic_fit_says_when_no_valve_is_in_view(scene_and_cloud):
    from drake_director.perception.fit_valve import valve_clicks
    scene, points, _ = scene_and_cloud
    near = np.linalg.norm(points - scene.centre, axis=1) < 0.35
    with pytest.raises(FitError, match="nothing in front of the wall looks like a valve"):
        valve_clicks(points[~near], scene.camera)
    # Only the valve's own points: no wall behind it to stand in front of.
    with pytest.raises(FitError, match="no wall in the camera's view|LIDAR points in the camera's view"):
        valve_clicks(points[near], scene.camera)
    with pytest.raises(FitError, match="take a LIDAR sweep"):
        valve_clicks(np.zeros((0, 3)), scene.camera)


@pytest.mark.parametrize("how", BRACKETS)
def test_any_two_clicks_that_bracket_the_valve_fit_it(how):
    """Left and right of the rim, above and below it, or at opposite corners:
    the ways a person reads "click on either side", each a few pixels off."""
    failures = []
    for k in range(8):
        rng = np.random.default_rng(300 + k)
        scene = random_valve_scene(rng)
        points = sweep(scene, LidarSettings(seed=k))
        a, b = bracket_clicks(scene.camera, scene.centre, scene.axis, 0.18 + rng.uniform(0.02, 0.07), how)
        a, b = (tuple(np.add(c, rng.uniform(-6.0, 6.0, 2))) for c in (a, b))
        try:
            position, angle = valve_error(fit_valve(points, scene.camera, a, b), scene)
        except FitError as error:
            failures.append(f"scene {k}: {error}")
            continue
        if position > POSITION_TOLERANCE or angle > ANGLE_TOLERANCE_DEG:
            failures.append(f"scene {k}: {position * 1e3:.1f} mm, {angle:.2f} deg off")
    assert not failures, "\n".join(failures)
