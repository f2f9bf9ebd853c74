"""Affordances in Meshcat follow the object model: drawn, moved, resized,
hidden, removed (read back from Meshcat's own scene tree: paths and the
messages it would send the browser)."""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.geometry import Meshcat, MeshcatParams
from pydrake.math import RigidTransform, RollPitchYaw

from drake_director.core.affordance_manager import AffordanceManager
from drake_director.core.object_model import ObjectModel
from drake_director.ui.meshcat_scene import AffordanceDrawing
from meshcat_helpers import sent_transform


@pytest.fixture(scope="module")
def meshcat():
    return Meshcat(MeshcatParams(host="127.0.0.1"))


def test_affordances_are_drawn_moved_resized_hidden_and_removed(meshcat):
    model = ObjectModel()
    affordances = AffordanceManager(model)
    valve = affordances.create("ring", "valve", RigidTransform(RollPitchYaw(0, 0, 0.5), [1.0, 0.2, 1.1]))
    drawing = AffordanceDrawing(model, meshcat, prefix="/test_affordances")
    path = drawing.path(valve)
    assert meshcat.HasPath(f"{path}/geometry/0") and meshcat.HasPath(f"{path}/frames/grasp/x")
    np.testing.assert_allclose(sent_transform(meshcat, path), valve.pose().GetAsMatrix4(), atol=1e-12)
    # Created after the drawing started, in another type.
    box = affordances.create("box", "crate", RigidTransform([2.0, 0.0, 0.15]), size=(0.3, 0.3, 0.3))
    assert meshcat.HasPath(f"{drawing.path(box)}/geometry/0")
    hull = affordances.create("convex_hull", "rock", RigidTransform([0.5, 1.0, 0.1]))
    assert meshcat.HasPath(f"{drawing.path(hull)}/geometry/0")
    # Moved through its properties (as the panel does): the sent transform follows.
    valve.properties.set("position", (1.5, 0.0, 1.0))
    np.testing.assert_allclose(sent_transform(meshcat, path)[:3, 3], [1.5, 0.0, 1.0], atol=1e-12)
    # Resized: a ring of 16 capsules is redrawn with its frames.
    valve.properties.set("radius", 0.25)
    assert meshcat.HasPath(f"{path}/geometry/15") and meshcat.HasPath(f"{path}/frames/pregrasp/z")
    # An operator's frame appears with the affordance.
    look = valve.add_frame("look", RigidTransform([0.0, 0.0, 0.5]))
    assert meshcat.HasPath(f"{path}/frames/look/x")
    model.remove(look)  # ... and goes with it
    assert not meshcat.HasPath(f"{path}/frames/look") and meshcat.HasPath(f"{path}/frames/grasp/x")
    # Hidden and shown (msgpack false / true in the property message).
    valve.properties.set("visible", False)
    assert meshcat._GetPackedProperty(path, "visible").endswith(b"value\xc2")
    valve.properties.set("visible", True)
    assert meshcat._GetPackedProperty(path, "visible").endswith(b"value\xc3")
    model.remove(box)
    assert not meshcat.HasPath(drawing.path(box))
    drawing.close()
    assert not meshcat.HasPath("/test_affordances")
    valve.properties.set("position", (0.0, 0.0, 0.0))  # no longer listening: nothing redrawn
    assert not meshcat.HasPath(path)


