"""Plan lifecycle on the operator side: every refusal, approvals, and the
robot's status moving committed plans on (memq://, robot messages faked)."""

from __future__ import annotations

import pytest

from drake_director.core.plan_lifecycle import PlanCommitRefused, PlanManager, PlanState, ReasonCode
from drake_director.comms.lcm_handle import handle_pending, make_lcm
from drake_director.comms.lcmtypes import joint_trajectory_t, plan_status_t, planner_response_t, robot_state_t
from drake_director.config.robot_config import Channels
from lcm_helpers import Collector

JOINTS = ["back_bkz", "l_arm_shz", "l_arm_elx"]


def state(positions=(0.0, 0.1, 0.5), base=(0.0, 0.0, 0.9), utime: int = 0, session: int = 0) -> robot_state_t:
    msg = robot_state_t()
    msg.utime, msg.session_id = utime, session
    msg.base_position = list(base)
    msg.base_quaternion = [1.0, 0.0, 0.0, 0.0]
    msg.num_joints = len(JOINTS)
    msg.joint_name = list(JOINTS)
    msg.joint_position = list(positions)
    msg.joint_velocity = [0.0] * len(JOINTS)
    msg.joint_effort = [0.0] * len(JOINTS)
    return msg


def response(start=(0.0, 0.1, 0.5), feasible=True, ok=True) -> planner_response_t:
    msg = planner_response_t()
    msg.kind, msg.ok, msg.feasible = "reach", ok, feasible
    msg.error = "" if ok else "unknown posture 'dance'"
    msg.summary = "2 knots over 1 s"
    msg.num_checks = 2
    msg.check_name = ["left hand position", "balance"]
    msg.check_violation = [0.0 if feasible else 0.08, 0.0]
    msg.check_tolerance = [0.01, 0.005]
    traj = joint_trajectory_t()
    traj.num_joints, traj.joint_name = len(JOINTS), list(JOINTS)
    traj.num_knots, traj.times = 2, [0.0, 1.0]
    traj.positions = [list(start), [0.1, 0.3, 0.7]]
    msg.trajectory = traj
    return msg


class Robot:
    def __init__(self):
        self.handle = make_lcm("memq://")
        self.channels = Channels()
        self.now = state()
        self.age = 0.0
        self.manager = PlanManager(self.handle, self.channels, lambda: self.now, clock=lambda: 100.0,
                                   state_age=lambda: self.age)
        self.sent = Collector(self.handle, self.channels.plan, joint_trajectory_t)

    def status(self, plan_id: int, status: int, progress: float = 0.0, reason: str = "",
               code: int = plan_status_t.REASON_NONE) -> None:
        msg = plan_status_t()
        msg.plan_id, msg.status, msg.progress, msg.reason, msg.reason_code = plan_id, status, progress, reason, code
        self.handle.publish(self.channels.plan_status, msg.encode())
        handle_pending(self.handle)


@pytest.fixture
def robot() -> Robot:
    return Robot()


def test_a_plan_goes_from_candidate_to_succeeded(robot):
    plans = robot.manager
    seen = []
    plans.connect(lambda plan: seen.append(plan.state))
    plan = plans.add_response(response(), robot.now, "reach left")
    assert plan.state is PlanState.CANDIDATE and plan.feasible and "ok  left hand position" in plan.feasibility_text()
    plans.approve(plan, by="alice")
    assert plan.approvals[0].by == "alice" and plan.approvals[0].at == 100.0
    plans.commit(plan, by="task")
    handle_pending(robot.handle)
    assert robot.sent.last.plan_id == plan.plan_id and plan.state is PlanState.COMMITTED
    robot.status(plan.plan_id, plan_status_t.EXECUTING, 0.4)
    assert plan.state is PlanState.EXECUTING and plan.progress == 0.4
    robot.status(plan.plan_id, plan_status_t.SUCCEEDED, 1.0)
    assert plan.state is PlanState.SUCCEEDED and plan.done.done()
    assert seen == [PlanState.CANDIDATE, PlanState.APPROVED, PlanState.COMMITTED, PlanState.EXECUTING,
                    PlanState.SUCCEEDED]
    # Another plan's status does not touch it.
    robot.status(plan.plan_id + 1, plan_status_t.FAILED, reason="not mine")
    assert plan.state is PlanState.SUCCEEDED


