"""Every fit against ground truth on 40 randomized scenes (see
drake_director/experiments/fit_trials.py for the tolerances and their reasons),
and each fit's refusals on input it cannot stand behind."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from drake_director.core.affordances import make_affordance
from drake_director.perception.clouds import FitError
from drake_director.perception.fit_door import fit_door
from drake_director.perception.fit_drill import fit_drill
from drake_director.perception.fit_objects import fit_object_hulls
from drake_director.perception.fit_platform import fit_platform
from drake_director.perception.fit_surfaces import fit_support_surfaces
from drake_director.perception.scene_kit import (
    CELL,
    CELL_HEIGHT,
    Course,
    SensedScene,
    drc_stairs_course,
    drc_terrain_course,
    random_door_scene,
    random_drill_scene,
    random_platform_scene,
    random_terrain_scene,
)
from drake_director.experiments.fit_trials import run_trials
from drake_director.config.sensor_settings import LidarSettings

TRIALS = [20, pytest.param(40, marks=pytest.mark.long)]
"""Scenes per fit: the first 20 in the default suite, all 40 with `-m long`."""


@pytest.mark.parametrize("trials", TRIALS)
@pytest.mark.parametrize("name", ["platform", "door", "drill", "socket", "surfaces", "objects"])
def test_the_fit_is_within_tolerance_in_95_percent_of_random_scenes(name, trials):
    results = run_trials(name, trials)
    good = sum(r.ok for r in results)
    report = [f"trial {k}: {r.message or r.errors}" for k, r in enumerate(results) if not r.ok]
    assert good >= 0.95 * trials, "\n".join(report)


def sweep(scene: SensedScene) -> np.ndarray:
    return scene.sweep(LidarSettings(seed=1))


def test_the_platform_fit_refuses_what_is_not_an_edge_ahead():
    scene, X_WF = random_platform_scene(np.random.default_rng(4))
    points = sweep(scene)
    assert fit_platform(points, X_WF).inliers >= 10  # the scene itself fits
    with pytest.raises(FitError, match="take a LIDAR sweep"):
        fit_platform(points[:5], X_WF)
    # Standing 1.5 m back, off the platform: nothing at its height around.
    far = X_WF @ RigidTransform([-1.5, 0.0, 0.0])
    with pytest.raises(FitError, match="points on the platform"):
        fit_platform(points, far)
    # On open floor: the surface runs on past the crop box, there is no edge.
    floor = SensedScene([], scene.X_WS, scene.camera)
    on_floor = RigidTransform(X_WF.rotation(), X_WF.translation() * [1, 1, 0])
    with pytest.raises(FitError, match="runs on past the crop box"):
        fit_platform(sweep(floor), on_floor)


def test_the_door_fit_refuses_the_wall_the_sky_and_a_door_without_a_handle():
    rng = np.random.default_rng(5)
    scene = random_door_scene(rng)
    door = scene.objects[0]
    points = sweep(scene)
    fit = fit_door(points, scene.camera, scene.click_on(door.pose() @ np.array([0, 0, 1.4]), rng))
    assert fit.hinge == door.dim("hinge")
    wall = scene.objects[1]
    with pytest.raises(FitError, match="not a door"):
        fit_door(points, scene.camera, scene.click_on(wall.pose() @ np.array([0.0, 0.3, 0.3]), rng))
    # A sweep with nothing where the click points (only the floor was kept).
    with pytest.raises(FitError, match="meets no LIDAR point"):
        fit_door(points[points[:, 2] < 0.05], scene.camera,
                 scene.click_on(door.pose() @ np.array([0, 0, 1.4]), rng))
    plain = make_affordance("box", "plain door", door.pose() @ RigidTransform([-0.02, 0.0, 1.0]),
                            size=(0.04, door.dim("width"), 2.0))
    without = SensedScene([plain, *scene.objects[1:]], scene.X_WS, scene.camera)
    with pytest.raises(FitError, match="no handle"):
        fit_door(sweep(without), scene.camera, scene.click_on(door.pose() @ np.array([0, 0, 1.4]), rng))


def test_the_drill_fit_refuses_the_table_and_a_box():
    rng = np.random.default_rng(6)
    scene = random_drill_scene(rng)
    table, drill = scene.objects
    points = sweep(scene)
    assert fit_drill(points, scene.camera, scene.click_on(drill.frame_pose("grasp").translation(), rng))
    # A click on bare table, away from the drill.
    X_T, size = table.pose(), table.dim("size")
    corner = X_T @ np.array([-size[0] / 2 + 0.05, 0.0, size[2] / 2])
    if np.linalg.norm(corner[:2] - drill.pose().translation()[:2]) < 0.4:
        corner = X_T @ np.array([-size[0] / 2 + 0.05, size[1] / 2 - 0.05, size[2] / 2])
    with pytest.raises(FitError, match="click on the drill"):
        fit_drill(points, scene.camera, scene.click_on(corner, rng, jitter=0.0))
    # A box where the drill was: not the drill's shape.
    box = make_affordance("box", "box", drill.pose() @ RigidTransform([0.0, 0.0, 0.1]), size=(0.12, 0.12, 0.2))
    other = SensedScene([table, box], scene.X_WS, scene.camera)
    with pytest.raises(FitError, match="do not look like the drill|not the size of the drill"):
        fit_drill(sweep(other), scene.camera, scene.click_on(box.pose().translation(), rng, jitter=0.0))


def test_surfaces_and_hulls_refuse_bare_ground_and_an_empty_region():
    scene = random_terrain_scene(np.random.default_rng(7))
    points = sweep(scene)
    assert len(fit_support_surfaces(points)) == len(scene.objects)
    bare = SensedScene([], scene.X_WS, scene.camera)
    ground = sweep(bare)
    with pytest.raises(FitError, match="nothing stands on the ground"):
        fit_support_surfaces(ground)
    with pytest.raises(FitError, match="no object stands out"):
        fit_object_hulls(ground)
    nowhere = (np.array([50.0, 50.0, 0.0]), np.array([51.0, 51.0, 1.0]))
    with pytest.raises(FitError, match="search region"):
        fit_support_surfaces(points, region=nowhere)
    with pytest.raises(FitError, match="search region"):
        fit_object_hulls(points, region=nowhere)


TERRAIN_SEEDS = (0, 1, 2, 10)  # 10: two flat cells in one plane, a tilted one between


def _fitted_course(course, along: float, stand: float, seed: int, noise: float = 0.005):
    scene = course.scene(along, stand)
    found = fit_support_surfaces(scene.sweep(LidarSettings(seed=seed, range_noise=noise)))
    visible = [course.visible_fraction(scene, k) for k in range(len(course.tops))]
    return found, course.match(found), visible


@pytest.mark.parametrize("seed", TERRAIN_SEEDS)
def test_each_cell_of_the_terrain_field_is_its_own_surface_from_the_start(seed):
    course = drc_terrain_course(np.random.default_rng(seed))
    found, matches, visible = _fitted_course(course, -0.7, 0.0, seed, noise=0.01 if seed == 2 else 0.005)
    assert len(found) == len(course.tops), [m.size for m in matches]
    assert len({m.surface for m in matches}) == len(course.tops), "two cells came out as one surface"
    # From 0.7 m before the field the near row is in full view; a cell
    # further on can lie partly in the shadow of a raised edge before it (up
    # to a tenth of it in the second row, 15 % in the last), and what is
    # fitted is what is seen.
    assert min(visible[:3]) >= 0.95 and min(visible[3:6]) >= 0.9
    for m, seen in zip(matches, visible):
        assert m.tilt_deg <= 2.0, m
        assert max(m.size) <= CELL + 0.04, m  # not bigger than the top but for blurred or bled sides
        assert m.position_m <= (0.02 if seen >= 0.95 else 0.04), (m, seen)


def _row_tilted_alike(rng: np.random.Generator) -> Course:
    """Three abutting blocks pitched alike, as a DRC ridge: each 10-15
    degrees, its top 0.15 +- 0.01 m, 5 mm apart; 0.7 m ahead."""
    X_WC, tops = RigidTransform([0.7, 0.0, 0.0]), []
    for c in range(3):
        pitch = RollPitchYaw(0.0, -math.radians(rng.uniform(10.0, 15.0)), 0.0)
        centre = [CELL / 2, (c - 1) * (CELL + 0.005), CELL_HEIGHT + rng.uniform(-0.01, 0.01)]
        X_WB = X_WC @ RigidTransform(centre) @ RigidTransform(pitch, [0.0, 0.0, 0.0]) \
            @ RigidTransform([0.0, 0.0, -CELL_HEIGHT])
        tops.append(make_affordance("box", f"cell {c + 1}", X_WB, size=(CELL, CELL, 2 * CELL_HEIGHT)))
    return Course(tops, [], X_WC)


@pytest.mark.parametrize("seed", range(6))
def test_a_row_of_blocks_tilted_alike_is_fitted_block_by_block_given_the_cell(seed):
    """Alike is not the same: a degree or two and a centimetre apart, the
    row's points fit one plane within the range noise and come out one or
    two tops; told the field's cell, the fit cuts such a top at its seams
    and gives each block its own plane."""
    course = _row_tilted_alike(np.random.default_rng(seed))
    points = course.scene(-0.7).sweep(LidarSettings(seed=seed, range_noise=0.005))
    found = fit_support_surfaces(points, cell=CELL)
    matches = course.match(found)
    assert len(found) == 3 and len({m.surface for m in matches}) == 3, [m.size for m in matches]
    for m in matches:
        assert m.position_m <= 0.02 and m.tilt_deg <= 0.5, m  # as a cell of the field in full view
        assert max(m.size) <= CELL + 0.02, m
    with pytest.raises(ValueError, match="cell"):
        fit_support_surfaces(points, cell=-0.4)


@pytest.mark.parametrize("seed", TERRAIN_SEEDS)
def test_every_cell_of_the_terrain_field_is_fitted_from_the_middle_of_it(seed):
    course = drc_terrain_course(np.random.default_rng(seed))
    found, matches, _ = _fitted_course(course, 0.6, CELL_HEIGHT, seed)  # feet on the second row
    assert len(found) == len(course.tops)
    assert len({m.surface for m in matches}) == len(course.tops)
    for m in matches:
        assert m.position_m <= 0.02 and m.tilt_deg <= 2.0, m


@pytest.mark.parametrize("seed", (0, 1))
def test_the_stairs_treads_and_landing_are_fitted_and_the_handrail_is_not(seed):
    course = drc_stairs_course(np.random.default_rng(seed))
    found, matches, _ = _fitted_course(course, -0.7, 0.0, seed)
    assert len(found) == len(course.tops), [round(s.top_height, 2) for s in found]  # no rail, no post
    for k, m in enumerate(matches):
        assert m.position_m <= 0.02 and m.tilt_deg <= 2.0, m
        assert found[m.surface].top_height == pytest.approx(course.top_frame(k).translation()[2], abs=0.01)
    landing = found[matches[-1].surface]
    assert max(landing.size[:2]) >= course.tops[-1].dim("size")[1] - 0.03  # the whole width
    assert min(landing.size[:2]) >= 0.9  # and nearly all its depth, seen from the foot of the stairs


def test_tops_tilted_up_to_20_degrees_are_support_and_steeper_ones_are_not():
    from pydrake.math import RollPitchYaw

    tilted = [make_affordance("box", f"block {deg}", RigidTransform(RollPitchYaw(0.0, np.radians(deg), 0.0),
                                                                     [1.4, y, 0.1]), size=(0.4, 0.4, 0.2))
              for deg, y in ((15.0, -0.6), (19.0, 0.0), (30.0, 0.6))]
    base = random_terrain_scene(np.random.default_rng(0))
    scene = SensedScene(tilted, base.X_WS, base.camera)
    found = fit_support_surfaces(sweep(scene))
    assert sorted(round(s.tilt_deg) for s in found) == [15, 19]


def test_the_running_board_beside_the_vehicle():
    scene, X_WF = random_platform_scene(np.random.default_rng(4), vehicle=True)
    points = sweep(scene)
    board = scene.objects[0]
    fit = fit_platform(points, X_WF)  # Algorithm 1 is not put off by the body and the cage
    e = fit.X_WP.translation() - board.pose().translation()
    assert abs(e @ board.pose().rotation().col(0)) <= 0.01
    found = fit_support_surfaces(points)
    height = board.dim("size")[2]
    on_board = [s for s in found if abs(s.top_height - height) < 0.01]
    assert len(on_board) == 1
    # The cage's posts and bars are too narrow to stand on; the body's top
    # is reported, at a height no step reaches.
    assert all(min(s.size[:2]) >= 0.1 for s in found)
    assert all(abs(s.top_height - height) < 0.01 or s.top_height > height + 0.5 for s in found)
