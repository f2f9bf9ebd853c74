"""Stored footstep patterns placed on support surfaces: where the steps land,
the walk to the approach stance, and the refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from conftest import ROOT
from drake_director.control.plans import PlanRefused
from drake_director.planning.footstep_patterns import Surface, box_edge, load_patterns, plan_pattern
from drake_director.config.robot_config import load_robot_config
from drake_director.config.typed_yaml import ConfigError

ROBOT = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
PATTERNS = load_patterns(ROBOT.footstep_patterns_path())
LIMITS = ROBOT.balance.steps


def soles_at(x: float, y: float = 0.0, yaw: float = 0.0, z: float = 0.0) -> dict[str, RigidTransform]:
    R = RotationMatrix.MakeZRotation(yaw)
    return {side: RigidTransform(R, [x, y, z] + R @ np.array([0.0, sign * 0.11, 0.0]))
            for side, sign in (("left", 1.0), ("right", -1.0))}


def test_the_robots_patterns_load_and_bad_ones_are_named(tmp_path):
    assert {"step_up", "step_off"} <= set(PATTERNS)
    bad = tmp_path / "patterns.yaml"
    bad.write_text("patterns:\n  hop:\n    steps:\n      - {side: middle, x: 0.1, y: 0.0}\n")
    with pytest.raises(ConfigError, match="side"):
        load_patterns(bad)
    bad.write_text("patterns:\n  hop:\n    steps: []\n")
    with pytest.raises(ConfigError, match="at least one step"):
        load_patterns(bad)


@pytest.mark.parametrize("yaw_deg, size, near_face", [
    (0.0, (0.4, 1.2, 0.15), (-0.2, 0.0)), (90.0, (1.2, 0.4, 0.15), (0.0, 0.2)),
    (180.0, (0.4, 1.2, 0.15), (0.2, 0.0)), (-30.0, (0.4, 1.2, 0.15), (-0.2, 0.0))])
def test_a_box_offers_the_top_edge_that_faces_the_robot(yaw_deg, size, near_face):
    # A block 0.45 m ahead of a robot at the origin, however it is turned and labelled.
    X_WB = RigidTransform(RollPitchYaw(0, 0, math.radians(yaw_deg)), [0.45, 0.0, 0.075])
    surface = box_edge(X_WB, size, np.zeros(2))
    X = surface.X_WE
    np.testing.assert_allclose(X.translation(), X_WB @ np.array([*near_face, 0.075]), atol=1e-9)
    inward = X_WB.translation() - X.translation()
    inward[2] = 0.0
    np.testing.assert_allclose(X.rotation().col(0), inward / np.linalg.norm(inward), atol=1e-9)
    np.testing.assert_allclose(X.rotation().col(2), [0.0, 0.0, 1.0], atol=1e-9)
    assert surface.height == pytest.approx(0.15)


def test_step_up_lands_both_feet_on_the_top_past_the_edge():
    block = box_edge(RigidTransform([0.45, 0.0, 0.075]), (0.4, 1.2, 0.15), np.zeros(2))
    steps = plan_pattern(soles_at(0.04), [block], PATTERNS["step_up"], LIMITS)
    assert [s.side for s in steps] == ["left", "right"]  # already at the approach stance
    for s in steps:
        np.testing.assert_allclose(s.X_WS.translation()[[0, 2]], [0.41, 0.15], atol=1e-9)
    # From 1.5 m back it first walks to the approach stance, then steps up.
    steps = plan_pattern(soles_at(-1.5), [block], PATTERNS["step_up"], LIMITS)
    assert len(steps) > 4 and all(s.X_WS.translation()[2] == 0.0 for s in steps[:-2])
    assert all(a.side != b.side for a, b in zip(steps, steps[1:]))  # alternating throughout
    np.testing.assert_allclose([s.X_WS.translation()[2] for s in steps[-2:]], [0.15, 0.15])


def test_step_off_goes_over_the_platform_edge_to_the_ground():
    # A running board 0.2 m high whose edge is at x = 0.3, the robot on it
    # facing +x at the edge, toes 2 cm over it (the pattern's stance).
    edge = Surface(RigidTransform(RotationMatrix.MakeZRotation(math.pi), [0.3, 0.0, 0.2]), 0.2)
    steps = plan_pattern(soles_at(0.19, z=0.2), [edge], PATTERNS["step_off"], LIMITS)
    for s in steps:
        p = s.X_WS.translation()
        assert p[0] == pytest.approx(0.48) and p[2] == pytest.approx(0.0)
        assert s.X_WS.rotation().col(0) @ [1.0, 0.0, 0.0] == pytest.approx(1.0)
    assert steps[0].X_WS.translation()[1] > 0 if steps[0].side == "left" else steps[0].X_WS.translation()[1] < 0


def test_a_surface_too_high_to_step_on_is_refused_with_the_reason():
    wall = box_edge(RigidTransform([0.45, 0.0, 0.25]), (0.4, 1.2, 0.5), np.zeros(2))
    with pytest.raises(PlanRefused, match="height change exceeds"):
        plan_pattern(soles_at(0.04), [wall], PATTERNS["step_up"], LIMITS)
    with pytest.raises(PlanRefused, match="at least one support surface"):
        plan_pattern(soles_at(0.04), [], PATTERNS["step_up"], LIMITS)
    with pytest.raises(ValueError, match="unit quaternion"):
        Surface.from_row([0, 0, 0, 2, 0, 0, 0, 0.1])