@pytest.mark.parametrize("status, state, reason, code, reason_code", [
    (plan_status_t.FAILED, PlanState.FAILED, "joint limit exceeded", plan_status_t.REASON_REFUSED,
     ReasonCode.REFUSED),
    (plan_status_t.FAILED, PlanState.FAILED, "did not reach the final posture (error 0.120 rad)",
     plan_status_t.REASON_SHORT_OF_POSTURE, ReasonCode.SHORT_OF_POSTURE),
    (plan_status_t.FAILED, PlanState.FAILED, "the robot fell", plan_status_t.REASON_FELL, ReasonCode.FELL),
    (plan_status_t.FAILED, PlanState.FAILED, "from a newer robot", 99, ReasonCode.OTHER),
    (plan_status_t.STOPPED, PlanState.STOPPED, "operator stop", plan_status_t.REASON_NONE, ReasonCode.NONE),
    (plan_status_t.FAILED, PlanState.FAILED, "planned in another session", plan_status_t.REASON_STALE,
     ReasonCode.STALE),
    (plan_status_t.FAILED, PlanState.FAILED, "controller went silent", plan_status_t.REASON_CONTROLLER_LOST,
     ReasonCode.CONTROLLER_LOST),
    (plan_status_t.FAILED, PlanState.FAILED, "step too long", plan_status_t.REASON_OUT_OF_BOUNDS,
     ReasonCode.OUT_OF_BOUNDS),
])
def test_failed_and_stopped_plans_keep_the_robots_reason_and_its_code(robot, status, state, reason, code,
                                                                     reason_code):
    plan = robot.manager.approve(robot.manager.add_response(response(), robot.now), "bob")
    robot.manager.commit(plan, "task")
    robot.status(plan.plan_id, plan_status_t.EXECUTING, 0.1)
    assert plan.reason_code is ReasonCode.NONE
    robot.status(plan.plan_id, status, 0.3, reason, code)
    assert plan.state is state and plan.reason == reason and plan.done.done()
    assert plan.reason_code is reason_code


def test_commit_refuses_an_unapproved_plan(robot):
    plan = robot.manager.add_response(response(), robot.now)
    with pytest.raises(PlanCommitRefused, match="is not approved; approve it first"):
        robot.manager.commit(plan, "task")


def test_commit_refuses_an_infeasible_plan_without_the_override(robot):
    plan = robot.manager.approve(robot.manager.add_response(response(feasible=False), robot.now, "reach"), "bob")
    with pytest.raises(PlanCommitRefused, match=r"is infeasible \(left hand position by 0.08\); replan, or commit "
                                                r"with the override"):
        robot.manager.commit(plan, "task")
    assert plan.state is PlanState.APPROVED and robot.sent.last is None
    robot.manager.commit(plan, "carol", override_infeasible=True)
    assert plan.state is PlanState.COMMITTED and plan.approvals[-1].override and plan.approvals[-1].by == "carol"


@pytest.mark.parametrize("now, message", [
    (state(positions=(0.0, 0.1, 0.6)), r"starts 0.100 rad from the current l_arm_elx \(tolerance 0.05\); replan"),
    (state(base=(0.3, 0.0, 0.9)), r"made with the robot 0.300 m and 0.000 rad from where it is now; replan"),
    (None, r"no robot state received yet"),
])
def test_commit_refuses_a_plan_from_a_state_the_robot_has_left(robot, now, message):
    plan = robot.manager.approve(robot.manager.add_response(response(), robot.now), "bob")
    robot.now = now
    with pytest.raises(PlanCommitRefused, match=message):
        robot.manager.commit(plan, "task")
    assert plan.state is PlanState.APPROVED


