"""The whole-body QP controller standing, pushed, executing, refusing and stopping plans.

All in sim time, in one process; assertions are on the plant's state and on
what the robot reports on the plan-status channel.
"""

from __future__ import annotations

import numpy as np
import pytest

from drake_director.control.qp_solvers import QpSolveError
from drake_director.comms.lcmtypes import plan_status_t
from drake_director.app.in_process import InProcessSystem
from lcm_helpers import assert_plan_status

ARMS = {
    "left": (["l_arm_shz", "l_arm_shx", "l_arm_ely", "l_arm_elx"], [-0.1, -0.5, 1.0, 1.0]),
    "right": (["r_arm_shz", "r_arm_shx", "r_arm_ely", "r_arm_elx"], [0.1, 0.5, 1.0, -1.0]),
}


@pytest.fixture
def robot():
    return InProcessSystem.sim_only(scenario="empty", base="floating")


@pytest.fixture
def robot_inline():
    """The controller in the test's process, to look inside it (it moves the
    robot as in its own process: test_controller_process.py)."""
    return InProcessSystem.sim_only(scenario="empty", base="floating", controller_process=False)


def assert_standing(run: InProcessSystem) -> None:
    assert run.base_height() > 0.8
    assert run.sim.controller.status.controller_ok
    limits = run.sim.joints.effort_limit
    for msg in run.messages.states.messages:
        assert np.all(np.abs(msg.joint_effort) <= limits + 1e-6)


def test_stands_ten_seconds_with_the_com_still(robot_inline):
    robot = robot_inline
    com0 = robot.com()
    drift = 0.0
    for _ in range(20):
        robot.advance(0.5)
        drift = max(drift, np.linalg.norm(robot.com() - com0))
    assert drift < 0.005
    assert_standing(robot)
    assert robot.messages.plan_status.last.status == plan_status_t.IDLE
    # Standing still, the feet carry the robot's weight, inside their friction cones.
    controller = robot.sim.controller.core
    forces = controller.qp.solve(controller.references).contact_forces
    plant = robot.sim.plant
    weight = plant.CalcTotalMass(robot.plant_context(), [robot.sim.robot_instance]) * 9.81
    total = sum(f.sum(axis=1) for f in forces.values())
    assert abs(total[2] - weight) < 0.02 * weight and np.linalg.norm(total[:2]) < 0.02 * weight
    for f in forces.values():
        assert np.all(f[2] >= -1e-6)
    # Standing, no inequality is active: the equality-constrained minimizer
    # (the exact solution then) answers every tick, not the QP solver.
    solver = controller.qp.solver
    assert solver.calls > 4000 and solver.shortcuts == solver.calls


@pytest.mark.parametrize("direction", [(1, 0, 0), (-1, 0, 0), (0, 1, 0)])
def test_survives_a_40_newton_second_push(direction):
    robot = InProcessSystem.sim_only(scenario="empty", base="floating", pushes=True)
    robot.advance(0.5)
    pelvis = robot.sim.plant.GetBodyByName("pelvis")
    start_xy = pelvis.EvalPoseInWorld(robot.plant_context()).translation()[:2]
    robot.sim.pusher.push(pelvis.index(), 400.0 * np.array(direction, dtype=float), 0.6, 0.1)
    moved = 0.0
    for _ in range(30):
        robot.advance(0.1)
        xy = pelvis.EvalPoseInWorld(robot.plant_context()).translation()[:2]
        moved = max(moved, np.linalg.norm(xy - start_xy))
    assert moved > 0.02  # it was pushed
    assert_standing(robot)
    final_xy = pelvis.EvalPoseInWorld(robot.plant_context()).translation()[:2]
    assert np.linalg.norm(final_xy - start_xy) < 0.02  # and came back


def hand_error_to_planned_pose(run: InProcessSystem, side: str, names, q_final) -> float:
    """Distance between the grasp frame and where the plan's final posture
    puts it, given where the rest of the robot is now."""
    plant = run.sim.plant
    context = run.plant_context()
    planned = plant.CreateDefaultContext()
    plant.SetPositions(planned, plant.GetPositions(context))
    for name, q in zip(names, q_final):
        plant.GetJointByName(name).set_angle(planned, q)
    frame = plant.GetFrameByName(run.sim.robot.hands[side].grasp_frame)
    return np.linalg.norm(frame.CalcPoseInWorld(context).translation()
                          - frame.CalcPoseInWorld(planned).translation())


