"""The task library against the real planner, with the robot's messages
played by the test (memq://): planning, approval, commit, the recommit
prompt, fitting, parameters, nested sequences and task parameters."""

from __future__ import annotations

import math
import threading
import time

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from drake_director.app.compose import operator_app
from drake_director.core.clock import PolledClock
from drake_director.core.fitting import FitResult
from drake_director.core.affordances import make_affordance
from drake_director.core.plan_lifecycle import PlanState
from drake_director.core.scripted_operator import Rule, ScriptedOperator
from drake_director.tasks import (ApprovePlan, CommitPlan, Delay, FitAffordance, Gripper, PlanFootsteps,
                                              PlanPosture, RunSequence, SetParameter, StopRobot, UserPrompt, WaitFor,
                                              WaitForExecution)
from drake_director.core.task_queue import TaskQueue
from drake_director.core.tasks import Param
from drake_director.comms.lcm_handle import make_lcm, subscribe
from drake_director.comms.lcmtypes import (footstep_plan_t, gripper_command_t, joint_trajectory_t, plan_status_t,
                                     robot_stop_t)
from drake_director.planning.service import PlannerService
from drake_director.config.robot_config import load_robot_config
from conftest import ROOT
from ik_helpers import standing_state
from lcm_helpers import Collector


class Desk:
    """An App, the planner service and a robot that only reports its state
    and confirms stops."""

    def __init__(self):
        self.handle = make_lcm("memq://")
        self.robot = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
        self.channels = self.robot.channels
        self.sent = {name: Collector(self.handle, getattr(self.channels, name), t) for name, t in
                     (("plan", joint_trajectory_t), ("footsteps", footstep_plan_t),
                      ("gripper", gripper_command_t), ("stop", robot_stop_t))}
        self.app = operator_app(self.robot, self.handle, sequence_paths=[ROOT / "task_sequences"])
        self.service = PlannerService(self.robot, self.handle)
        self._stop = threading.Event()
        self._worker = threading.Thread(target=self.service.answer_requests, args=(self._stop,), daemon=True)
        self._worker.start()
        self.state, self.X_grasp = standing_state()
        self._reporter = threading.Thread(target=self._report_state, daemon=True)  # as a robot does, at 20 Hz
        self._reporter.start()
        self.app.robot_link.wait_for_state(5)
        subscribe(self.handle, self.channels.stop, self._confirm_stop)

    def _report_state(self) -> None:
        while True:
            self.handle.publish(self.channels.state, self.state.encode())
            if self._stop.wait(0.05):
                return

    def _confirm_stop(self, data: bytes) -> None:
        msg = plan_status_t()
        msg.status, msg.stop_id = plan_status_t.STOPPED, robot_stop_t.decode(data).stop_id
        self.handle.publish(self.channels.plan_status, msg.encode())

    def queue(self, tasks, params=None) -> TaskQueue:
        return TaskQueue("test", tasks, self.app.task_loop, app=self.app, params=params)

    def status(self, plan_id: int, status: int, reason: str = "") -> None:
        msg = plan_status_t()
        msg.plan_id, msg.status, msg.reason = plan_id, status, reason
        self.handle.publish(self.channels.plan_status, msg.encode())

    def close(self) -> None:
        self._stop.set()
        self._worker.join(timeout=10)
        self._reporter.join(timeout=10)
        self.app.close()


@pytest.fixture
def desk():
    d = Desk()
    yield d
    d.close()


def wait_until(condition, timeout=30.0):
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.005)


def test_plan_approve_commit_and_wait_with_a_recommit(desk):
    tasks = [PlanPosture(posture="hands_ready", plan="p"), ApprovePlan(plan="p"), CommitPlan(plan="p"),
             WaitForExecution(plan="p", timeout=0.2)]
    queue = desk.queue(tasks)
    operator = ScriptedOperator([Rule("has not finished", "recommit", times=1),
                                 Rule("has not finished", "keep waiting")], name="frank").attach(queue)
    queue.start()
    wait_until(lambda: len(desk.sent["plan"].messages) == 2)  # the first never got an answer: recommitted
    first, second = desk.sent["plan"].messages
    assert first.plan_id != second.plan_id
    desk.status(second.plan_id, plan_status_t.SUCCEEDED)
    assert queue.wait(10) == "finished", queue.message
    plan = queue.context.store.plans["p"]
    assert plan.plan_id == second.plan_id and plan.state is PlanState.SUCCEEDED
    assert [a.by for a in plan.approvals] == ["frank", "frank"]
    assert [answer for _, answer in operator.answered][:2] == ["accept", "recommit"]
    assert set(answer for _, answer in operator.answered[2:]) <= {"keep waiting"}
    assert "Approve plan" in operator.answered[0][0] and "feasible" in operator.answered[0][0]


