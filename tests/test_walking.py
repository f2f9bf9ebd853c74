"""Walking from footstep plans: forward, turning, a block, refusals, stop."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from conftest import ROOT
from drake_director.comms.lcmtypes import plan_status_t
from drake_director.control.modes import Standing, Walking
from drake_director.control.walking import Footstep, plan_walking
from drake_director.app.in_process import InProcessSystem
from drake_director.robot.sole_frames import yaw_and_normal
from drake_director.experiments.course_truth import course_outcome, course_truth
from drake_director.experiments.courses import course_scenario
from drake_director.planning.surface_footsteps import SupportTop, plan_on_surfaces, sole_points_in_sole_frames
from lcm_helpers import assert_plan_status
from walking_helpers import footstep_message, sole_poses, turn_in_place_steps


def walk(run: InProcessSystem, msg, timeout: float) -> plan_status_t:
    """Sends the plan and advances until it ends; returns the final status."""
    run.publish_plan(msg)
    run.advance(0.1)
    assert run.messages.plan_status.last.status == plan_status_t.EXECUTING, run.messages.plan_status.last.reason
    t_end = run.simulator.get_context().get_time() + timeout
    while run.simulator.get_context().get_time() < t_end:
        run.advance(0.25)
        if run.messages.plan_status.last.status != plan_status_t.EXECUTING:
            break
    return run.messages.plan_status.last


def pelvis_pose(run):
    X = run.sim.plant.GetBodyByName("pelvis").EvalPoseInWorld(run.plant_context())
    return X.translation(), RollPitchYaw(X.rotation()).yaw_angle()


def expected_pelvis(start_soles, start_pelvis_xy, steps):
    """Where the pelvis should end: at the final feet as it stood over the first ones."""
    mid0 = (start_soles["left"].translation() + start_soles["right"].translation())[:2] / 2
    final = {side: None for side in ("left", "right")}
    yaws = {}
    for side, p, yaw in steps:
        final[side] = np.asarray(p, dtype=float)
        yaws[side] = yaw
    for side in final:
        if final[side] is None:
            final[side] = start_soles[side].translation()
            yaws[side] = 0.0
    yaw = (yaws["left"] + yaws["right"]) / 2
    offset = start_pelvis_xy - mid0
    mid = (final["left"] + final["right"])[:2] / 2
    return mid + RotationMatrix.MakeZRotation(yaw).matrix()[:2, :2] @ offset, yaw


def assert_walked_to(run, soles0, pelvis0, steps, status):
    assert status.status == plan_status_t.SUCCEEDED, status.reason
    xy, yaw = pelvis_pose(run)
    want_xy, want_yaw = expected_pelvis(soles0, pelvis0[:2], steps)
    assert np.linalg.norm(xy[:2] - want_xy) < 0.05
    assert abs(yaw - want_yaw) < np.radians(5)
    assert run.sim.controller.status.controller_ok
    assert xy[2] > 0.8


def standing_robot(controller_process: bool = True) -> InProcessSystem:
    run = InProcessSystem.sim_only(scenario="empty", base="floating", controller_process=controller_process)
    run.advance(0.5)
    return run


@pytest.fixture
def robot():
    return standing_robot()


@pytest.fixture
def robot_inline():
    """The controller in the test's process, to look inside it (it moves the
    robot as in its own process: test_controller_process.py)."""
    return standing_robot(controller_process=False)


def test_walks_six_steps_one_and_a_half_metres_forward(robot):
    soles, (pelvis0, _) = sole_poses(robot), pelvis_pose(robot)
    yl, yr = soles["left"].translation()[1], soles["right"].translation()[1]
    x0 = soles["left"].translation()[0]
    steps = [(side, [x0 + 0.25 * (k + 1), yl if side == "left" else yr, 0.0], 0.0)
             for k, side in enumerate(["left", "right"] * 3)]
    status = walk(robot, footstep_message(1, steps), 20.0)
    assert_walked_to(robot, soles, pelvis0, steps, status)
    assert pelvis_pose(robot)[0][0] > 1.3


def test_in_single_support_only_the_stance_foot_carries_the_robot(robot_inline):
    robot = robot_inline
    soles = sole_poses(robot)
    x0 = soles["left"].translation()[0]
    steps = [("left", [x0 + 0.2, soles["left"].translation()[1], 0.0], 0.0)]
    robot.publish_plan(footstep_message(1, steps))
    robot.advance(0.05)
    controller = robot.sim.controller.core
    assert isinstance(controller.mode, Walking)
    swing = next(phase for phase in controller.mode.walk.phases if phase.swing)
    assert swing.swing == "left"
    now = robot.simulator.get_context().get_time()
    robot.advance(0.5 * (swing.start + swing.end) - now)
    # The QP of this tick (as the controller solved it, from the same state).
    result = controller.qp.solve(controller.references)
    forces = result.contact_forces
    assert np.all(forces["left"] == 0.0)
    weight = robot.sim.plant.CalcTotalMass(robot.plant_context(), [robot.sim.robot_instance]) * 9.81
    assert forces["right"][2].sum() == pytest.approx(weight, rel=0.2)
    assert np.all(forces["right"][2] >= -1e-6)
    assert len(result.beta) == controller.qp.n_beta
    robot.advance(3.0)
    assert robot.messages.plan_status.last.status == plan_status_t.SUCCEEDED, robot.messages.plan_status.last.reason
    # Back on both feet, both carry weight again.
    assert isinstance(controller.mode, Standing)
    forces = controller.qp.solve(controller.references).contact_forces
    assert forces["left"][2].sum() > 0.2 * weight and forces["right"][2].sum() > 0.2 * weight
    # The benchmark's counts cover every stance's solver, single support too.
    timings = robot.sim.controller.timings()
    assert timings["calls"] == len(timings["tick_ms"]) + 2  # (+ the two solves above)
    assert 0 < timings["shortcuts"] <= timings["calls"]


def test_the_interpolated_body_references_are_the_zmp_plan(robot_inline):
    robot = robot_inline
    soles = sole_poses(robot)
    y = {side: soles[side].translation()[1] for side in soles}
    x0 = soles["left"].translation()[0]
    steps = [(side, [x0 + 0.25 * (k + 1), y[side], 0.0], 0.0) for k, side in enumerate(["left", "right"] * 2)]
    robot.publish_plan(footstep_message(1, steps))
    robot.advance(0.01)
    walk = robot.sim.controller.core.mode.walk
    worst = np.zeros((3, 4))
    for t in np.random.default_rng(0).uniform(walk.phases[0].start, walk.duration, 500):
        exact = [np.r_[walk.com_xy.value(t).ravel(), walk.com_z.value(t)[0, 0], walk.yaw.value(t)[0, 0]],
                 np.r_[walk.com_xy_dot.value(t).ravel(), walk.com_z.EvalDerivative(t, 1)[0, 0],
                       walk.yaw.EvalDerivative(t, 1)[0, 0]],
                 np.r_[walk.com_xy_ddot.value(t).ravel(), walk.com_z.EvalDerivative(t, 2)[0, 0],
                       walk.yaw.EvalDerivative(t, 2)[0, 0]]]
        worst = np.maximum(worst, np.abs(np.array(walk.body_references(t)) - exact))
    assert np.all(worst[0] < 1e-8) and np.all(worst[1] < 1e-6) and np.all(worst[2] < 1e-3), worst
    # Outside the plan the references hold its ends.
    end = walk.body_references(walk.duration)
    assert np.array_equal(walk.body_references(walk.duration + 1.0)[0], end[0])


def test_turns_ninety_degrees_in_place(robot):
    soles, (pelvis0, _) = sole_poses(robot), pelvis_pose(robot)
    steps = turn_in_place_steps(soles, np.pi / 2, 3)
    status = walk(robot, footstep_message(2, steps), 20.0)
    assert_walked_to(robot, soles, pelvis0, steps, status)


def block_scenario(tmp_path, height: float) -> str:
    """The block scenario with the block made ``height`` tall."""
    if height == 0.15:
        return "block"
    sdf = (ROOT / "models" / "world" / "block.sdf").read_text()
    sdf = sdf.replace("0.4 1.2 0.15", f"0.4 1.2 {height}").replace("0 0 0.075 0 0 0", f"0 0 {height / 2} 0 0 0")
    (tmp_path / "block.sdf").write_text(sdf)
    scenario = (ROOT / "diagrams" / "block.scenario.yaml").read_text().replace(
        "package://drake_director_models/world/block.sdf", f"file://{tmp_path / 'block.sdf'}")
    path = tmp_path / "block.scenario.yaml"
    path.write_text(scenario)
    return str(path)


@pytest.mark.parametrize("height", [pytest.param(0.15, marks=pytest.mark.long), 0.20])  # the higher in the default suite
def test_steps_up_onto_and_down_from_a_block(tmp_path, height):
    run = InProcessSystem.sim_only(scenario=block_scenario(tmp_path, height), base="floating")
    run.advance(0.5)
    soles, (pelvis0, _) = sole_poses(run), pelvis_pose(run)
    yl, yr = soles["left"].translation()[1], soles["right"].translation()[1]
    # Block from x = 0.25 to 0.65; feet land fully on and past it.
    up = [("left", [0.41, yl, height], 0.0), ("right", [0.41, yr, height], 0.0)]
    status = walk(run, footstep_message(3, up, swing_height=0.1, step_duration=1.0, transfer=0.8), 15.0)
    assert status.status == plan_status_t.SUCCEEDED, status.reason
    for frame in sole_poses(run).values():
        assert frame.translation()[2] == pytest.approx(height, abs=0.01)
    assert pelvis_pose(run)[0][2] > 0.8 + height
    # To its edge, then down one foot beside the other (a stride down is
    # bounded: StepLimits.drop_travel).
    down = [("left", [0.49, yl, height], 0.0), ("right", [0.49, yr, height], 0.0),
            ("left", [0.80, yl, 0.0], 0.0), ("right", [0.80, yr, 0.0], 0.0)]
    status = walk(run, footstep_message(4, down, swing_height=0.1, step_duration=1.0, transfer=0.8), 20.0)
    assert_walked_to(run, soles, pelvis0, up + down, status)
    for frame in sole_poses(run).values():
        assert frame.translation()[2] == pytest.approx(0.0, abs=0.01)


def refusal(soles, case):
    yl, yr = soles["left"].translation()[1], soles["right"].translation()[1]
    x = soles["left"].translation()[0]
    cases = {
        "too long": ([("left", [x + 0.8, yl, 0.0], 0.0)], {}, "forward of the stance foot is outside"),
        "crossing": ([("left", [x + 0.2, yr - 0.1, 0.0], 0.0)], {}, "feet would cross"),
        "too high": ([("left", [x + 0.2, yl, 0.4], 0.0)], {}, "height change exceeds"),
        "turn": ([("left", [x + 0.1, yl, 0.0], 1.5)], {}, "turns +1.50 rad"),
        "same foot": ([("left", [x + 0.2, yl, 0.0], 0.0), ("left", [x + 0.4, yl, 0.0], 0.0)], {},
                      "steps must alternate feet"),
        "fast": ([("left", [x + 0.2, yl, 0.0], 0.0)], {"step_duration": 0.05}, "step duration 0.05 s"),
        "NaN": ([("left", [x + 0.2, np.nan, 0.0], 0.0)], {}, "NaN"),
        "unknown foot": ([("middle", [x + 0.2, 0.0, 0.0], 0.0)], {}, "names foot 'middle'"),
        # 0.74 m onto a face tilted 12 degrees (fine on the level: max_swing_travel is 0.75 m).
        "long onto a tilt": ([("right", [x + 0.3, yr, 0.0], 0.0),
                              ("left", [x + 0.74, yl, 0.0], 0.0, [math.sin(0.21), 0.0, math.cos(0.21)])], {},
                             "more than 0.45 m from or onto a surface tilted 12 deg"),
    }
    return cases[case]


@pytest.mark.parametrize("case", ["too long", "crossing", "too high", "turn", "same foot", "fast",
                                  "NaN", "unknown foot", "long onto a tilt"])
def test_impossible_footstep_plans_are_refused_and_the_robot_stays(robot, case):
    soles = sole_poses(robot)
    steps, timing, reason = refusal(soles, case)
    robot.publish_plan(footstep_message(9, steps, **timing))
    robot.advance(0.5)
    status = robot.messages.plan_status.last
    assert status.status == plan_status_t.FAILED
    assert status.plan_type == "footsteps"
    assert reason in status.reason
    assert status.reason_code == plan_status_t.REASON_REFUSED
    after = sole_poses(robot)
    for side in soles:
        assert np.linalg.norm(after[side].translation() - soles[side].translation()) < 0.005
    assert robot.sim.controller.status.controller_ok


def test_a_plan_is_refused_while_another_runs(robot):
    soles = sole_poses(robot)
    yl = soles["left"].translation()[1]
    x = soles["left"].translation()[0]
    robot.publish_plan(footstep_message(20, [("left", [x + 0.2, yl, 0.0], 0.0)]))
    robot.advance(0.2)
    robot.publish_plan(footstep_message(21, [("left", [x + 0.1, yl, 0.0], 0.0)]))
    robot.advance(0.1)
    assert_plan_status(robot, 21, plan_status_t.FAILED, "executing plan 20")
    assert robot.messages.plan_status.last.reason_code == plan_status_t.REASON_BUSY
    # The running plan goes on to the end.
    robot.advance(3.0)
    assert_plan_status(robot, 20, plan_status_t.SUCCEEDED)
    assert sole_poses(robot)["left"].translation()[0] == pytest.approx(x + 0.2, abs=0.02)


def test_stop_while_walking_puts_the_foot_down_and_balances(robot):
    soles = sole_poses(robot)
    yl = soles["left"].translation()[1]
    x = soles["left"].translation()[0]
    robot.publish_plan(footstep_message(
        30, [("left", [x + 0.3, yl, 0.0], 0.0)], swing_height=0.1, step_duration=1.5))
    robot.advance(0.6 + 0.5)  # mid-swing
    lifted = sole_poses(robot)["left"].translation()
    assert lifted[2] > 0.05
    robot.stop("operator stop")
    robot.advance(0.2)
    assert robot.messages.plan_status.last.status == plan_status_t.STOPPED
    robot.advance(2.0)
    # Put down about where it was stopped, not where the plan was going.
    landed = sole_poses(robot)["left"].translation()
    assert np.linalg.norm(landed[:2] - lifted[:2]) < 0.05
    assert robot.messages.plan_status.last.status == plan_status_t.STOPPED
    for frame in sole_poses(robot).values():
        assert frame.translation()[2] == pytest.approx(0.0, abs=0.01)
    assert robot.sim.controller.status.controller_ok
    assert pelvis_pose(robot)[0][2] > 0.8


def tilted_block_scenario(tmp_path, pitch_deg: float, top=(0.40, 0.0, 0.15)):
    """A 0.4 x 0.8 m block whose top (centre ``top``) is pitched ``pitch_deg``
    about y (negative: rising away from the robot)."""
    R = RollPitchYaw(0.0, np.radians(pitch_deg), 0.0).ToRotationMatrix()
    centre = np.asarray(top) - R @ np.array([0.0, 0.0, 0.2])
    (tmp_path / "tilted.sdf").write_text(f"""<?xml version="1.0"?><sdf version="1.7"><model name="tilted">
