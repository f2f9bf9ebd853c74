"""The arm on the operator side, built from its robot file alone: the planner
reaches a box on a table and goes to its postures with the arm's own
constraint set (its base held where the sim welded it, no feet, no
balance), refuses what a fixed-base arm cannot do by name, and teleop,
the drawing and the camera take the arm as they take Atlas."""

from __future__ import annotations

import os
import re
import threading
from dataclasses import dataclass

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import Context

from conftest import ROOT
from drake_director.comms.lcm_handle import make_lcm
from drake_director.comms.lcmtypes import image_t, planner_request_t, planner_response_t, robot_state_t
from drake_director.config.robot_config import RobotConfig, load_robot_config
from drake_director.core.affordance_manager import AffordanceManager
from drake_director.core.object_model import ObjectModel
from drake_director.core.plan_lifecycle import PlanManager, PlanState
from drake_director.core.sensor_link import SensorLink, SensorUnavailable, first_camera
from drake_director.core.teleop import Teleop
from drake_director.planning.client import PlannerClient
from drake_director.planning.constraints import HandGoal, IkRequest, IkRequestError, body_parts
from drake_director.planning.ik import IkSolver
from drake_director.planning.ik_messages import HAND_MODES, fill_ik_fields
from drake_director.planning.joint_plans import load_postures
from drake_director.planning.service import PlannerService
from drake_director.robot.joint_map import make_joint_map
from drake_director.robot.plant import add_robot
from drake_director.sim.robot_interface import RobotStateEncoder

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

ARM = load_robot_config(ROOT / "models" / "panda" / "robot.yaml")
ATLAS = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
X_WB = RigidTransform(RollPitchYaw(0.0, 0.0, 0.4), [0.3, -0.2, 0.76])
"""Where the arm's base stands (on a table's edge, turned): not the origin,
so a planner that ignored the state's base pose would miss."""
TABLE_TOP = 0.75
"""The table's top [m], 1 cm below the base: the box stands on it."""
BOX = 0.05


@dataclass
class WeldedArm:
    """The arm as the sim holds it: add_robot, then its base welded at X_WB.
    The test's own forward kinematics, independent of the planner's model."""

    plant: MultibodyPlant
    context: Context

    def set_joints(self, names, values) -> None:
        for name, value in zip(names, values):
            self.plant.GetJointByName(name).set_angle(self.context, float(value))

    def pose(self, frame: str) -> RigidTransform:
        return self.plant.GetFrameByName(frame).CalcPoseInWorld(self.context)


def welded_arm(robot: RobotConfig) -> tuple[WeldedArm, object]:
    plant = MultibodyPlant(0.0)
    instance = add_robot(plant, robot)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(robot.base_link), X_WB)
    plant.Finalize()
    return WeldedArm(plant, plant.CreateDefaultContext()), make_joint_map(plant, instance, robot)


def published_state(robot: RobotConfig) -> robot_state_t:
    """The nominal posture's robot_state_t as the sim's encoder publishes it
    for a welded base: the weld's pose in the base fields."""
    arm, joints = welded_arm(robot)
    encoder = RobotStateEncoder(robot.name, joints, X_WB)
    context = encoder.CreateDefaultContext()
    q = np.array([robot.nominal_posture.joints.get(n, 0.0) for n in joints.names])
    encoder.GetInputPort("state").FixValue(context, np.concatenate([q, np.zeros(len(q))]))
    encoder.GetInputPort("actuation").FixValue(context, np.zeros(len(joints.actuated)))
    return encoder.GetOutputPort("robot_state").Eval(context)


@pytest.fixture(scope="module")
def planner():
    handle = make_lcm("memq://")
    service = PlannerService(ARM, handle)
    stop = threading.Event()
    worker = threading.Thread(target=service.answer_requests, args=(stop,), daemon=True)
    worker.start()
    client = PlannerClient(handle, ARM.channels)
    received: list[planner_request_t] = []
    handle.subscribe(ARM.channels.planner_request, lambda _c, data: received.append(planner_request_t.decode(data)))
    yield client, handle, received
    stop.set()
    client.close()
    worker.join(timeout=5)


@pytest.fixture(scope="module")
def state() -> robot_state_t:
    msg = published_state(ARM)
    assert not msg.floating_base and np.allclose(msg.base_position, X_WB.translation())
    return msg