def test_a_plan_whose_arm_moved_while_it_was_approved_is_made_again_once_the_arm_is_still(desk):
    """The arm still settling (as after a push, its joints compliant): the
    first plan's start is left behind by the time it is committed; it is
    made again only once the arm has come still, from where it stopped, and
    that one is sent."""
    from drake_director.tasks import PlanApproveCommit

    joint = desk.state.joint_name.index("r_arm_elx")
    queue = desk.queue([PlanApproveCommit(planner=PlanPosture(posture="hands_ready", plan="p"))])
    lines = []
    queue.connect(lambda event: lines.append(event.message) if event.kind == "log" else None)
    queue.start()
    wait_until(lambda: queue.prompt is not None)  # the first plan, made with the arm still, asks for approval
    start = desk.state.joint_position[joint]
    for _ in range(6):  # the elbow bends at 1 rad/s while the operator looks, and goes on as they accept
        desk.state.joint_velocity[joint] = -1.0
        desk.state.joint_position[joint] -= 0.05
        time.sleep(0.05)
    queue.answer("accept")
    for _ in range(14):
        desk.state.joint_position[joint] -= 0.05
        time.sleep(0.05)
    desk.state.joint_velocity[joint] = 0.0  # still, 1 rad on
    wait_until(lambda: queue.prompt is not None and "Approve" in queue.prompt.message)
    queue.answer("accept")
    assert queue.wait(30) == "finished", queue.message
    assert any("planning it again" in line for line in lines), lines
    wait_until(lambda: desk.sent["plan"].messages)  # delivered by the LCM thread
    (sent,) = desk.sent["plan"].messages
    assert sent.positions[0][list(sent.joint_name).index("r_arm_elx")] == pytest.approx(start - 1.0, abs=1e-6)


def test_a_rejected_plan_pauses_and_replanning_continues(desk):
    tasks = [PlanPosture(posture="hands_ready", plan="p"), ApprovePlan(plan="p"), CommitPlan(plan="p")]
    queue = desk.queue(tasks)
    ScriptedOperator([Rule("Approve", "reject", times=1)]).attach(queue)
    queue.start()
    assert queue.wait(30) == "paused" and "rejected: plan again" in queue.message
    rejected = queue.context.store.plans["p"]
    assert rejected.state is PlanState.FAILED
    queue.resume()  # re-running the approval of a rejected plan fails with the reason
    assert queue.wait(10) == "paused" and "only a candidate can be approved" in queue.message
    queue.select(0)
    queue.resume()
    assert queue.wait(30) == "finished"
    wait_until(lambda: desk.sent["plan"].last is not None)  # delivered by the pump thread
    assert desk.sent["plan"].last.plan_id == queue.context.store.plans["p"].plan_id != rejected.plan_id


def test_a_robot_failure_fails_the_wait_with_the_robots_reason(desk):
    tasks = [PlanPosture(posture="hands_ready", plan="p"), CommitPlan(plan="p", autonomous=True),
             WaitForExecution(plan="p", timeout=30)]
    queue = desk.queue(tasks)
    queue.start()
    wait_until(lambda: desk.sent["plan"].last is not None)
    desk.status(desk.sent["plan"].last.plan_id, plan_status_t.FAILED, "start too far from the current state")
    assert queue.wait(10) == "paused"
    assert "failed: start too far from the current state" in queue.message
    assert queue.context.store.plans["p"].approvals[0].by == "autonomy"


def test_committing_an_unapproved_plan_pauses_with_the_reason(desk):
    queue = desk.queue([PlanPosture(posture="hands_ready", plan="p"), CommitPlan(plan="p")])
    queue.start()
    assert queue.wait(30) == "paused" and "is not approved; approve it first" in queue.message
    assert desk.sent["plan"].last is None


def test_an_unknown_posture_is_a_planner_failure_shown_to_the_operator(desk):
    queue = desk.queue([PlanPosture(posture="dance", plan="p")])
    queue.start()
    assert queue.wait(30) == "paused" and "could not plan go to posture dance" in queue.message