@pytest.mark.parametrize("side", ["left", "right"])
def test_executes_a_reach_plan_and_stays_standing(robot, side):
    robot.advance(0.3)
    names, q_goal = ARMS[side]
    q0 = robot.joints_now(names)
    mid = (q0 + np.array(q_goal)) / 2
    robot.send_plan(7, names, [0.0, 1.0, 2.0], [q0, mid, q_goal])
    robot.advance(0.1)
    assert robot.messages.plan_status.last.status == plan_status_t.EXECUTING
    assert robot.messages.plan_status.last.plan_id == 7
    robot.advance(1.0)
    assert 0.3 < robot.messages.plan_status.last.progress < 0.8
    robot.advance(2.0)
    status = robot.messages.plan_status.last
    assert status.status == plan_status_t.SUCCEEDED, status.reason
    assert hand_error_to_planned_pose(robot, side, names, q_goal) < 0.02
    assert_standing(robot)


def test_stop_halts_a_running_plan_and_holds_the_posture(robot):
    robot.advance(0.3)
    names, q_goal = ARMS["left"]
    q0 = robot.joints_now(names)
    robot.send_plan(11, names, [0.0, 4.0], [q0, q_goal])
    robot.advance(1.5)
    robot.stop("operator pressed stop")
    robot.advance(0.2)
    held = robot.joints_now(names)
    assert robot.messages.plan_status.last.status == plan_status_t.STOPPED
    assert robot.messages.plan_status.last.plan_id == 11
    assert "operator pressed stop" in robot.messages.plan_status.last.reason
    robot.advance(2.0)
    assert np.max(np.abs(robot.joints_now(names) - held)) < 0.03
    assert np.max(np.abs(robot.joints_now(names) - np.array(q_goal))) > 0.1  # it did not finish
    assert_standing(robot)


def refusal_cases(q0):
    names = ARMS["left"][0]
    far = q0.copy()
    far[0] += 0.5
    return {
        "NaN": (names, [0.0, 1.0], [q0, [np.nan] * 4], "NaN"),
        "inf": (names, [0.0, 1.0], [q0, [np.inf] * 4], "NaN or infinite"),
        "unknown joint": (names[:3] + ["l_arm_wrist"], [0.0, 1.0], [q0, q0], "unknown joint(s) l_arm_wrist"),
        "times": (names, [0.0, 1.0, 1.0], [q0, q0, q0], "times do not increase at knot 2"),
        "start": (names, [0.0, 1.0], [far, far], "starts 0.500 from the current l_arm_shz"),
        "limits": (names, [0.0, 1.0], [q0, [q0[0], q0[1], q0[2], 3.0]], "l_arm_elx = 3.000 at knot 1 is outside"),
        "speed": (names, [0.0, 0.01], [q0, np.array(q0) + [0.0, 0.0, 0.0, 0.3]], "above its velocity limit"),
    }


@pytest.mark.parametrize("case", ["NaN", "inf", "unknown joint", "times", "start", "limits", "speed"])
def test_bad_plans_are_refused_with_a_reason_and_the_robot_stays_up(robot, case):
    robot.advance(0.3)
    q0 = robot.joints_now(ARMS["left"][0])
    names, times, positions, reason = refusal_cases(q0)[case]
    before = robot.joints_now(ARMS["left"][0])
    robot.send_plan(99, names, times, positions)
    robot.advance(1.0)
    status = robot.messages.plan_status.last
    assert status.status == plan_status_t.FAILED
    assert status.plan_id == 99
    assert reason in status.reason
    assert status.reason_code == plan_status_t.REASON_REFUSED
    assert np.max(np.abs(robot.joints_now(ARMS["left"][0]) - before)) < 0.02
    assert_standing(robot)


def test_undecodable_plan_bytes_are_reported_not_raised(robot):
    robot.lcm.publish("COMMITTED_ROBOT_PLAN", b"garbage")
    robot.advance(0.3)
    assert robot.messages.plan_status.last.status == plan_status_t.FAILED
    assert "undecodable" in robot.messages.plan_status.last.reason
    assert robot.messages.plan_status.last.reason_code == plan_status_t.REASON_UNDECODABLE
    assert_standing(robot)