def box_on_the_table() -> RigidTransform:
    """A 5 cm box affordance on the table 0.55 m in front of the base, 0.1 m
    to its left, with a top-down grasp frame at its centre (approach, the
    grasp frame's +y, straight down; the fingers close across its y)."""
    p_W = X_WB @ np.array([0.55, 0.1, 0.0])
    p_W[2] = TABLE_TOP + BOX / 2
    box = AffordanceManager(ObjectModel()).create("box", "target", RigidTransform(X_WB.rotation(), p_W),
                                                  size=(BOX, BOX, BOX))
    # Grasp x along the box's -y, +y down, z along the box's x (the base's,
    # as the hand is in the ready pose).
    R_BG = RotationMatrix(np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]))
    box.add_frame("grasp", RigidTransform(R_BG, np.zeros(3)))
    return box.frame_pose("grasp")


def end_of(response: planner_response_t, arm: WeldedArm) -> None:
    arm.set_joints(response.trajectory.joint_name, response.trajectory.positions[-1])


def assert_within_limits(response: planner_response_t, arm: WeldedArm) -> None:
    for k, name in enumerate(response.trajectory.joint_name):
        joint = arm.plant.GetJointByName(name)
        values = [row[k] for row in response.trajectory.positions]
        assert joint.position_lower_limits()[0] <= min(values) and max(values) <= joint.position_upper_limits()[0], name


def test_a_reach_to_a_box_on_the_table_ends_at_its_grasp_frame_within_the_limits(planner, state):
    client, _, _ = planner
    X_goal = box_on_the_table()
    response = client.reach(state, "left", X_goal, standoff=0.1).result(timeout=60)
    assert response.ok and response.feasible, response.error or response.summary
    assert all(v <= t for v, t in zip(response.check_violation, response.check_tolerance))
    # The arm's joints only: no base, no gripper (it stays on its servo).
    assert list(response.trajectory.joint_name) == ARM.arm_joints("left")
    arm, _ = welded_arm(ARM)
    assert_within_limits(response, arm)
    end_of(response, arm)
    X = arm.pose(ARM.hands["left"].grasp_frame)
    assert np.linalg.norm(X.translation() - X_goal.translation()) < 0.005
    assert (X.rotation().inverse() @ X_goal.rotation()).ToAngleAxis().angle() < 0.02
    # Five knots to the pregrasp 10 cm above the grasp, then down: every
    # knot's grasp frame above the table.
    heights = []
    for row in response.trajectory.positions:
        arm.set_joints(response.trajectory.joint_name, row)
        heights.append(arm.pose(ARM.hands["left"].grasp_frame).translation()[2])
    assert heights[5] == pytest.approx(X_goal.translation()[2] + 0.1, abs=0.005)
    assert min(heights) > TABLE_TOP
    assert not any("foot" in n or "CoM" in n for n in response.check_name), response.check_name


def test_a_collision_aware_reach_keeps_its_distance_from_the_table_and_the_box(planner, state):
    """The base stands on the table it is bolted to: the table is an obstacle
    to the arm, not to the base."""
    client, _, _ = planner
    X_grasp = box_on_the_table()
    X_pre = RigidTransform(X_grasp.rotation(), X_grasp.translation() + [0.0, 0.0, 0.1])
    table = (RigidTransform(X_WB.rotation(), X_WB @ np.array([0.35, 0.0, -0.035])), (1.0, 0.6, 0.05))
    box = (RigidTransform(X_grasp.translation()), (BOX, BOX, BOX))
    response = client.reach(state, "left", X_pre, boxes=[table, box], min_distance=0.02).result(timeout=120)
    assert response.ok and response.feasible, response.error or response.summary
    assert response.check_name == ["minimum distance", "left hand position"]
    arm, _ = welded_arm(ARM)
    assert_within_limits(response, arm)
    end_of(response, arm)
    assert np.linalg.norm(arm.pose(ARM.hands["left"].grasp_frame).translation() - X_pre.translation()) < 0.005