def test_footsteps_to_an_affordance_stance_frame(desk):
    # A valve 1.5 m ahead, facing the robot: stand in front of it to use the left hand.
    X_valve = RigidTransform(RotationMatrix.MakeYRotation(-math.pi / 2), [1.5, 0.3, 1.0])
    valve = desk.app.affordances.add(make_affordance("ring", "valve", X_valve))
    stance = valve.frame_pose("stance_left")
    np.testing.assert_allclose(stance.rotation().col(0), [1.0, 0.0, 0.0], atol=1e-9)  # facing the wall
    assert abs(stance.translation()[2] - 0.1) < 1e-9  # on a floor 0.9 m below the valve
    queue = desk.queue([PlanFootsteps(affordance="valve", frame="stance_left", plan="walk"),
                        CommitPlan(plan="walk", autonomous=True)])
    queue.start()
    assert queue.wait(30) == "finished", queue.message
    wait_until(lambda: desk.sent["footsteps"].last is not None)
    steps = desk.sent["footsteps"].last
    assert steps.num_steps >= 2 and steps.plan_id == queue.context.store.plans["walk"].plan_id
    mid = (np.array(steps.position[-1]) + np.array(steps.position[-2])) / 2
    np.testing.assert_allclose(mid[:2], stance.translation()[:2], atol=0.05)

def test_a_stance_between_two_objects_can_face_the_point_between_them(desk):
    # A plug in its socket on a wall 1.5 m ahead and the empty socket 0.4 m to its left: the right hand's
    # stance between the two stands left of both, and turned toward the point between them it sees both.
    wall = RotationMatrix.MakeZRotation(math.pi)  # a socket's and a plug's x point out of the wall
    plug = desk.app.affordances.add(make_affordance("plug", "plug", RigidTransform([1.5, 0.0, 1.1])))
    desk.app.affordances.add(make_affordance("socket", "socket", RigidTransform(wall, [1.5, 0.4, 1.1])))
    square = plug.frame_pose("stance_right")
    queue = desk.queue([PlanFootsteps(affordance="plug", frame="stance_right", midway="socket", face_between=True,
                                      plan="walk"), CommitPlan(plan="walk", autonomous=True)])
    queue.start()
    assert queue.wait(30) == "finished", queue.message
    wait_until(lambda: desk.sent["footsteps"].last is not None)
    steps = desk.sent["footsteps"].last
    mid = (np.array(steps.position[-1]) + np.array(steps.position[-2])) / 2
    np.testing.assert_allclose(mid[1], square.translation()[1] + 0.2, atol=0.05)  # halfway along the wall
    between = np.array([1.5, 0.2]) - mid[:2]
    assert abs(steps.yaw[-1] - math.atan2(between[1], between[0])) < 0.03  # turned right, toward the point between
    assert steps.yaw[-1] < -0.2


def test_fitting_places_or_updates_the_affordance_and_refuses_a_poor_fit(desk):
    def fitter(app, hints):
        quality = hints.get("quality", 1.0)
        return FitResult(make_affordance("ring", "fitted", RigidTransform([hints["x"], 0.0, 1.0]), radius=0.2),
                         quality, 0.5, "ring fitted to 812 points")

    desk.app.fitters["ring"] = fitter
    fit = [FitAffordance(fitter="ring", affordance="valve", hints={"x": 1.0})]
    queue = desk.queue(fit)
    queue.start()
    assert queue.wait(10) == "finished"
    valve = desk.app.affordances.get("valve")
    assert valve.properties.get("position")[0] == 1.0 and valve.dim("radius") == 0.2
    queue = desk.queue([FitAffordance(fitter="ring", affordance="valve", hints={"x": 1.2})])
    queue.start()
    assert queue.wait(10) == "finished"
    assert desk.app.affordances.get("valve") is valve and valve.properties.get("position")[0] == 1.2
    queue = desk.queue([FitAffordance(fitter="ring", affordance="valve", hints={"x": 9.0, "quality": 0.2})])
    queue.start()
    assert queue.wait(10) == "paused"
    assert "fit of valve failed: quality 0.2 below 0.5. ring fitted to 812 points" in queue.message
    assert valve.properties.get("position")[0] == 1.2  # a poor fit changes nothing
    queue = desk.queue([FitAffordance(fitter="lidar", affordance="valve")])
    queue.start()
    assert queue.wait(10) == "paused" and "no fitter 'lidar'; registered: " in queue.message
    assert "ring" in queue.message.split("registered: ")[1].split(", ")


