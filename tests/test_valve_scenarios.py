"""Randomized valve trials: each seed is one world, the valve where the
drawn values put it (read back from the plant), the sensor noise drawn too."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from drake_director.config.scenario import load_scenario
from drake_director.sim.builder import build_sim
from drake_director.config.typed_yaml import ConfigError
from drake_director.experiments.valve_scenarios import ValveRanges, randomize_valve, trial_overrides, valve_truth


def truth_of(scenario):
    sim = build_sim(scenario, None, control="limp")
    context = sim.plant.CreateDefaultContext()
    return valve_truth(sim.plant, context)


def wall_and_mount(distance, yaw_deg, lateral, height):
    X_W_wall = RigidTransform(RollPitchYaw(0, 0, math.radians(180 + yaw_deg)), [distance, 0, 0])
    X_wall_mount = RigidTransform(RollPitchYaw(0, math.pi / 2, 0), [0, -lateral / math.cos(math.radians(yaw_deg)),
                                                                     height])
    return X_W_wall @ X_wall_mount


def test_each_trial_puts_the_valve_where_its_values_say():
    # The valve centre's place on its mount, from the scenario as written (wall 2.2 m ahead, valve 0.15 m left,
    # 1.1 m up).
    X_mount_center = wall_and_mount(2.2, 0.0, 0.15, 1.1).inverse() @ truth_of(load_scenario("valve")).X_WV
    seen = []
    for seed in (1, 2, 3):
        world, trial = randomize_valve(seed)
        ranges = ValveRanges()
        assert ranges.distance[0] <= trial.distance <= ranges.distance[1]
        assert ranges.yaw_deg[0] <= trial.yaw_deg <= ranges.yaw_deg[1]
        truth = truth_of(world)
        expected = wall_and_mount(trial.distance, trial.yaw_deg, trial.lateral, trial.height) @ X_mount_center
        np.testing.assert_allclose(truth.X_WV.GetAsMatrix4(), expected.GetAsMatrix4(), atol=1e-9)
        # Where the operator sees it: lateral and height as drawn, the wheel's axis turned by the yaw.
        assert truth.X_WV.translation()[1] == pytest.approx(trial.lateral, abs=0.05)
        assert abs(truth.X_WV.translation()[2] - trial.height) < 0.1
        assert truth.angle == 0.0
        assert world.sensors.lidar.range_noise == trial.range_noise and world.sensors.lidar.seed == seed
        seen.append(truth.X_WV.translation())
    assert min(np.linalg.norm(a - b) for a, b in ((seen[0], seen[1]), (seen[1], seen[2]))) > 0.05
    # The same seed is the same world.
    again, trial_again = randomize_valve(2)
    assert trial_again == randomize_valve(2)[1]
    np.testing.assert_allclose(truth_of(again).X_WV.translation(), seen[1], atol=1e-12)
    # The scenario's own trial factory (its `trials:`, behind --trial) makes the same world.
    assert load_scenario("valve", trial=2) == again
    assert trial_overrides(2)["sensors.lidar.seed"] == 2


def test_bad_ranges_and_a_scenario_without_a_valve_are_refused():
    with pytest.raises(ValueError, match="valve range 'height' must be"):
        ValveRanges(height=(1.3, 1.0))
    with pytest.raises(ValueError, match="more than 0.5 m ahead"):
        ValveRanges(distance=(0.2, 1.0))
    # The trial's overrides name welds the empty world lacks: the error names them and the choices.
    with pytest.raises(ConfigError, match=r"empty\.scenario\.yaml: field 'directives\[wall::wall\]': override: no "
                       r"directive is named 'wall::wall'; valid choices are ground, ground::ground"):
        randomize_valve(0, scenario="empty")
    with pytest.raises(ConfigError, match=r"empty\.scenario\.yaml: field 'trials': this scenario has no randomized "
                       r"trials .*scenarios with trials: door, egress, stairs, surprise_lever, surprise_plug, "
                       r"terrain, valve"):
        load_scenario("empty", trial=0)


def test_the_sim_runs_a_trial(capsys):
    from drake_director.app.cli import main

    assert main(["sim", "--scenario", "valve", "--trial", "4", "--base", "harnessed", "--duration", "0.05",
                 "--realtime-rate", "0", "--lcm-url", "memq://"]) == 0
    out = capsys.readouterr().out
    _, trial = randomize_valve(4)
    assert f"valve trial 4: wall {trial.distance:.2f} m ahead" in out