def test_a_posture_plan_goes_home(planner, state):
    client, _, _ = planner
    response = client.posture(state, "home").result(timeout=60)
    assert response.ok and response.feasible, response.error or response.summary
    home = load_postures(ARM.postures_path(), ARM.joint_names)["home"]
    end = dict(zip(response.trajectory.joint_name, response.trajectory.positions[-1]))
    assert end == pytest.approx(home, abs=1e-3)
    arm, _ = welded_arm(ARM)
    assert_within_limits(response, arm)
    assert response.check_name == [f"joint {n} at target" for n in home] + ["joint limits"]


@pytest.mark.parametrize("ask, error", [
    (lambda c, s: c.footsteps(s, [1.0, 0.0], 0.0), r"footsteps: panda has no feet and its base is fixed to the "
                                                   r"world, so it does not walk; move it with reach, posture and ik "
                                                   r"requests"),
    (lambda c, s: c.pattern_footsteps(s, "step_up", []), r"footsteps: panda .* does not walk"),
    (lambda c, s: c.reach(s, "left", RigidTransform([0.8, 0.0, 1.0]), base="free"),
     r"unknown base mode 'free' \(panda's base is fixed to the world\); valid choices are fixed"),
    (lambda c, s: c.reach(s, "right", RigidTransform([0.8, 0.0, 1.0])), r"no hand 'right'; hands are left"),
    (lambda c, s: c.ik(s, IkRequest(q_seed=np.zeros(16), base="fixed", feet={}, balance=True)),
     r"balance: panda does not stand on feet \(a fixed base\).*ask with balance off"),
    (lambda c, s: c.ik(s, IkRequest(q_seed=np.zeros(16), base="xyz_only", feet={}, balance=False)),
     r"base mode 'xyz_only': panda's base is fixed to the world \(floating_base: false\), so it cannot move; "
     r"valid choices are fixed"),
], ids=["footsteps", "pattern", "reach with the base free", "no right hand", "balance", "ik base"])
def test_what_a_fixed_base_arm_cannot_do_is_refused_by_name(planner, state, ask, error):
    client, _, _ = planner
    response = ask(client, state).result(timeout=60)
    assert not response.ok
    assert re.search(error, response.error), response.error


def test_the_ik_a_solver_builds_for_the_arm_holds_its_base_and_asks_nothing_of_feet_or_balance(state):
    ik = IkSolver(ARM)
    q = ik.q_from_state(state)
    request = ik.request(q, hands={"left": HandGoal("position", ik.frame_pose(q, "panda_grasp"))})
    assert (request.base, request.feet, request.balance) == ("fixed", {}, False)
    assert body_parts(ARM) == {"base": ("fixed",), "left_hand": HAND_MODES}
    result = ik.solve(request)
    assert result.feasible and np.allclose(result.q[:7], q[:7])
    assert [c.name for c in result.checks] == ["left hand position", "joint limits"]
    # What Atlas's defaults would ask of a robot on feet is refused here, by name.
    with pytest.raises(IkRequestError, match=r"foot 'left' is not a foot of panda: it has no feet to hold"):
        ik.solve(IkRequest(q_seed=q, base="fixed", balance=False))
    # Atlas's own defaults are unchanged: both feet fixed, balanced, base free.
    atlas = IkRequest.for_robot(ATLAS, np.zeros(3))
    assert (atlas.base, atlas.feet, atlas.balance) == ("free", {"left": "fixed", "right": "fixed"}, True)


@pytest.fixture
def teleop(planner, state):
    client, handle, received = planner
    plans = PlanManager(handle, ARM.channels, lambda: state)
    teleop = Teleop(IkSolver(ARM), client, plans, lambda: state)
    yield teleop, received
    teleop.close()


