"""Grasp the valve handle with the left gripper and turn the valve a quarter turn."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from conftest import ROOT
from drake_director.comms.lcmtypes import plan_status_t
from drake_director.planning.constraints import IkRequest
from drake_director.planning.hand_paths import arc_poses, solve_hand_path
from drake_director.planning.ik import IkSolver
from drake_director.app.in_process import InProcessSystem

# Palm toward the wall (+x), fingers closing vertically across the rim's top.
R_GRASP_AT_TOP = RotationMatrix(np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]))
RIM_RADIUS = 0.18


@pytest.fixture
def near_valve(tmp_path) -> InProcessSystem:
    """The valve scenario with the wall moved within the left arm's reach."""
    text = (ROOT / "diagrams" / "valve.scenario.yaml").read_text()
    text = text.replace("translation: [2.2, 0.0, 0.0]", "translation: [0.8, 0.0, 0.0]")
    text = text.replace("translation: [0.0, -0.15, 1.1]", "translation: [0.0, -0.3, 0.9]")
    path = Path(tmp_path) / "valve_near.scenario.yaml"
    path.write_text(text)
    run = InProcessSystem.sim_only(scenario=str(path), base="floating")
    run.advance(0.5)
    return run


def run_plan(run: InProcessSystem, plan_id: int, arm, targets, duration: float) -> plan_status_t:
    start = run.joints_now(arm)
    positions = [start, *targets]
    run.send_plan(plan_id, arm, np.linspace(0.0, duration, len(positions)), positions)
    return run.wait_for_plan(plan_id, duration + 3.0)


@pytest.mark.long  # 12 s: the valve sequence's full turn end to end stays in
def test_grasps_the_valve_and_turns_it_ninety_degrees(near_valve):
    run = near_valve
    plant, context = run.sim.plant, run.plant_context()
    valve = plant.GetJointByName("valve_joint")
    X_WM = plant.GetFrameByName("mount", plant.GetModelInstanceByName("valve")).CalcPoseInWorld(context)
    center = X_WM @ np.array([0.0, 0.0, 0.1])
    np.testing.assert_allclose(X_WM.rotation().col(2), [-1.0, 0.0, 0.0], atol=1e-9)

    def rim(theta: float, back: float = 0.0) -> RigidTransform:
        R = RotationMatrix.MakeXRotation(theta)
        return RigidTransform(R @ R_GRASP_AT_TOP,
                              center + R.matrix() @ [0.0, 0.0, RIM_RADIUS] + [-back, 0.0, 0.0])

    robot = run.sim.robot
    arm = robot.joint_groups["left_arm"]
    ik = IkSolver(robot)
    q_now = plant.GetPositions(context, run.sim.robot_instance)
    others = [n for n in robot.joint_names if n not in arm]
    arm_index = [ik.plant.GetJointByName(n).position_start() for n in arm]
    # The arm alone: base and every other joint held, so the feet stay put.
    request = IkRequest(q_seed=q_now, base="fixed", feet={}, joint_locks=others, balance=False)

    # Grasp and turn as one path, so the grasp posture is one the wrist can
    # turn from (clockwise seen from the robot: about +x, the wall's normal).
    turn_poses = arc_poses(rim(0.0), center, [1.0, 0.0, 0.0], np.radians(-110), 10)
    path = solve_hand_path(ik, q_now, "left", [rim(0.0), *turn_poses], request,
                           position_tolerance=0.002, angle_tolerance=0.03)
    assert path.ok, path.problem
    q_grasp = path.q[0]
    for X, q in zip(turn_poses, path.q[1:]):
        np.testing.assert_allclose(ik.frame_pose(q, robot.hands["left"].grasp_frame).translation(),
                                   X.translation(), atol=0.002)
    pre = solve_hand_path(ik, q_grasp, "left", [rim(0.0, 0.12)], request,
                          position_tolerance=0.002, angle_tolerance=0.03, attempts=1)
    assert pre.ok, pre.problem
    q_pre = pre.q[0]
    turn = [q[arm_index] for q in path.q[1:]]

    assert run_plan(run, 1, arm, [q_pre[arm_index]], 2.5).status == plan_status_t.SUCCEEDED
    assert run_plan(run, 2, arm, [q_grasp[arm_index]], 1.5).status == plan_status_t.SUCCEEDED
    before = valve.get_angle(context)
    run.gripper("left", True)
    run.advance(1.0)
    fingers = run.joints_now(robot.hands["left"].gripper_joints)
    assert np.all(fingers < robot.hands["left"].gripper_closed - 0.005)  # stopped on the rim
    status = run_plan(run, 3, arm, turn, 5.0)
    assert status.status in (plan_status_t.SUCCEEDED, plan_status_t.FAILED)
    turned = abs(valve.get_angle(context) - before)
    assert turned >= np.radians(90), f"turned {np.degrees(turned):.1f} degrees"
    assert run.base_height() > 0.8
    assert run.sim.controller.status.controller_ok
