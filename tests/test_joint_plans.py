"""Reach and posture plans from the planner, executed by the balance controller."""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from conftest import ROOT
from drake_director.comms.lcmtypes import plan_status_t
from drake_director.planning.ik import IkSolver
from drake_director.planning.joint_plans import JointPlanner, load_postures
from drake_director.config.typed_yaml import ConfigError
from drake_director.app.in_process import InProcessSystem

POSTURES = ROOT / "models" / "atlas" / "postures.yaml"


@pytest.fixture
def robot():
    run = InProcessSystem.sim_only(scenario="empty", base="floating")
    run.advance(0.5)
    return run


def planner_for(run):
    servo = {j for hand in run.sim.robot.hands.values() for j in hand.gripper_joints}
    return JointPlanner(IkSolver(run.sim.robot), exclude=servo)


def execute(run, plan, plan_id, margin=2.0):
    run.publish_plan(plan.to_message(plan_id))
    return run.wait_for_plan(plan_id, plan.times[-1] + margin)


def test_a_planned_reach_is_feasible_within_limits_and_the_robot_gets_there(robot):
    planner = planner_for(robot)
    q = robot.sim.plant.GetPositions(robot.plant_context(), robot.sim.robot_instance)
    X0 = planner.ik.frame_pose(q, "r_grasp")
    goal = RigidTransform(X0.rotation() @ RollPitchYaw(0.3, 0.0, 0.0).ToRotationMatrix(),
                          X0.translation() + [0.25, -0.05, 0.25])
    plan = planner.reach(q, "right", goal)
    assert plan.feasible, plan.summary()
    assert np.all(np.diff(plan.times) > 0)
    speed = np.abs(np.diff(plan.positions, axis=0)) / np.diff(plan.times)[:, None]
    assert np.all(speed <= planner.velocity_limits() * 0.2 + 1e-9)
    status = execute(robot, plan, 5)
    assert status.status == plan_status_t.SUCCEEDED, status.reason
    X = robot.sim.plant.GetFrameByName("r_grasp").CalcPoseInWorld(robot.plant_context())
    assert np.linalg.norm(X.translation() - goal.translation()) < 0.03
    assert robot.base_height() > 0.8


def test_a_refined_reach_is_smooth_bounded_and_still_gets_there(robot):
    """Trajectory optimization turns the per-knot reach into one B-spline:
    same ends, at rest at both, velocities and accelerations bounded, near
    every knot; the robot executes it."""
    planner = planner_for(robot)
    q = robot.sim.plant.GetPositions(robot.plant_context(), robot.sim.robot_instance)
    X0 = planner.ik.frame_pose(q, "r_grasp")  # the reach of the test above
    goal = RigidTransform(X0.rotation() @ RollPitchYaw(0.3, 0.0, 0.0).ToRotationMatrix(),
                          X0.translation() + [0.25, -0.05, 0.25])
    plan = planner.reach(q, "right", goal)
    refined = planner.refine(plan)
    assert refined is not plan, "the refinement failed and returned the plan unchanged"
    np.testing.assert_allclose(refined.positions[[0, -1]], plan.positions[[0, -1]], atol=1e-6)
    dt = np.diff(refined.times)[:, None]
    velocity = np.diff(refined.positions, axis=0) / dt
    assert np.all(np.abs(velocity) <= 0.2 * planner.velocity_limits() + 1e-6)
    assert np.all(np.abs(velocity[[0, -1]]) < 0.2 * np.abs(velocity).max())  # starts and stops gently
    acceleration = np.diff(velocity, axis=0) / dt[1:]
    assert np.max(np.abs(acceleration)) <= 1.5 * 1.05
    # It passes near every knot of the IK path, in order.
    for knot in plan.positions[1:-1]:
        assert np.min(np.max(np.abs(refined.positions - knot), axis=1)) < 0.1
    status = execute(robot, refined, 6, margin=4.0)
    assert status.status == plan_status_t.SUCCEEDED, status.reason
    X = robot.sim.plant.GetFrameByName("r_grasp").CalcPoseInWorld(robot.plant_context())
    assert np.linalg.norm(X.translation() - goal.translation()) < 0.03


def test_a_posture_from_the_library_is_planned_and_reached(robot):
    planner = planner_for(robot)
    postures = load_postures(POSTURES, robot.sim.robot.joint_names)
    assert {"nominal", "hands_ready", "look_down"} <= set(postures)
    q = robot.sim.plant.GetPositions(robot.plant_context(), robot.sim.robot_instance)
    plan = planner.posture(q, postures["hands_ready"])
    assert plan.feasible, plan.summary()
    status = execute(robot, plan, 6)
    assert status.status == plan_status_t.SUCCEEDED, status.reason
    for name, value in postures["hands_ready"].items():
        assert robot.joints_now([name])[0] == pytest.approx(value, abs=0.05)