def test_a_plan_is_committed_once(robot):
    plan = robot.manager.approve(robot.manager.add_response(response(), robot.now), "bob")
    robot.manager.commit(plan, "task")
    with pytest.raises(PlanCommitRefused, match="was already committed; a plan is committed once"):
        robot.manager.commit(plan, "task")
    with pytest.raises(PlanCommitRefused, match="only a candidate can be approved"):
        robot.manager.approve(plan, "bob")
    handle_pending(robot.handle)
    assert len(robot.sent.messages) == 1


def test_recommit_sends_a_copy_under_a_new_id(robot):
    plan = robot.manager.approve(robot.manager.add_response(response(), robot.now, "reach"), "bob")
    robot.manager.commit(plan, "task")
    again = robot.manager.recommit(plan, "dave")
    handle_pending(robot.handle)
    assert again.plan_id != plan.plan_id and [m.plan_id for m in robot.sent.messages] == [plan.plan_id, again.plan_id]
    assert plan.state is PlanState.FAILED and f"superseded by plan {again.plan_id}" in plan.reason
    assert plan.reason_code is ReasonCode.SUPERSEDED and again.reason_code is ReasonCode.NONE
    assert again.state is PlanState.COMMITTED and [a.by for a in again.approvals] == ["bob", "dave"]


def test_a_failed_planning_request_is_not_a_plan(robot):
    with pytest.raises(PlanCommitRefused, match="could not plan posture: unknown posture 'dance'"):
        robot.manager.add_response(response(ok=False), robot.now, "posture")


def test_a_rejected_plan_cannot_be_committed(robot):
    plan = robot.manager.add_response(response(), robot.now)
    robot.manager.reject(plan, "erin")
    assert plan.state is PlanState.FAILED and plan.reason == "rejected by erin"
    assert plan.reason_code is ReasonCode.REJECTED
    with pytest.raises(PlanCommitRefused, match="was already failed"):
        robot.manager.commit(plan, "task")


def test_commit_refuses_while_the_latest_state_is_old(robot):
    plan = robot.manager.approve(robot.manager.add_response(response(), robot.now, "reach"), "bob")
    robot.age = 1.25
    with pytest.raises(PlanCommitRefused, match=r"reach\) not sent: the latest robot state is 1.2 s old: is the "
                                                r"robot side running\? commit again when it updates"):
        robot.manager.commit(plan, "task")
    assert plan.state is PlanState.APPROVED and robot.sent.last is None
    robot.age = 0.01
    robot.manager.commit(plan, "task")
    assert plan.state is PlanState.COMMITTED


def test_a_committed_plan_names_the_state_it_was_planned_from(robot):
    start = state(utime=4_000_000, session=31337)
    plan = robot.manager.approve(robot.manager.add_response(response(), start, "reach"), "bob")
    assert (plan.start.utime, plan.start.session_id) == (4_000_000, 31337)
    robot.now = state(utime=4_500_000, session=31337)
    robot.manager.commit(plan, "task")
    handle_pending(robot.handle)
    assert (robot.sent.last.session_id, robot.sent.last.state_utime) == (31337, 4_000_000)
    # A plan without a start state names the state it was committed on.
    bare = robot.manager.approve(robot.manager.add_response(response(), None, "reach"), "bob")
    robot.manager.commit(bare, "task")
    handle_pending(robot.handle)
    assert (robot.sent.last.plan_id, robot.sent.last.session_id, robot.sent.last.state_utime) == \
        (bare.plan_id, 31337, 4_500_000)


def test_a_status_that_makes_no_sense_is_refused_and_counted(robot):
    plan = robot.manager.approve(robot.manager.add_response(response(), robot.now), "bob")
    robot.manager.commit(plan, "task")
    robot.status(plan.plan_id, 42)
    robot.handle.publish(robot.channels.plan_status, b"not a status")
    handle_pending(robot.handle)
    assert plan.state is PlanState.COMMITTED and robot.manager.refusals.count(robot.channels.plan_status) == 2
    assert "undecodable" in robot.manager.refusals.snapshot()[0].last_reason
