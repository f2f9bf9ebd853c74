"""Scenarios build into the world they describe; the grippers hold objects."""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.math import RollPitchYaw
from pydrake.systems.analysis import Simulator

from drake_director.comms.lcm_handle import make_lcm
from drake_director.comms.lcmtypes import joint_command_t
from drake_director.config.scenario import available_scenarios, load_scenario
from drake_director.sim.builder import build_sim


SCENARIOS = ["empty", "valve", "block", "door", "drill", "terrain", "stairs", "egress"]


def test_the_scenarios_are_listed():
    assert set(SCENARIOS) <= set(available_scenarios())


@pytest.mark.parametrize("name", SCENARIOS)
@pytest.mark.parametrize("base", ["floating", "harnessed"])
def test_scenarios_build_with_each_base_mode(name, base):
    sim = build_sim(load_scenario(name, base=base), None)
    plant = sim.plant
    pelvis = plant.GetBodyByName("pelvis")
    assert pelvis.is_floating_base_body() == (base == "floating")
    context = plant.CreateDefaultContext()
    # Standing: the lowest sole point is on the ground (harnessed: just above).
    soles = [plant.GetFrameByName(f"{s}_foot_sole").CalcPoseInWorld(context).translation()[2] for s in "lr"]
    scenario = load_scenario(name)
    expected = scenario.robot_pose.translation[2] + (0.0 if base == "floating" else scenario.harness.clearance)
    assert min(soles) == pytest.approx(expected, abs=1e-9)


def test_valve_is_a_damped_revolute_joint_at_the_configured_pose(tmp_path):
    scenario = load_scenario("valve")
    sim = build_sim(scenario, None)
    plant = sim.plant
    joint = plant.GetJointByName("valve_joint")
    assert joint.type_name() == "revolute"
    assert joint.default_damping() > 0.0
    context = plant.CreateDefaultContext()
    X_WM = plant.GetFrameByName("mount", plant.GetModelInstanceByName("valve")).CalcPoseInWorld(context)
    # Wall 2.2 m ahead facing the robot; valve 1.1 m up, 0.15 m to its left.
    np.testing.assert_allclose(X_WM.translation(), [2.2, 0.15, 1.1], atol=1e-9)
    # Its axis (mount z) points back at the robot, along -x.
    np.testing.assert_allclose(X_WM.rotation().col(2), [-1.0, 0.0, 0.0], atol=1e-9)

    moved = tmp_path / "valve_low.scenario.yaml"
    moved.write_text(open(scenario.source).read().replace("translation: [0.0, -0.15, 1.1]",
                                                          "translation: [0.0, 0.3, 0.8]"))
    plant2 = build_sim(load_scenario(moved), None).plant
    X2 = plant2.GetFrameByName("mount", plant2.GetModelInstanceByName("valve")).CalcPoseInWorld(
        plant2.CreateDefaultContext())
    np.testing.assert_allclose(X2.translation(), [2.2, -0.3, 0.8], atol=1e-9)


def test_the_valve_wheel_turns_against_its_damping():
    sim = build_sim(load_scenario("valve", base="harnessed"), None)
    simulator = Simulator(sim.diagram)
    plant = sim.plant
    context = plant.GetMyContextFromRoot(simulator.get_context())
    joint = plant.GetJointByName("valve_joint")
    joint.set_angular_rate(context, 2.0)
    simulator.AdvanceTo(0.5)
    # A free wheel on a viscous joint coasts to w0 * I / b.
    wheel = plant.GetBodyByName("wheel")
    inertia = wheel.default_rotational_inertia().get_moments()[2]
    tau = inertia / joint.default_damping()
    assert joint.get_angle(context) == pytest.approx(2.0 * tau * (1 - np.exp(-0.5 / tau)), rel=0.05)
    assert abs(joint.get_angular_rate(context)) < 1e-3


def grasp_scenario(tmp_path, side: str):
    """The empty world with a cube placed between one hand's open fingers."""
    probe = build_sim(load_scenario("empty", base="harnessed"), None)
    hand = probe.robot.hands[side]
    X_WG = probe.plant.GetFrameByName(hand.grasp_frame).CalcPoseInWorld(probe.plant.CreateDefaultContext())
    p = X_WG.translation()
    rpy = RollPitchYaw(X_WG.rotation()).vector() * 180 / np.pi
    text = f"""include: atlas_on_ground
name: grasp
directives:
  - add_model:
      name: cube
      file: package://drake_director_models/world/graspable_cube.sdf
      default_free_body_pose:
        cube:
          translation: [{p[0]}, {p[1]}, {p[2]}]
          rotation: !Rpy {{ deg: [{rpy[0]}, {rpy[1]}, {rpy[2]}] }}
"""
    path = tmp_path / "grasp.scenario.yaml"
    path.write_text(text)
    return load_scenario(path, base="harnessed"), hand


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("close", [True, False])
def test_a_closed_gripper_holds_a_cube_and_an_open_one_drops_it(tmp_path, side, close):
    scenario, hand = grasp_scenario(tmp_path, side)
    handle = make_lcm("memq://")
    sim = build_sim(scenario, handle)
    simulator = Simulator(sim.diagram)
    if close:
        msg = joint_command_t()
        msg.num_joints = len(hand.gripper_joints)
        msg.joint_name = hand.gripper_joints
        msg.position = [hand.gripper_closed] * msg.num_joints
        msg.velocity = [0.0] * msg.num_joints
        handle.publish(sim.robot.channels.command, msg.encode())
    plant = sim.plant
    context = plant.GetMyContextFromRoot(simulator.get_context())

    def cube_in_grasp_frame():
        X_WG = plant.GetFrameByName(hand.grasp_frame).CalcPoseInWorld(context)
        return X_WG.inverse() @ plant.GetBodyByName("cube").EvalPoseInWorld(context).translation()

    simulator.AdvanceTo(1.0)
    held_at_1s = cube_in_grasp_frame()
    simulator.AdvanceTo(3.0)
    p_GC = cube_in_grasp_frame()
    p_WC = plant.GetBodyByName("cube").EvalPoseInWorld(context).translation()
    if close:
        # Caught within the finger pads while closing, then held still.
        assert np.linalg.norm(p_GC) < 0.03, f"cube is {np.linalg.norm(p_GC):.3f} m from the {side} grasp frame"
        assert np.linalg.norm(p_GC - held_at_1s) < 0.002
        fingers = [plant.GetJointByName(j).get_translation(context) for j in hand.gripper_joints]
        assert all(0.04 < q < hand.gripper_closed for q in fingers), fingers  # stopped by the cube
    else:
        assert p_WC[2] < 0.05  # fell to the ground


def test_the_robot_stands_where_the_scenario_places_it():
    """egress puts the robot on a 0.2 m running board: it balances there."""
    from drake_director.app.in_process import InProcessSystem

    run = InProcessSystem.sim_only(scenario="egress", base="floating")
    start = run.base_height()
    run.advance(2.0)
    assert start > 1.0  # 0.2 m above its nominal standing height
    assert abs(run.base_height() - start) < 0.01 and run.sim.controller.status.controller_ok