def test_an_unreachable_reach_plan_says_where_it_fails(robot):
    planner = planner_for(robot)
    q = robot.sim.plant.GetPositions(robot.plant_context(), robot.sim.robot_instance)
    X0 = planner.ik.frame_pose(q, "l_grasp")
    plan = planner.reach(q, "left", RigidTransform(X0.rotation(), X0.translation() + [1.5, 0, 0]), knots=3)
    assert not plan.feasible
    assert "infeasible at knot(s)" in plan.summary() and "left hand position" in plan.summary()


def test_a_bad_posture_library_names_the_field(tmp_path):
    bad = tmp_path / "postures.yaml"
    bad.write_text("postures:\n  wave:\n    l_arm_elbow: 1.0\n")
    with pytest.raises(ConfigError, match=r"field 'postures.wave.l_arm_elbow': is not a joint"):
        load_postures(bad, ["l_arm_elx"])
    bad.write_text("postures:\n  wave:\n    l_arm_elx: high\n")
    with pytest.raises(ConfigError, match=r"expected a finite number, got 'high'"):
        load_postures(bad, ["l_arm_elx"])


def test_a_reach_via_pregrasp_comes_in_straight_along_the_approach_axis(robot):
    planner = planner_for(robot)
    q = robot.sim.plant.GetPositions(robot.plant_context(), robot.sim.robot_instance)
    X0 = planner.ik.frame_pose(q, "l_grasp")
    X_grasp = RigidTransform(X0.rotation(), X0.translation() + [0.25, 0.0, 0.3])
    plan = planner.reach_via_pregrasp(q, "left", X_grasp, standoff=0.1, approach_knots=4)
    assert plan.feasible, plan.summary()
    approach = X_grasp.rotation().col(1)
    pre = X_grasp.translation() - 0.1 * approach
    full = q.copy()
    hand = []
    idx = [planner.ik.plant.GetJointByName(n).position_start() for n in plan.joint_names]
    for row in plan.positions:
        full[idx] = row
        hand.append(planner.ik.frame_pose(full, "l_grasp").translation())
    hand = np.array(hand)
    k_pre = len(plan.positions) - 5  # the approach has 4 knots after the pregrasp
    assert np.linalg.norm(hand[k_pre] - pre) < 0.006
    assert np.linalg.norm(hand[-1] - X_grasp.translation()) < 0.006
    for p in hand[k_pre:]:  # on the approach line
        off = (p - pre) - ((p - pre) @ approach) * approach
        assert np.linalg.norm(off) < 0.008


def test_a_whole_body_reach_moves_the_legs_and_the_robot_follows_it_down(robot):
    """A hand goal low and ahead needs the knees: with the base held it is
    out of reach; with the base free the plan carries the legs, keeps the CoM
    well inside the feet, and the controller follows the pelvis down."""
    planner = planner_for(robot)
    q = robot.sim.plant.GetPositions(robot.plant_context(), robot.sim.robot_instance)
    X0 = planner.ik.frame_pose(q, "l_grasp")
    goal = RigidTransform(X0.rotation(), X0.translation() + [0.25, -0.1, -0.3])
    held = planner.reach(q, "left", goal)
    assert not held.feasible
    assert not {"l_leg_kny", "r_leg_kny"} & set(held.joint_names)  # a held base leaves the legs out
    plan = planner.reach(q, "left", goal, base="free")
    assert plan.feasible, plan.summary()
    assert {"l_leg_kny", "r_leg_kny", "l_leg_aky"} <= set(plan.joint_names)
    speed = np.abs(np.diff(plan.positions, axis=0)) / np.diff(plan.times)[:, None]
    assert np.all(speed <= planner.velocity_limits(plan.joint_names) * 0.2 + 1e-9)
    margin = robot.sim.robot.balance.moving_base_com_margin
    for report in plan.reports:
        assert com_margin_of(planner.ik, report.q) >= margin - 1e-3
    pelvis0 = robot.base_height()
    planned_drop = q[6] - plan.reports[-1].q[6]
    assert planned_drop > 0.04
    status = execute(robot, plan, 8)
    assert status.status == plan_status_t.SUCCEEDED, status.reason
    robot.advance(1.0)
    X = robot.sim.plant.GetFrameByName("l_grasp").CalcPoseInWorld(robot.plant_context())
    assert np.linalg.norm(X.translation() - goal.translation()) < 0.03
    assert robot.base_height() == pytest.approx(pelvis0 - planned_drop, abs=0.015)
    assert robot.sim.controller.status.controller_ok