def test_joint_commands_to_balanced_joints_are_refused_but_grippers_work(robot):
    robot.command(["l_arm_elx"], [1.0])
    robot.gripper("left", True)
    robot.advance(1.0)
    assert robot.messages.sim_status.last.commands_rejected == 1
    assert "follow(s) the balance controller" in robot.messages.sim_status.last.last_rejection
    assert robot.messages.sim_status.last.commands_accepted == 1
    closed = robot.sim.robot.hands["left"].gripper_closed
    assert robot.joints_now(["l_finger_1_joint"])[0] == pytest.approx(closed, abs=0.005)
    robot.gripper("left", False)
    robot.advance(1.0)
    assert robot.joints_now(["l_finger_1_joint"])[0] == pytest.approx(0.0, abs=0.005)
    assert_standing(robot)


def test_a_failing_qp_is_reported_torques_held_then_damped(robot_inline, monkeypatch):
    robot = robot_inline
    robot.advance(0.3)
    controller = robot.sim.controller

    def fail(data):
        raise QpSolveError("injected failure")

    monkeypatch.setattr(controller.core.qp.solver, "solve", fail)
    robot.advance(0.02)
    status = robot.messages.plan_status.last
    assert status.controller_ok is False
    assert "injected failure" in status.reason
    assert status.reason_code == plan_status_t.REASON_QP_FAILED
    tau_context = controller.GetMyContextFromRoot(robot.simulator.get_context())
    held = controller.GetOutputPort("actuation").Eval(tau_context).copy()
    assert np.any(held != 0.0)
    robot.advance(0.2)
    damped = controller.GetOutputPort("actuation").Eval(tau_context)
    assert np.linalg.norm(damped) < np.linalg.norm(held)
    monkeypatch.undo()
    robot.advance(0.2)
    assert robot.messages.plan_status.last.controller_ok is True
    assert robot.messages.plan_status.last.reason_code == plan_status_t.REASON_NONE


def test_a_second_plan_is_refused_while_one_runs_and_the_first_finishes(robot):
    robot.advance(0.3)
    names, q_goal = ARMS["left"]
    q0 = robot.joints_now(names)
    robot.send_plan(40, names, [0.0, 2.0], [q0, q_goal])
    robot.advance(0.5)
    robot.send_plan(41, names, [0.0, 1.0], [robot.joints_now(names), q0])
    robot.advance(0.1)
    assert_plan_status(robot, 41, plan_status_t.FAILED, "executing plan 40")
    assert robot.messages.plan_status.last.reason_code == plan_status_t.REASON_BUSY
    robot.advance(3.0)
    assert_plan_status(robot, 40, plan_status_t.SUCCEEDED)
    assert robot.messages.plan_status.last.reason_code == plan_status_t.REASON_NONE
    np.testing.assert_allclose(robot.joints_now(names), q_goal, atol=0.05)


def test_a_plan_that_would_carry_a_foot_is_refused_and_the_robot_stays_up(robot):
    """Joint plans keep both feet where they stand: bending one knee alone
    would lift that foot, which only a footstep plan may do."""
    robot.advance(0.3)
    names = ["r_leg_kny"]
    q0 = robot.joints_now(names)
    robot.send_plan(41, names, [0.0, 2.0], [q0, q0 + 0.3])
    robot.advance(1.0)
    status = robot.messages.plan_status.last
    assert status.status == plan_status_t.FAILED and status.plan_id == 41
    assert "moves the right foot" in status.reason and "walk there" in status.reason
    assert status.reason_code == plan_status_t.REASON_REFUSED
    assert np.max(np.abs(robot.joints_now(names) - q0)) < 0.02
    assert_standing(robot)


def test_a_tick_the_limits_leave_without_an_answer_is_solved_with_the_contacts_alone(robot_inline):
    """A stance knee straightening fast just past its stop: no torque within
    the limits both stops it within the look-ahead and holds the feet still.
    The QP is solved again with the dynamics and contacts alone; the torques
    come out clipped to the limits, not a failed tick."""
    robot_inline.advance(0.3)
    core = robot_inline.sim.controller.core
    qp = core.qp
    plant = qp.plant
    x = plant.GetPositionsAndVelocities(qp.context).copy()
    knee = plant.GetJointByName("l_leg_kny")
    x[knee.position_start()] = knee.position_lower_limits()[0] - 0.005
    x[plant.num_positions() + knee.velocity_start()] = -10.0
    qp.set_state(x[:plant.num_positions()], x[plant.num_positions():])
    result = qp.solve(core.references)  # (without the retry: QpSolveError, primal infeasible)
    assert qp.retries == 1
    assert np.all(np.isfinite(result.torque))
    assert np.all(np.abs(result.torque) <= qp.effort_limit + 1e-9)