def test_gripper_stop_parameters_waits_and_delays(desk):
    from drake_director.core.scene_file import ParameterItem
    params = ParameterItem("p").properties
    params.add("side", "left", choices=("left", "right"))
    params.add("turn", 90.0)
    box = desk.app.affordances.create("box", "crate")
    flag = threading.Event()
    threading.Timer(0.05, flag.set).start()
    tasks = [SetParameter(parameter="side", value_to_set="right"),
             UserPrompt(message="Close the gripper?"),
             Gripper(side=Param("side"), action="close", settle=0.0),
             SetParameter(parameter="alpha", value_to_set=0.25, target="affordances/crate"),
             WaitFor(condition=lambda ctx: flag.is_set(), what="the flag", timeout=5.0),
             Delay(seconds=0.01), StopRobot(reason="done here")]
    queue = desk.queue(tasks, params)
    ScriptedOperator().attach(queue)
    queue.start()
    assert queue.wait(10) == "finished", queue.message
    wait_until(lambda: desk.sent["stop"].last is not None)
    assert desk.sent["gripper"].last.side == "right" and desk.sent["gripper"].last.close
    assert box.properties.get("alpha") == 0.25 and desk.sent["stop"].last.reason == "done here"
    failing = desk.queue([WaitFor(condition=lambda ctx: False, what="the door to open", timeout=0.05)])
    failing.start()
    assert failing.wait(5) == "paused" and "timed out after 0.05 s waiting for the door to open" in failing.message
    bad = desk.queue([SetParameter(parameter="turn", value_to_set="lots")], params)
    bad.start()
    assert bad.wait(5) == "paused" and "property 'turn' cannot be 'lots': expected a number" in bad.message
    wrong = desk.queue([Gripper(side="middle", settle=0.0)])
    wrong.start()
    assert wrong.wait(5) == "paused" and "no hand 'middle'; the robot has: left, right" in wrong.message


def test_a_nested_sequence_runs_with_its_own_parameters(desk, tmp_path):
    (tmp_path / "inner.py").write_text(
        "from drake_director.tasks import SetParameter\n"
        "from drake_director.core.task_sequence import TaskSequence\n"
        "from drake_director.core.tasks import Param, TaskGroup\n"
        "def make_sequence():\n"
        "    seq = TaskSequence('inner', TaskGroup('inner', [\n"
        "        SetParameter(target='affordances/crate', parameter='alpha', value_to_set=Param('alpha'))]))\n"
        "    seq.params.add('alpha', 0.75)\n"
        "    return seq\n")
    desk.app.sequence_paths = [tmp_path]
    desk.app.affordances.create("box", "crate")
    queue = desk.queue([RunSequence(sequence="inner")])
    queue.start()
    assert queue.wait(10) == "finished", queue.message
    assert desk.app.affordances.get("crate").properties.get("alpha") == 0.75
    missing = desk.queue([RunSequence(sequence="outer")])
    missing.start()
    assert missing.wait(5) == "paused" and "no task sequence 'outer'" in missing.message and "inner" in missing.message


def test_task_parameters_are_properties_the_panel_can_edit():
    task = Gripper(side=Param("side"), action="close")
    props = task.parameters()
    assert props.get("side") == "{side}" and props.property("side").read_only
    assert props.property("action").choices == ("open", "close")
    props.set("action", "open")
    assert task.action == "open"
    assert task.name == "close {side} gripper"  # the name was made when the task was
    prompt = UserPrompt(message="Go?", timeout=2.0)
    assert prompt.parameters().property("timeout").unit == "s"


