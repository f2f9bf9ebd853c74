"""The planning service over LCM: in one process (memq) and as its own process."""

from __future__ import annotations

import subprocess
import sys
import threading

import numpy as np
import pytest
from pydrake.math import RigidTransform

from conftest import ROOT
from drake_director.comms.lcm_handle import make_lcm
from drake_director.comms.lcmtypes import planner_response_t
from drake_director.planning.client import PlannerClient
from drake_director.planning.service import PlannerService
from drake_director.config.robot_config import load_robot_config
from ik_helpers import standing_state

ROBOT = ROOT / "models" / "atlas" / "robot.yaml"


@pytest.fixture
def in_process():
    handle = make_lcm("memq://")
    service = PlannerService(load_robot_config(ROBOT), handle)
    stop = threading.Event()
    worker = threading.Thread(target=service.answer_requests, args=(stop,), daemon=True)
    worker.start()
    client = PlannerClient(handle, service.robot.channels)
    yield service, client, handle
    stop.set()
    client.close()
    worker.join(timeout=5)


def test_reach_posture_and_footsteps_are_answered(in_process):
    service, client, _ = in_process
    state, X = standing_state()
    goal = RigidTransform(X.rotation(), X.translation() + [0.2, 0.0, 0.2])
    reach = client.reach(state, "left", goal)
    posture = client.posture(state, "hands_ready")
    walk = client.footsteps(state, [1.0, 0.0], 0.0)
    r, p, w = (f.result(timeout=60) for f in (reach, posture, walk))
    assert r.ok and r.feasible, r.summary
    assert r.trajectory.num_knots >= 2 and "l_arm_elx" in r.trajectory.joint_name
    assert all(v <= t for v, t in zip(r.check_violation, r.check_tolerance))
    assert p.ok and p.feasible, p.summary
    via = client.reach(state, "left", goal, standoff=0.1).result(timeout=60)
    assert via.ok and via.feasible, via.summary
    assert via.trajectory.num_knots > r.trajectory.num_knots
    assert w.ok and w.footsteps.num_steps >= 4
    assert service.answered == 4


def test_a_collision_aware_reach_keeps_its_distance_from_a_box(in_process):
    _, client, _ = in_process
    state, X = standing_state()
    goal = RigidTransform(X.rotation(), X.translation() + [0.3, 0.0, 0.35])
    box = (RigidTransform(X.translation() + [0.22, 0.0, 0.1]), (0.1, 0.3, 0.1))
    response = client.reach(state, "left", goal, boxes=[box], min_distance=0.03).result(timeout=120)
    assert response.ok and response.feasible, response.summary
    assert response.check_name == ["minimum distance", "left hand position"]
    assert response.trajectory.num_knots > 10


def test_an_infeasible_reach_comes_back_with_the_violated_constraint(in_process):
    _, client, _ = in_process
    state, X = standing_state()
    far = RigidTransform(X.rotation(), X.translation() + [2.0, 0.0, 0.0])
    response = client.reach(state, "left", far).result(timeout=60)
    assert response.ok and not response.feasible
    i = response.check_name.index("left hand position")
    assert response.check_violation[i] > response.check_tolerance[i]
    assert "left hand position: VIOLATED" in response.summary


@pytest.mark.parametrize("edit, error", [
    (lambda m: setattr(m, "kind", "dance"), "unknown request kind 'dance'"),
    (lambda m: setattr(m, "posture", "moonwalk"), "no posture 'moonwalk'"),
    (lambda m: setattr(m, "side", "third"), "no hand 'third'"),
    (lambda m: m.joint_position.__setitem__(0, float("nan")), "NaN or infinite"),
    (lambda m: setattr(m, "base_quaternion", [2.0, 0.0, 0.0, 0.0]), "not a unit quaternion"),
    (lambda m: setattr(m, "standoff", -0.1), "standoff must be >= 0"),
    (lambda m: (setattr(m, "refine", True), setattr(m, "avoid_collisions", True)), "cannot be combined"),
    (lambda m: (setattr(m, "kind", "footsteps"), setattr(m, "pattern", "moonwalk")), "no footstep pattern 'moonwalk'"),
    (lambda m: (setattr(m, "kind", "turn"), setattr(m, "turn_angle", 1.0)), "the turn axis is zero"),
    (lambda m: (setattr(m, "kind", "turn"), setattr(m, "turn_axis", [1.0, 0.0, 0.0])), "a turn of 0 degrees"),
    (lambda m: (setattr(m, "turn_axis", [1.0, 0.0, 0.0]), setattr(m, "turn_angle", 7.0)), "more than one revolution"),
    (lambda m: (setattr(m, "turn_axis", [1.0, 0.0, 0.0]), setattr(m, "turn_angle", 0.5)), "standoff must be > 0"),
    (lambda m: setattr(m, "back_mode", "twisted"), "unknown back mode 'twisted'"),
    (lambda m: (setattr(m, "kind", "push"), setattr(m, "push_distance", 0.1), setattr(m, "push_force", 40.0)),
     "the push direction [0.0, 0.0, 0.0] is not a finite non-zero vector"),
    (lambda m: (setattr(m, "kind", "push"), setattr(m, "push_direction", [1.0, 0.0, 0.0]),
                setattr(m, "push_distance", 0.1)), "the push force must be finite and > 0 N, got 0.0"),
    (lambda m: (setattr(m, "kind", "push"), setattr(m, "push_direction", [1.0, 0.0, 0.0]),
                setattr(m, "push_force", 40.0), setattr(m, "push_distance", 3.0)), "a push goes 0 to 1 m, not 3.0 m"),
])
def test_bad_requests_get_error_responses(in_process, edit, error):
    _, client, _ = in_process
    state, X = standing_state()
    msg = PlannerClient.request_from_state(state, "posture" if "posture" in error else "reach")
    msg.posture = "hands_ready"
    msg.side = "left"
    msg.goal_position = list(X.translation())
    edit(msg)
    response = client.request(msg).result(timeout=60)
    assert not response.ok
    assert error in response.error
    assert response.reason == planner_response_t.REASON_BAD_REQUEST  # not "out of reach": no retry shorter helps