def com_margin_of(ik, q) -> float:
    """How far the CoM of posture q is inside its feet's support polygon."""
    from scipy.spatial import ConvexHull

    ik.plant.SetPositions(ik.context, q)
    pts = [(ik.frame_pose(q, f.link) @ np.array(p))[:2] for f in ik.robot.feet.values() for p in f.sole_points]
    hull = ConvexHull(np.array(pts))
    c = ik.plant.CalcCenterOfMassPositionInWorld(ik.context, [ik.instance])[:2]
    return float(-np.max(hull.equations[:, :2] @ c + hull.equations[:, 2]))


MIRRORED = {"shz": -1, "shx": -1, "ely": 1, "elx": -1, "uwy": 1, "mwx": -1, "lwy": 1}
"""How each Atlas arm joint maps onto the other arm's under the robot's left-right mirror."""


def test_the_same_push_with_the_other_hand_is_the_mirrored_plan():
    from drake_director.config.robot_config import load_robot_config

    robot = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
    planner = JointPlanner(IkSolver(robot), exclude={j for h in robot.hands.values() for j in h.gripper_joints})
    q = planner.ik.plant.GetPositions(planner.ik.plant.CreateDefaultContext())
    for joint, value in load_postures(POSTURES, robot.joint_names)["hands_ready"].items():  # a symmetric posture
        q[planner.ik.q_index(joint)] = value
    plans = {side: planner.push(q, side, [1.0, 0.0, 0.0], 0.15, 40.0) for side in ("left", "right")}
    left, right = plans["left"], plans["right"]
    assert left.push.side == "left" and right.push.side == "right"
    np.testing.assert_allclose(left.times, right.times, atol=1e-6)
    for joint, sign in MIRRORED.items():
        l = left.positions[:, left.joint_names.index(f"l_arm_{joint}")]
        r = right.positions[:, right.joint_names.index(f"r_arm_{joint}")]
        np.testing.assert_allclose(l, sign * r, atol=0.02, err_msg=joint)


def test_a_retract_backs_the_hand_out_straight_with_small_joint_steps_and_the_robot_gets_there(robot):
    planner = planner_for(robot)
    q = robot.sim.plant.GetPositions(robot.plant_context(), robot.sim.robot_instance)
    X0 = planner.ik.frame_pose(q, "l_grasp")
    back = RigidTransform(X0.rotation(), X0.translation() - 0.12 * X0.rotation().col(1))  # out of the palm
    plan = planner.retract(q, "left", back)
    assert plan.feasible, plan.summary()
    start = np.array([q[planner.ik.q_index(name)] for name in plan.joint_names])
    steps = np.abs(np.diff(np.vstack([start, plan.positions]), axis=0))
    assert steps.max() <= 1.0  # no knot swings the arm to another branch (MAX_KNOT_STEP)
    status = execute(robot, plan, 7)
    assert status.status == plan_status_t.SUCCEEDED, status.reason
    X = robot.sim.plant.GetFrameByName("l_grasp").CalcPoseInWorld(robot.plant_context())
    assert np.linalg.norm(X.translation() - back.translation()) < 0.03


# The robot after a valve trial's full turn in grasps (feature set 4, trial 8, measured): the IK's straight
# back-out of the left hand from here swung its lower wrist 3.2 rad between knots, on every branch it tried.
AFTER_A_FULL_TURN = {
    "back_bkz": 0.000046, "back_bky": 0.006617, "back_bkx": -0.000014, "neck_ay": 0.793030, "l_arm_shz": -1.081305,
    "l_arm_shx": -1.261156, "l_arm_ely": 0.010000, "l_arm_elx": 1.148960, "l_arm_uwy": -1.784996,
    "l_arm_mwx": -0.494389, "l_arm_lwy": -1.834075, "r_arm_shz": 0.300012, "r_arm_shx": 1.300063,
    "r_arm_ely": 1.850000, "r_arm_elx": -0.499984, "r_arm_uwy": 0.000002, "r_arm_mwx": 0.000005,
    "r_arm_lwy": 0.000056, "l_leg_hpz": -0.000274, "l_leg_hpx": 0.011577, "l_leg_hpy": -0.502831,
    "l_leg_kny": 1.003783, "l_leg_aky": -0.511634, "l_leg_akx": -0.015049, "r_leg_hpz": -0.001023,
    "r_leg_hpx": 0.011996, "r_leg_hpy": -0.507500, "r_leg_kny": 1.011589, "r_leg_aky": -0.514570,
    "r_leg_akx": -0.015214, "l_finger_1_joint": 0.0, "l_finger_2_joint": 0.000059, "r_finger_1_joint": 0.000030,
    "r_finger_2_joint": 0.0}