def test_templates_follow_the_parameters_and_waits_run_on_the_queue_clock(desk):
    from drake_director.core.scene_file import ParameterItem
    from drake_director.core.tasks import Template
    params = ParameterItem("p").properties
    params.add("hand", "left", choices=("left", "right"))
    box = desk.app.affordances.create("box", "crate")
    now = [100.0]
    tasks = [SetParameter(parameter=Template("{hand}_note"), value_to_set="x", target="affordances/crate"),
             Delay(seconds=5.0)]
    box.properties.add("left_note", "")
    queue = TaskQueue("clocked", tasks, desk.app.task_loop, app=desk.app, params=params, clock=PolledClock(lambda: now[0]))
    queue.start()
    time.sleep(0.3)  # wall time passes, the queue's clock does not: the delay waits
    assert queue.state == "running" and box.properties.get("left_note") == "x"
    now[0] += 5.0
    assert queue.wait(5) == "finished", queue.message
    assert queue.records[-1].ended - queue.records[-1].started == pytest.approx(5.0)
    missing = desk.queue([SetParameter(parameter=Template("{arm}_note"), value_to_set="y",
                                       target="affordances/crate")], params)
    missing.start()
    assert missing.wait(5) == "paused" and "'{arm}_note' names a parameter the sequence does not have" in \
        missing.message
    stuck = TaskQueue("stuck", [WaitFor(condition=lambda ctx: False, what="a door", timeout=2.0)], desk.app.task_loop,
                      app=desk.app, clock=PolledClock(lambda: now[0]))
    stuck.start()
    time.sleep(0.2)
    assert stuck.state == "running"  # 2 s on its clock have not passed
    now[0] += 2.5
    assert stuck.wait(5) == "paused" and "timed out after 2 s waiting for a door" in stuck.message


def test_the_head_is_pointed_at_an_affordance(desk):
    from drake_director.tasks import PlanLookAt
    from drake_director.planning.ik import IkSolver
    stance = IkSolver(desk.robot).stance_frame(desk.app.kinematics.q_from_state(desk.state))
    target = stance.translation() + [0.9, 0.2, 1.0]
    desk.app.affordances.add(make_affordance("ring", "valve", RigidTransform(target)))
    queue = desk.queue([PlanLookAt(affordance="valve", plan="look")])
    queue.start()
    assert queue.wait(60) == "finished", queue.message
    plan = queue.context.store.plans["look"]
    assert plan.feasible, plan.summary
    names = list(plan.trajectory.joint_name)
    moved = [n for n, a, b in zip(names, plan.trajectory.positions[0], plan.trajectory.positions[-1]) if abs(a - b) > 1e-9]
    assert moved == ["neck_ay"]
    ik = desk.app.kinematics
    q = ik.q_from_state(desk.state)
    q[ik.q_index("neck_ay")] = plan.trajectory.positions[-1][names.index("neck_ay")]
    p_C = ik.frame_pose(q, desk.robot.sensors["head_camera"].frame).inverse() @ target
    assert p_C[2] > 0.5 and abs(math.atan2(p_C[1], p_C[2])) < math.radians(1.0)  # on the middle row


def test_a_teleop_goal_is_solved_by_the_whole_body_ik_turned_as_asked_and_one_out_of_reach_pauses(desk):
    from drake_director.tasks import PlanTeleopGoal

    X_goal = RigidTransform(desk.X_grasp.rotation(), desk.X_grasp.translation() + [0.15, 0.0, 0.15])
    for name, X in (("goal", X_goal), ("far", RigidTransform(X_goal.rotation(), X_goal.translation() + [2.0, 0, 0]))):
        box = make_affordance("box", name, X, size=(0.05, 0.05, 0.05))
        box.add_frame("grasp", RigidTransform())
        desk.app.affordances.add(box)
    teleop = desk.app.teleop
    queue = desk.queue([PlanTeleopGoal(side="left", affordance="goal", frame="grasp", plan="at"),
                        PlanTeleopGoal(side="left", affordance="goal", from_goal=True, angle=20.0, plan="turned")])
    queue.start()
    assert queue.wait(120) == "finished", queue.message
    plans = queue.context.store.plans
    for key in ("at", "turned"):  # the teleop panel's candidates, as the operator's would be
        assert plans[key].state is PlanState.CANDIDATE and plans[key].feasible, plans[key].summary
        assert plans[key].description.startswith("teleop")
    # The second goal is the first turned 20 degrees about the box's z (its axis through its origin).
    turned = teleop.settings.goals["left"]
    assert np.allclose(turned.translation(), X_goal.translation())
    angle = (X_goal.rotation().inverse() @ turned.rotation()).ToAngleAxis()
    assert math.degrees(angle.angle()) == pytest.approx(20.0, abs=1e-6) and abs(angle.axis()[2]) == pytest.approx(1.0)
    assert np.allclose(teleop.last_request.hands["left"].X_WG.GetAsMatrix4(), turned.GetAsMatrix4())

    queue = desk.queue([PlanTeleopGoal(side="left", affordance="far", frame="grasp", plan="far")])
    queue.start()
    assert queue.wait(120) == "paused" and "teleop left hand goal" in queue.message, queue.message
    assert "far" not in queue.context.store.plans