def test_the_robot_is_drawn_at_its_state_and_a_ghost_is_translucent(meshcat):
    from ik_helpers import standing_state
    from conftest import ROOT
    from drake_director.config.robot_config import load_robot_config
    from drake_director.ui.robot_drawing import RobotDrawing

    robot = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
    drawing = RobotDrawing(robot, meshcat, prefix="/test_robot")
    state, X_left_grasp = standing_state()
    state.base_position = [0.3, -0.2, state.base_position[2]]
    drawing.show_state(state)
    pelvis = sent_transform(meshcat, "/test_robot/atlas/pelvis")
    np.testing.assert_allclose(pelvis[:3, 3], state.base_position, atol=1e-9)
    hand_before = sent_transform(meshcat, "/test_robot/atlas/l_hand")[:3, 3]
    k = list(state.joint_name).index("l_arm_elx")
    state.joint_position[k] += 0.5
    drawing.show_state(state)
    assert np.linalg.norm(sent_transform(meshcat, "/test_robot/atlas/l_hand")[:3, 3] - hand_before) > 0.05
    state.joint_name[0] = "wing"
    with pytest.raises(ValueError, match="unknown joint wing|lacks joint"):
        drawing.show_state(state)
    ghost = RobotDrawing(robot, meshcat, prefix="/test_ghost", alpha=0.3)
    assert b"modulated_opacity" in meshcat._GetPackedProperty("/test_ghost", "modulated_opacity")
    ghost.show_hidden(True)
    assert meshcat._GetPackedProperty("/test_ghost", "visible").endswith(b"value\xc2")


def test_a_plan_plays_on_a_ghost_and_footsteps_and_clouds_are_drawn(meshcat):
    from conftest import ROOT
    from drake_director.comms.lcmtypes import footstep_plan_t
    from drake_director.config.robot_config import load_robot_config
    from drake_director.ui.plan_drawing import PlanPlayback, draw_cloud, draw_footsteps
    from drake_director.ui.robot_drawing import RobotDrawing

    robot = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
    ghost = RobotDrawing(robot, meshcat, prefix="/test_plan", alpha=0.4)
    q0 = ghost.plant.GetDefaultPositions()
    q0[:4], q0[6] = [1.0, 0.0, 0.0, 0.0], 0.9
    playback = PlanPlayback(ghost, q0, ["l_arm_elx", "l_arm_ely"], [0.0, 1.0, 2.0],
                            [[0.0, 0.0], [0.8, 0.5], [1.6, 1.0]])
    hands = []
    for t in (0.0, 1.0, 2.0, 5.0):  # past the end: the last posture
        q = playback.show_at(t)
        hands.append(sent_transform(meshcat, "/test_plan/atlas/l_hand")[:3, 3])
    assert q[ghost.plant.GetJointByName("l_arm_elx").position_start()] == pytest.approx(1.6)
    assert np.linalg.norm(hands[1] - hands[0]) > 0.02 and np.linalg.norm(hands[2] - hands[1]) > 0.02
    np.testing.assert_allclose(hands[3], hands[2], atol=1e-12)
    with pytest.raises(ValueError, match="needs positions of shape"):
        PlanPlayback(ghost, q0, ["l_arm_elx"], [0.0, 1.0], [[0.0, 0.0], [1.0, 1.0]])

    steps = footstep_plan_t()
    steps.num_steps = 2
    steps.side, steps.position, steps.yaw = ["left", "right"], [[0.3, 0.1, 0.0], [0.6, -0.1, 0.0]], [0.0, 0.5]
    steps.normal = [[0.0, 0.0, 1.0]] * 2
    draw_footsteps(meshcat, steps, "/test_steps")
    assert meshcat.HasPath("/test_steps/1") and not meshcat.HasPath("/test_steps/2")
    placed = sent_transform(meshcat, "/test_steps/1")
    np.testing.assert_allclose(placed[:2, 3], [0.6 + 0.04 * np.cos(0.5), -0.1 + 0.04 * np.sin(0.5)], atol=1e-9)

    rng = np.random.default_rng(0)
    assert draw_cloud(meshcat, rng.uniform(-1, 1, (150_000, 3)), "/test_cloud", max_points=20_000) == 20_000
    assert draw_cloud(meshcat, np.array([[0.0, 0.0, 1.0], [np.nan, 0.0, 0.0]]), "/test_cloud2") == 1
    assert meshcat.HasPath("/test_cloud") and meshcat.HasPath("/test_cloud2")
