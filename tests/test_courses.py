"""The DRC locomotion courses: each seed is one world, its values within the
stated ranges (read back from the plant), the scenario files the nominal
trials; the robot stands on each; the outcome says why the start is not yet
the goal."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from drake_director.app.in_process import InProcessSystem
from drake_director.app.world_models import STAIRS, TERRAIN_CELL
from drake_director.config.scenario import load_scenario
from drake_director.config.typed_yaml import ConfigError, dump_yaml
from drake_director.experiments.course_truth import (GoalTolerances, course_contacts, course_outcome, course_truth,
                                                     egress_truth, terrain_field)
from drake_director.experiments.courses import (COURSES, TERRAIN_PATTERNS, EgressRanges, EgressTrial, StairsRanges,
                                                StairsTrial, TerrainRanges, TerrainTrial, course_overrides,
                                                course_scenario, draw_egress, draw_stairs, draw_terrain,
                                                terrain_trial_overrides)
from drake_director.sim.builder import build_sim

SEEDS = (0, 1, 2, 3, 4, 5)


def built(scenario):
    """The plant of a scenario and its context in the diagram (the tops' sizes are their geometry's)."""
    sim = build_sim(scenario, None, control="limp")
    context = sim.diagram.CreateDefaultContext()
    return sim, sim.plant.GetMyContextFromRoot(context)


def within(value: float, span: tuple[float, float], slack: float = 1e-6) -> bool:
    return span[0] - slack <= value <= span[1] + slack


@pytest.mark.parametrize("task", COURSES)
def test_the_same_seed_is_the_same_world_and_other_seeds_differ(task):
    def world(seed):
        return dump_yaml(load_scenario(task, trial=seed).directives)

    assert world(3) == world(3)
    worlds = {world(seed) for seed in SEEDS}
    assert len(worlds) == len(SEEDS)
    assert world(3) != dump_yaml(load_scenario(task).directives)


@pytest.mark.parametrize("task", COURSES)
def test_the_scenario_file_is_the_nominal_trial(task):
    """What the file says is what the trial code would build for the nominal values."""
    nominal = {"terrain": TerrainTrial, "stairs": StairsTrial, "egress": EgressTrial}[task].nominal()
    overrides = {k: v for k, v in course_overrides(nominal).items() if k not in ("name", "description")}
    as_file, as_code = built(load_scenario(task)), built(load_scenario(task, overrides=overrides))
    for a, b in zip(course_truth(as_file[0].plant, as_file[1], task), course_truth(as_code[0].plant, as_code[1], task),
                    strict=True):
        assert a.name == b.name and a.size == b.size
        np.testing.assert_allclose(a.X_WT.GetAsMatrix4(), b.X_WT.GetAsMatrix4(), atol=1e-4, err_msg=a.name)


def tilt_deg(X_WT) -> float:
    return math.degrees(math.acos(np.clip(X_WT.rotation().col(2)[2], -1.0, 1.0)))


def test_terrain_trials_lay_the_field_within_their_ranges():
    ranges = TerrainRanges()
    patterns = set()
    for seed in SEEDS:
        trial = draw_terrain(seed)
        patterns.add(trial.pattern)
        sim, context = built(load_scenario("terrain", trial=seed))
        field = terrain_field(sim.plant, context)
        X_WF = field.X_WF
        assert within(X_WF.translation()[0], ranges.distance) and within(X_WF.translation()[1], ranges.lateral)
        yaw = math.degrees(math.atan2(X_WF.rotation().col(0)[1], X_WF.rotation().col(0)[0]))
        assert within(yaw, ranges.yaw_deg)
        assert trial.layout.depth - 0.02 <= field.far_edge <= trial.layout.depth  # the last row's top edge
        tops = field.tops
        assert len(tops) == 12 and all(top.size == (0.4, 0.4) for top in tops)
        cells = {}
        for top, kind in zip(tops, "".join(TERRAIN_PATTERNS[trial.pattern]), strict=True):
            row, col = (int(v) for v in top.name.split("_")[-2:])
            cells[row, col] = top
            assert abs(top.X_WT.translation()[2] - 0.15) <= 0.01 + 1e-9, top.name
            tilt = tilt_deg(top.X_WT)
            assert tilt == pytest.approx(0.0, abs=1e-6) if kind == "F" else within(tilt, ranges.tilt_deg), top.name
            # A tilted top is real geometry: its box's lowest corner is below the ground.
            if kind != "F":
                reach = TERRAIN_CELL["depth"]
                assert min((top.X_WT @ np.array([sx * 0.2, sy * 0.2, -reach]))[2] for sx in (-1, 1)
                           for sy in (-1, 1)) < 0.0, top.name
        # Neighbouring tops abut or leave a gap of at most 2 cm (their outlines seen from above, in the field frame).
        def extent(top, axis):
            along = (top.corners() - X_WF.translation()) @ X_WF.rotation().col(axis)
            return along.min(), along.max()

        for (row, col), top in cells.items():
            for neighbour, axis in (((row + 1, col), 0), ((row, col + 1), 1)):
                if neighbour in cells:
                    gap = extent(cells[neighbour], axis)[0] - extent(top, axis)[1]
                    assert -0.001 <= gap <= 0.02, (top.name, neighbour, gap)
    assert len(patterns) > 1


def test_stairs_trials_have_four_risers_a_landing_and_a_handrail():
    ranges = StairsRanges()
    for seed in SEEDS:
        trial = draw_stairs(seed)
        sim, context = built(load_scenario("stairs", trial=seed))
        tops = course_truth(sim.plant, context, "stairs")
        assert [t.name for t in tops] == ["stair_step_1", "stair_step_2", "stair_step_3", "stair_landing"]
        heights = [t.X_WT.translation()[2] for t in tops]
        rises = np.diff([0.0, *heights])
        assert all(within(rise, ranges.rise) for rise in rises) and np.ptp(rises) < 1e-5  # (welds in micrometres)
        assert rises[0] == pytest.approx(trial.rise, abs=1e-5)
        runs = np.diff([t.X_WT.translation()[:2] for t in tops[:3]], axis=0)
        np.testing.assert_allclose(np.linalg.norm(runs, axis=1), STAIRS["run"], atol=1e-5)
        assert all(t.size == (STAIRS["run"], STAIRS["width"]) for t in tops[:3])
        assert tops[-1].size[0] >= 1.0 and 1.0 <= tops[-1].size[1] <= 1.2
        X_WS = sim.plant.GetBodyByName("origin", sim.plant.GetModelInstanceByName("stairs")).EvalPoseInWorld(context)
        assert within(X_WS.translation()[0], ranges.distance)
        # The handrail: its rail's lower end on the first post's top, its upper on the second's, on the left.
        plant = sim.plant
        pose = {name: plant.GetBodyByName(name.rsplit("_", 1)[0], plant.GetModelInstanceByName(name))
                .EvalPoseInWorld(context) for name in ("handrail_post_1", "handrail_post_2", "handrail_rail_1")}
        rail = pose["handrail_rail_1"]
        np.testing.assert_allclose(rail.translation(), pose["handrail_post_1"].translation(), atol=1e-6)
        np.testing.assert_allclose(rail @ np.array([STAIRS["rail_length"], 0.0, 0.0]),
                                   pose["handrail_post_2"].translation(), atol=1e-6)
        left = X_WS.rotation().col(1)
        assert (rail.translation() - X_WS.translation()) @ left > STAIRS["width"] / 2
        for name in pose:
            assert plant.GetCollisionGeometriesForBody(plant.GetBodyByName(name.rsplit("_", 1)[0],
                                                                           plant.GetModelInstanceByName(name)))


def test_egress_trials_put_the_robot_on_the_board_beside_the_vehicle():
    ranges = EgressRanges()
    for seed in SEEDS:
        trial = draw_egress(seed)
        sim, context = built(load_scenario("egress", trial=seed))
        truth = egress_truth(sim.plant, context)
        assert within(truth.height, ranges.height) and truth.height == pytest.approx(trial.height, abs=1e-5)
        (board,) = course_truth(sim.plant, context, "egress")
        assert board.X_WT.translation()[2] == pytest.approx(truth.height)
        # The edge faces the robot's way within the yaw range, the range's distance ahead.
        out = -truth.X_WE.rotation().col(0)
        assert within(math.degrees(math.atan2(out[1], out[0])), ranges.yaw_deg)
        assert within(-truth.X_WE.translation()[:2] @ truth.X_WE.rotation().col(0)[:2], ranges.edge)
        # Both feet on the board, well inside the vehicle's footprint.
        for side in sim.robot.feet:
            foot = sim.robot.feet[side]
            X_WF = sim.plant.GetBodyByName(foot.link).EvalPoseInWorld(context)
            soles = np.array([X_WF @ np.array(p) for p in foot.sole_points])
            assert board.holds(soles, margin=0.05, height_tolerance=1e-6), side
            assert max(truth.distance_outside(p) for p in soles) < -0.05


def test_a_bad_course_or_range_says_what_would_do():
    with pytest.raises(ValueError, match="no course named 'hurdles'; valid choices are terrain, stairs, egress"):
        course_scenario("hurdles", 1)
    with pytest.raises(ValueError, match=r"terrain tilts must lie in \[0, 15\]"):
        TerrainRanges(tilt_deg=(10.0, 20.0))
    with pytest.raises(ValueError, match="low <= high"):
        StairsRanges(rise=(0.23, 0.20))
    with pytest.raises(ConfigError, match="no directive is named 'terrain_cell_9_9::terrain_cell'"):
        load_scenario("terrain", overrides={"directives[terrain_cell_9_9::terrain_cell].X_PC.translation": [0, 0, 0]})
    assert set(terrain_trial_overrides(2)) == set(terrain_trial_overrides(3))


START_REASONS = {
    "terrain": ["the pelvis is .* short of the terrain's far edge",
                "the left foot is .* short of the ground beyond the terrain",
                "the right foot is .* short of the ground beyond the terrain"],
    "stairs": ["the left foot is not on the landing \\(0\\.\\d\\d m below it, 1\\.\\d\\d m outside its edge\\)",
               "the right foot is not on the landing"],
    "egress": ["the left foot is not on the ground \\(0\\.\\d\\d m above it\\)",
               "the left foot is inside the vehicle's footprint \\(needs 0.30 m clear\\)",
               "the right foot is not on the ground", "the right foot is inside the vehicle's footprint"],
}


@pytest.mark.parametrize("task, seed", [("terrain", 4), ("stairs", 5), ("egress", 6)])
def test_the_robot_stands_on_each_course_and_is_not_yet_at_its_goal(task, seed):
    scenario, _ = course_scenario(task, seed, base="floating")
    with InProcessSystem.sim_only(scenario=scenario, base="floating") as run:
        start = run.base_height()
        run.advance(1.0)
        assert abs(run.base_height() - start) < 0.01 and run.sim.controller.status.controller_ok
        plant, context = run.sim.plant, run.plant_context()
        contacts = course_contacts(plant, context, run.sim.robot)
        feet = {f.link for f in run.sim.robot.feet.values()}
        under = "platform::platform" if task == "egress" else "ground::ground"
        assert {c.robot_body for c in contacts} == feet and {c.other for c in contacts} == {under}
        outcome = course_outcome(task, plant, context, robot=run.sim.robot)
    assert not outcome.success and not outcome.at_goal and outcome.standing and outcome.touching == ()
    assert len(outcome.reasons) == len(START_REASONS[task])
    for reason, pattern in zip(outcome.reasons, START_REASONS[task], strict=True):
        assert re.match(pattern, reason), reason


def test_a_fall_is_a_reason_and_so_is_more_than_the_feet_on_the_ground():
    """A limp robot falls on the ground before the stairs."""
    sim = build_sim(load_scenario("stairs", trial=1, base="floating"), None, control="limp")
    simulator = Simulator(sim.diagram)
    simulator.AdvanceTo(2.0)
    context = sim.plant.GetMyContextFromRoot(simulator.get_context())
    outcome = course_outcome("stairs", sim.plant, context, robot=sim.robot)
    assert not outcome.success and not outcome.standing and outcome.touching
    assert any(r.startswith("not standing: the pelvis is") for r in outcome.reasons)
    assert any(r.startswith("touching the course with more than the feet: ") for r in outcome.reasons)
    assert GoalTolerances().standing == 0.7