AFTER_A_FULL_TURN_BASE = ([1.120645, -0.20731, 0.862726], [0.99484642, 0.00130508, 0.00663863, 0.1011673])


def test_a_retract_the_ik_would_swing_to_another_branch_backs_out_as_far_as_the_arm_reaches_on_its_own(robot):
    from drake_director.comms.lcmtypes import robot_state_t

    planner = planner_for(robot)
    msg = robot_state_t()
    msg.base_position, msg.base_quaternion = AFTER_A_FULL_TURN_BASE
    msg.num_joints, msg.joint_name = len(AFTER_A_FULL_TURN), list(AFTER_A_FULL_TURN)
    msg.joint_position = list(AFTER_A_FULL_TURN.values())
    msg.joint_velocity = msg.joint_effort = [0.0] * msg.num_joints
    q = planner.ik.q_from_state(msg)
    X0 = planner.ik.frame_pose(q, "l_grasp")
    back = RigidTransform(X0.rotation(), X0.translation() - 0.12 * X0.rotation().col(1))
    plan = planner.retract(q, "left", back)
    assert plan.feasible, plan.summary()
    start = np.array([q[planner.ik.q_index(name)] for name in plan.joint_names])
    steps = np.abs(np.diff(np.vstack([start, plan.positions]), axis=0))
    assert steps.max() < 0.3  # small steps on the arm's own branch
    q_end = q.copy()
    for name, value in zip(plan.joint_names, plan.positions[-1]):
        q_end[planner.ik.q_index(name)] = value
    out = (planner.ik.frame_pose(q_end, "l_grasp").translation() - X0.translation()) @ -X0.rotation().col(1)
    assert out > 0.08  # most of the way out of the palm, and the plan says how far if not all of it
    assert out > 0.115 or "as far as the arm reaches" in plan.note, (out, plan.note)


def hand_to_leg_distances(robot_config, q) -> dict[str, float]:
    """The least distance between each hand (palm and fingers) and its own
    leg's thigh and shin, in posture q."""
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.systems.framework import DiagramBuilder

    from drake_director.robot.plant import add_robot

    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    add_robot(plant, robot_config)
    plant.Finalize()
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), q)
    query = scene_graph.get_query_output_port().Eval(scene_graph.GetMyContextFromRoot(context))

    def geometries(*links):
        return [g for link in links for g in plant.GetCollisionGeometriesForBody(plant.GetBodyByName(link))]

    out = {}
    for side in ("left", "right"):
        s = side[0]
        hand = geometries(f"{s}_hand_force_torque", f"{s}_finger_1", f"{s}_finger_2")
        leg = geometries(f"{s}_uleg", f"{s}_lleg")
        out[side] = min(query.ComputeSignedDistancePairClosestPoints(a, b).distance for a in hand for b in leg)
    return out


def test_the_arms_come_down_for_the_doorway_with_straight_wrists_and_the_hands_clear_of_the_legs():
    """Where a door's push left the wrists (measured: the right at -2.87,
    -0.88, -2.97 rad), arms_down does not keep them: a hand turned across
    came down on its thigh and held the arm up."""
    from drake_director.config.robot_config import load_robot_config

    robot = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
    planner = JointPlanner(IkSolver(robot), exclude={j for h in robot.hands.values() for j in h.gripper_joints})
    ik = planner.ik
    q = ik.plant.GetPositions(ik.plant.CreateDefaultContext())
    postures = load_postures(POSTURES, robot.joint_names)
    for joint, value in postures["hands_ready"].items():
        q[ik.q_index(joint)] = value
    for joint, value in {"r_arm_uwy": -2.87, "r_arm_mwx": -0.88, "r_arm_lwy": -2.97,
                         "l_arm_uwy": 0.24, "l_arm_mwx": 1.59, "l_arm_lwy": 1.88}.items():
        q[ik.q_index(joint)] = value
    plan = planner.posture(q, postures["arms_down"])
    assert plan.feasible, plan.summary()
    q_end = q.copy()
    for name, value in zip(plan.joint_names, plan.positions[-1]):
        q_end[ik.q_index(name)] = value
    for side in ("l", "r"):
        for wrist in ("uwy", "mwx", "lwy"):
            assert q_end[ik.q_index(f"{side}_arm_{wrist}")] == pytest.approx(0.0, abs=0.05)
    clear = hand_to_leg_distances(robot, q_end)
    assert min(clear.values()) > 0.08, clear