def test_a_refined_reach_comes_back_smoothed(in_process):
    _, client, _ = in_process
    state, X = standing_state()
    goal = RigidTransform(X.rotation(), X.translation() + [0.2, 0.0, 0.25])
    plain = client.reach(state, "left", goal).result(timeout=60)
    refined = client.reach(state, "left", goal, refine=True).result(timeout=60)
    assert plain.ok and refined.ok and refined.feasible
    assert refined.trajectory.num_knots > plain.trajectory.num_knots  # resampled from the spline
    np.testing.assert_allclose(refined.trajectory.positions[-1], plain.trajectory.positions[-1], atol=1e-6)


def test_garbage_is_ignored_and_the_service_keeps_answering(in_process):
    service, client, handle = in_process
    handle.publish(service.robot.channels.planner_request, b"not a request")
    state, _ = standing_state()
    response = client.posture(state, "nominal").result(timeout=60)
    assert response.ok
    assert service.undecodable == 1


def test_the_planner_process_answers_a_second_request_while_one_is_in_flight(lcm_sandbox):
    proc = subprocess.Popen([sys.executable, "-m", "drake_director", "planner"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        assert "requests on PLANNER_REQUEST" in proc.stdout.readline()
        handle = make_lcm()
        client = PlannerClient(handle, load_robot_config(ROBOT).channels)
        state, X = standing_state()
        handle.publish("PLANNER_REQUEST", b"\x00garbage")
        first = client.reach(state, "left", RigidTransform(X.rotation(), X.translation() + [0.2, 0, 0.2]))
        second = client.posture(state, "look_down")
        a, b = first.result(timeout=120), second.result(timeout=120)
        assert a.ok and a.feasible and b.ok and b.feasible
        assert a.request_id != b.request_id
        client.close()
    finally:
        proc.terminate()
        out = proc.communicate(timeout=30)[0]
    assert "2 responses (0 of them 'busy'; 1 undecodable requests ignored)" in out


def _hand_at_end(service, state, response, side="left"):
    """The grasp frame at a plan's last knot (the joints it leaves out as in state)."""
    ik = service.ik
    q = ik.q_from_state(state)
    for name, value in zip(response.trajectory.joint_name, response.trajectory.positions[-1]):
        q[ik.q_index(name)] = value
    return ik.frame_pose(q, service.robot.hands[side].grasp_frame)


def test_a_turn_carries_the_hand_round_the_axis(in_process):
    from pydrake.common.eigen_geometry import AngleAxis
    from pydrake.math import RotationMatrix
    service, client, _ = in_process
    state, X = standing_state()
    # The arms hang at the sides: a wheel beside the left hand, its axis pointing back.
    center, axis, angle = X.translation() - [0.0, 0.15, 0.0], np.array([-1.0, 0.0, 0.0]), np.radians(-40.0)
    response = client.turn(state, "left", center, axis, angle).result(timeout=120)
    assert response.ok and response.feasible, response.error or response.summary
    assert response.trajectory.num_knots == 5  # a knot per 10 degrees after the start
    end = _hand_at_end(service, state, response)
    R = RotationMatrix(AngleAxis(angle, axis)).matrix()
    np.testing.assert_allclose(end.translation(), center + R @ (X.translation() - center), atol=0.004)
    np.testing.assert_allclose(end.rotation().matrix(), R @ X.rotation().matrix(), atol=0.04)
    # The other way round, the arm runs out of range: refused with where and why.
    refused = client.turn(state, "left", center, axis, -angle).result(timeout=120)
    assert not refused.ok and "the left hand cannot turn 40 degrees from here" in refused.error
    assert refused.reason == planner_response_t.REASON_OUT_OF_REACH  # a shorter turn may do
    # Only the arm moves: every other joint of the plan stays where it was.
    arm = set(service.robot.joint_groups["left_arm"])
    names = list(response.trajectory.joint_name)
    for name, first, last in zip(names, response.trajectory.positions[0], response.trajectory.positions[-1]):
        if name not in arm:
            assert abs(first - last) < 1e-9, name


def test_a_reach_for_a_turn_stops_at_the_pregrasp(in_process):
    service, client, _ = in_process
    state, X = standing_state()
    grasp = RigidTransform(X.rotation(), X.translation() + [0.1, 0.0, 0.1])
    center, axis = grasp.translation() + [0.0, 0.15, 0.0], np.array([-1.0, 0.0, 0.0])
    response = client.reach(state, "left", grasp, standoff=0.08, turn=(center, axis, np.radians(30.0))
                            ).result(timeout=120)
    assert response.ok and response.feasible, response.error or response.summary
    end = _hand_at_end(service, state, response)
    pregrasp = grasp.translation() - 0.08 * grasp.rotation().col(1)
    # Within the pregrasp's centimetre: it is clear of the rim, and the approach from it goes to the grasp exactly.
    np.testing.assert_allclose(end.translation(), pregrasp, atol=0.01)
    assert np.linalg.norm(end.translation() - grasp.translation()) > 0.07  # stopped short of the grasp