def test_teleop_moves_the_hand_goal_5_cm_and_its_request_holds_no_feet_or_balance(teleop, state):
    teleop, received = teleop
    assert teleop.parts == {"base": ("fixed",), "left_hand": HAND_MODES}
    assert (teleop.settings.base, teleop.settings.feet, teleop.settings.balance) == ("fixed", {}, False)
    start = teleop.hand_pose("left")
    goal = teleop.nudge("left", translation=(0.05, 0.0, 0.0))
    assert teleop.idle()
    assert teleop.hand_pose("left", teleop.ghost_q).translation() == pytest.approx(goal.translation(), abs=0.005)
    received.clear()
    plan = teleop.solve().result(timeout=60)
    assert plan.state is PlanState.CANDIDATE and plan.feasible, plan.summary
    msg = received[-1]
    assert (msg.kind, msg.base_mode, msg.num_feet, msg.balance) == ("ik", "fixed", 0, False)
    assert not any("foot" in c.name or "CoM" in c.name for c in plan.checks), plan.checks
    arm, _ = welded_arm(ARM)
    arm.set_joints(plan.trajectory.joint_name, plan.trajectory.positions[-1])
    moved = arm.pose(ARM.hands["left"].grasp_frame).translation() - start.translation()
    assert moved == pytest.approx([0.05, 0.0, 0.0], abs=0.005)
    # The arm cannot balance, walk its base or hold a back it lacks, and says so.
    with pytest.raises(ValueError, match=r"unknown base mode 'free' \(panda's base is fixed to the world\); "
                                         r"use one of fixed"):
        teleop.set_mode("base", "free")
    with pytest.raises(ValueError, match=r"no body part 'back' on panda; parts are base, left_hand"):
        teleop.set_mode("back", "fixed")
    with pytest.raises(ValueError, match=r"panda does not stand on feet"):
        teleop.set_balance(True)


def test_the_ik_message_of_the_arm_carries_no_foot_modes(state):
    ik = IkSolver(ARM)
    msg = fill_ik_fields(planner_request_t(), ik.request(ik.q_from_state(state)))
    assert (msg.num_feet, list(msg.foot_side), msg.balance, msg.base_mode) == (0, [], False, "fixed")


def test_the_camera_is_the_robot_files_first_camera(state):
    assert first_camera(ARM) == "wrist_camera" and first_camera(ATLAS) == "head_camera"
    handle = make_lcm("memq://")
    link = SensorLink(handle, ARM)
    assert link.camera == "wrist_camera"
    image = image_t()  # one RGB pixel, from a camera looking along its z
    image.utime, image.width, image.height, image.format = 5, 1, 1, image_t.FORMAT_RGB8
    image.num_bytes, image.data = 3, bytes(3)
    image.fx = image.fy = 1.0
    image.quaternion = [1.0, 0.0, 0.0, 0.0]
    handle.publish(ARM.channels.camera_prefix + "WRIST_CAMERA", image.encode())
    handle.handle_timeout(100)
    assert link.latest_image().utime == 5
    with pytest.raises(ValueError, match=r"no camera 'head_camera' on panda; its cameras are wrist_camera"):
        SensorLink(handle, ARM, camera="head_camera")
    with pytest.raises(ValueError, match=r"no camera 'head_camera_right' on atlas; its cameras are head_camera"):
        SensorLink(handle, ATLAS, camera="head_camera_right")  # a frame of the robot file, not a rendered camera
    assert SensorLink(handle, ATLAS).lidar == "lidar" and SensorLink(handle, ARM).lidar is None
    blind = load_robot_config(ARM.source)
    blind.sensors = {}
    with pytest.raises(SensorUnavailable, match="panda has no camera"):
        SensorLink(handle, blind).camera_frame(timeout=0.1)


def test_the_arm_is_drawn_at_its_published_base_pose(state):
    from pydrake.geometry import Meshcat, MeshcatParams
    from drake_director.ui.robot_drawing import RobotDrawing

    drawing = RobotDrawing(ARM, Meshcat(MeshcatParams(host="127.0.0.1")), prefix="/test_arm")
    drawing.show_state(state)
    assert drawing.meshcat.HasPath("/test_arm/panda/panda_hand")
    X = drawing.plant.GetFrameByName(ARM.base_link).CalcPoseInWorld(drawing.plant_context)
    assert np.allclose(X.GetAsMatrix4(), X_WB.GetAsMatrix4(), atol=1e-12)


def test_the_teleop_panel_shows_the_arm_its_own_parts(teleop, qtbot):
    from drake_director.ui.teleop_panel import TeleopPanel

    teleop, _ = teleop
    panel = TeleopPanel(teleop, postures=["nominal", "home"])
    qtbot.addWidget(panel)
    assert list(panel.modes) == ["base", "left_hand"]
    base = panel.modes["base"]
    assert [base.itemText(i) for i in range(base.count())] == ["fixed"]
    assert panel.balance.isHidden() and panel.margin.isHidden()