<link name="tilted"><collision name="c"><geometry><box><size>0.4 0.8 0.4</size></box></geometry>
<drake:proximity_properties><drake:mu_static>1.0</drake:mu_static><drake:mu_dynamic>1.0</drake:mu_dynamic>
</drake:proximity_properties></collision><visual name="v"><geometry><box><size>0.4 0.8 0.4</size></box></geometry>
</visual></link></model></sdf>""")
    path = tmp_path / "tilted.scenario.yaml"
    path.write_text(f"""include: atlas_on_ground
name: tilted block
description: a block with a tilted top
base: floating
directives:
  - add_model:
      name: tilted
      file: file://{tmp_path / 'tilted.sdf'}
  - add_weld:
      parent: world
      child: tilted::tilted
      X_PC:
        translation: [{centre[0]}, {centre[1]}, {centre[2]}]
        rotation: !Rpy {{ deg: [0.0, {pitch_deg}, 0.0] }}
""")
    return str(path), R.col(2)


def test_steps_onto_a_block_tilted_fifteen_degrees_with_the_soles_on_its_face(tmp_path):
    scenario, normal = tilted_block_scenario(tmp_path, -15.0)
    run = InProcessSystem.sim_only(scenario=scenario, base="floating")
    run.advance(0.5)
    soles = sole_poses(run)
    yl, yr = soles["left"].translation()[1], soles["right"].translation()[1]
    up = [("left", [0.40, yl, 0.15], 0.0, normal), ("right", [0.40, yr, 0.15], 0.0, normal)]
    status = walk(run, footstep_message(3, up, swing_height=0.12, step_duration=1.0, transfer=0.8), 15.0)
    assert status.status == plan_status_t.SUCCEEDED, status.reason
    for X in sole_poses(run).values():
        assert X.translation()[2] == pytest.approx(0.15, abs=0.01)
        tilt = np.degrees(np.arccos(np.clip(X.rotation().col(2) @ normal, -1.0, 1.0)))
        assert tilt < 2.0  # flat on the tilted face
    assert pelvis_pose(run)[0][2] > 0.95
    assert run.sim.controller.status.controller_ok


def test_stepping_off_a_block_tilted_toes_up_the_pelvis_lowers_the_landing_hip(tmp_path):
    """A valley field's last row: a block whose top rises 12 degrees toward
    its far edge. Planned up onto it and down off that edge, the robot
    steps down with its stance ankle bent by the tilt already; the pelvis
    rolls the landing leg's hip down, the foot reaches the ground where
    planned, and the robot ends standing beyond the block."""
    pitch = -12.0
    scenario, _ = tilted_block_scenario(tmp_path, pitch, top=(0.55, 0.0, 0.16))
    run = InProcessSystem.sim_only(scenario=scenario, base="floating")
    run.advance(0.5)
    plant, robot = run.sim.plant, run.sim.robot
    R = RollPitchYaw(0.0, np.radians(pitch), 0.0).ToRotationMatrix()
    top = SupportTop(RigidTransform(R, [0.55, 0.0, 0.16]), (0.4, 0.8))
    sole = sole_points_in_sole_frames(plant, run.plant_context(), robot.feet)
    steps, _ = plan_on_surfaces(sole_poses(run), [top], np.array([1.25, 0.0]), 0.0, robot.balance.steps, sole,
                                ground_z=0.0)
    assert [s.X_WS.translation()[2] > 0.1 for s in steps].count(True) >= 2  # up onto the block, then down
    run.publish_plan(footstep_message(7, [(s.side, s.X_WS.translation(), *yaw_and_normal(s.X_WS.rotation()))
                                          for s in steps], swing_height=0.1, step_duration=1.0, transfer=0.8))
    roll, t_end = 0.0, run.time + 30.0
    while run.time < t_end:
        run.advance(0.05)
        soles = sole_poses(run)
        heights = sorted(X.translation()[2] for X in soles.values())
        if heights[1] > 0.1 and heights[0] < 0.1:  # one foot on the block, the other below it
            X_WP = plant.GetBodyByName("pelvis").EvalPoseInWorld(run.plant_context())
            roll = max(roll, abs(float(np.degrees(RollPitchYaw(X_WP.rotation()).roll_angle()))))
        status = run.messages.plan_status.last
        if status is not None and status.plan_id == 7 and status.status != plan_status_t.EXECUTING:
            break
    assert status.status == plan_status_t.SUCCEEDED, status.reason
    for X in sole_poses(run).values():
        assert X.translation()[2] == pytest.approx(0.0, abs=0.01) and X.translation()[0] > 0.75 + 0.1
    assert pelvis_pose(run)[0][2] > 0.8
    assert roll > 5.0, f"the pelvis rolled only {roll:.1f} deg"
    assert run.sim.controller.status.controller_ok


def test_a_foot_that_lands_off_its_foothold_stops_the_plan_with_the_reason(tmp_path):
    """The plan was made for a 0.10 m block (a bad fit); the block is 0.15 m:
    the foot comes down on it 5 cm above its foothold, the plan stops there
    and says so, and the robot stands on its feet where they are."""
    run = InProcessSystem.sim_only(scenario=block_scenario(tmp_path, 0.15), base="floating")
    run.advance(0.5)
    soles = sole_poses(run)
    yl, yr = soles["left"].translation()[1], soles["right"].translation()[1]
    up = [("left", [0.41, yl, 0.10], 0.0), ("right", [0.41, yr, 0.10], 0.0)]
    status = walk(run, footstep_message(5, up, swing_height=0.1, step_duration=1.0, transfer=0.8), 15.0)
    assert status.status == plan_status_t.FAILED
    assert status.reason_code == plan_status_t.REASON_FOOT_OFF_SURFACE
    miss = float(re.search(r"step 0 \(left foot\) landed ([0-9.]+) m from its planned foothold", status.reason)[1])
    assert miss == pytest.approx(0.05, abs=0.005)
    assert "refit the surfaces and plan a recovery step" in status.reason
    run.advance(2.0)
    after = sole_poses(run)
    assert after["left"].translation()[2] == pytest.approx(0.15, abs=0.01)  # on the block, as it is
    assert after["right"].translation()[2] == pytest.approx(0.0, abs=0.01)  # the next step never lifted
    assert run.sim.controller.status.controller_ok
    assert pelvis_pose(run)[0][2] > 0.8


def test_stepping_off_a_running_board_the_trailing_foot_rolls_onto_its_toes():
    """Egress trial 4's 0.237 m board: the plan takes both feet to its edge
    and down one beside the other; before the trailing foot lifts, its heel
    rises about its toes (flat, its ankle would reach its limit and hold the
    body back from the lower foot), and the robot ends standing clear."""
    scenario, _ = course_scenario("egress", 4)
    run = InProcessSystem.sim_only(scenario=scenario, base="floating")
    run.advance(0.5)
    plant, feet = run.sim.plant, run.sim.robot.feet
    board = course_truth(plant, run.plant_context(), "egress")[0]
    top = SupportTop(board.X_WT, tuple(board.size))
    out = -board.X_WT.rotation().col(0)[:2]
    goal = (float(np.max(top.corners()[:, :2] @ out)) + 0.5) * out
    sole = sole_points_in_sole_frames(plant, run.plant_context(), feet)
    steps, _ = plan_on_surfaces(sole_poses(run), [top], goal, math.atan2(out[1], out[0]), run.sim.robot.balance.steps,
                                sole, ground_z=0.0)
    board_z = board.X_WT.translation()[2]
    trailing = [s for s in steps if s.X_WS.translation()[2] < 0.01][1].side
    toe = np.array([np.max(sole[:, 0]), 0.0, 0.0])
    frame = plant.GetFrameByName(feet[trailing].sole_frame)
    toe_start = frame.CalcPoseInWorld(run.plant_context()) @ toe
    run.publish_plan(footstep_message(6, [(s.side, s.X_WS.translation(), yaw_and_normal(s.X_WS.rotation())[0])
                                          for s in steps], swing_height=0.1, step_duration=1.0, transfer=0.8))
    heel_lift, t_end = 0.0, run.time + 25.0
    while run.time < t_end:
        run.advance(0.02)
        X = frame.CalcPoseInWorld(run.plant_context())
        toe_at = X @ toe
        if np.linalg.norm(toe_at[:2] - toe_start[:2]) > 0.05:
            toe_start = toe_at  # a step on the board moved it; the roll comes at the edge
        elif abs(toe_at[2] - board_z) < 0.01:  # the toe still on the board
            heel_lift = max(heel_lift, float(np.degrees(np.arcsin(np.clip(X.rotation().col(0)[2] * -1.0, -1, 1)))))
        status = run.messages.plan_status.last
        if status is not None and status.plan_id == 6 and status.status != plan_status_t.EXECUTING:
            break
    assert status.status == plan_status_t.SUCCEEDED, status.reason
    assert heel_lift > 8.0, f"the trailing heel rose only {heel_lift:.1f} deg"
    outcome = course_outcome("egress", plant, run.plant_context(), robot=run.sim.robot)
    assert outcome.success, outcome.reasons


def test_off_a_top_rising_to_the_stance_toe_the_body_lowers_half_in_the_swing_and_half_after():
    """The stance foot on a top rising 14 degrees toward its toe has its ankle
    bent by the tilt already: stepping 0.15 m down beside it, the CoM makes
    half its descent while that one leg carries it, the rest with both feet
    down. Beside a level top the whole descent comes in the swing."""
    def descent(pitch_deg: float) -> tuple[float, float]:
        R = RollPitchYaw(0.0, np.radians(pitch_deg), 0.0).ToRotationMatrix()
        soles = {"left": RigidTransform(R, [0.62, 0.11, 0.15]), "right": RigidTransform(R, [0.5, -0.11, 0.15])}
        steps = [Footstep("right", RigidTransform([0.82, -0.11, 0.0]), 0.1, 1.0, 0.8),
                 Footstep("left", RigidTransform([0.82, 0.11, 0.0]), 0.1, 1.0, 0.8)]
        walk = plan_walking(1, steps, soles, {s: RigidTransform() for s in soles}, np.array([0.56, 0.0, 1.0]),
                            np.zeros(3), 0.0, 1.0)
        swing = next(p for p in walk.phases if p.step == 0)
        after = walk.phases[walk.phases.index(swing) + 1]  # the next weight transfer, both feet down
        z = lambda t: float(walk.com_z.value(t)[0, 0])  # noqa: E731
        return z(swing.start) - z(swing.end), z(swing.start) - z(after.end)

    in_swing, by_transfer = descent(-14.0)
    level_in_swing, _ = descent(0.0)
    assert level_in_swing == pytest.approx(0.8 * 0.15, abs=0.005)  # CLIMB_SHARE of the way above the lower foot
    assert in_swing == pytest.approx(0.5 * level_in_swing, abs=0.005)
    assert by_transfer == pytest.approx(level_in_swing, abs=0.005)
