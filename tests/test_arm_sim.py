"""The arm on the robot side: the panda_table scenario builds the sim from its
files alone, and the joint controller its robot file names (inverse
dynamics) holds the arm, tracks and stops committed plans and answers on
PLAN_STATUS as the balance controller does; the gripper picks the cube up
and the wrist camera sees it. Every outcome is measured from the plant
(ground truth) or read from the messages an operator would get.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.plant import MultibodyPlant
from pydrake.solvers import Solve

from conftest import ROOT
from drake_director.app.in_process import InProcessSystem
from drake_director.comms.lcm_handle import make_lcm
from drake_director.comms.lcmtypes import image_t, plan_status_t
from drake_director.comms.sensor_messages import decode_image
from drake_director.config.robot_config import load_robot_config
from drake_director.config.scenario import load_scenario
from drake_director.config.typed_yaml import ConfigError
from drake_director.control.joint_controller_system import JointControllerSystem
from drake_director.control.modes import REACHED
from drake_director.perception.camera_model import CameraModel
from drake_director.robot.plant import add_robot
from drake_director.sim.builder import build_sim
from lcm_helpers import Collector, assert_plan_status
from walking_helpers import footstep_message

SCENARIO = "panda_table"
ARM_FILE = ROOT / "models" / "panda" / "robot.yaml"
CUBE = "cube"
CUBE_WIDTH = 0.05
"""models/world/graspable_cube.sdf's edge [m]."""
PAD_SINK = 0.006
"""How far [m] each finger's pad may sink into the cube at the gripper's
40 N: SAP's near-rigid regularization of the 15 g fingers' contact at the
1 ms plant step lets it sink about 5 mm (the plant config's
sap_near_rigid_threshold, which scenarios do not set, would stiffen it)."""
HOLD = 2e-3
"""How far [rad] a held joint may drift under inverse dynamics (it settles
within 1e-4; this is loose enough for any posture's model error)."""


@dataclass(frozen=True)
class Postures:
    """Arm joint positions (the robot file's arm order) over the cube: hand
    pointing down as in the nominal posture, the grasp frame 12 cm above the
    cube's centre, and on it."""

    above: np.ndarray
    grasp: np.ndarray


def arm_rig(scenario=SCENARIO, **kwargs) -> InProcessSystem:
    """The robot side of ``scenario`` in this process, after 0.3 s for the
    first state and the cube to settle."""
    run = InProcessSystem.sim_only(load_scenario(scenario), **kwargs)
    run.advance(0.3)
    return run


def arm_joints(run: InProcessSystem) -> list[str]:
    return run.robot.arm_joints("left")


def measured(run: InProcessSystem, names) -> np.ndarray:
    """Joint positions from the plant (ground truth), in ``names``' order."""
    sim = run.sim
    q = sim.plant.GetPositions(run.plant_context(), sim.robot_instance)[sim.joints.q_index]
    index = sim.joints.index
    return q[[index[n] for n in names]]


def nominal(run: InProcessSystem, names) -> np.ndarray:
    index = run.sim.joints.index
    return run.sim.q_nominal[[index[n] for n in names]]


def cube_position(run: InProcessSystem) -> np.ndarray:
    return run.sim.plant.GetBodyByName(CUBE).EvalPoseInWorld(run.plant_context()).translation()


def commit(run: InProcessSystem, plan_id: int, names, q_end, duration: float) -> None:
    """A two-knot plan from where the joints are (as the robot state says) to ``q_end``."""
    run.send_plan(plan_id, names, [0.0, duration], [run.joints_now(names), q_end])


@pytest.fixture(scope="module")
def postures() -> Postures:
    """IK on a plant of the arm placed as the scenario places it."""
    scenario = load_scenario(SCENARIO)
    probe = build_sim(scenario, None, control="limp")
    robot, hand = probe.robot, probe.robot.hands["left"]
    p_cube = probe.plant.GetBodyByName(CUBE).EvalPoseInWorld(probe.plant.CreateDefaultContext()).translation()
    plant = MultibodyPlant(0.0)
    add_robot(plant, robot)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(robot.base_link), probe.X_WB_nominal)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    q0 = plant.GetPositions(context)
    for name, value in zip(probe.joints.names, probe.q_nominal):
        q0[plant.GetJointByName(name).position_start()] = value
    plant.SetPositions(context, q0)
    grasp = plant.GetFrameByName(hand.grasp_frame)
    R_down = grasp.CalcPoseInWorld(context).rotation()

    def solve(p_W: np.ndarray) -> np.ndarray:
        ik = InverseKinematics(plant, context)
        ik.AddPositionConstraint(grasp, np.zeros(3), plant.world_frame(), p_W, p_W)
        ik.AddOrientationConstraint(grasp, RigidTransform().rotation(), plant.world_frame(), R_down, 1e-3)
        prog = ik.get_mutable_prog()
        prog.AddQuadraticErrorCost(np.eye(len(q0)), q0, ik.q())
        for j in hand.gripper_joints:
            i = plant.GetJointByName(j).position_start()
            prog.AddBoundingBoxConstraint(q0[i], q0[i], ik.q()[i])
        prog.SetInitialGuess(ik.q(), q0)
        result = Solve(prog)
        assert result.is_success(), p_W
        q = result.GetSolution(ik.q())
        return np.array([q[plant.GetJointByName(n).position_start()] for n in robot.arm_joints("left")])

    return Postures(above=solve(p_cube + [0.0, 0.0, 0.12]), grasp=solve(p_cube))


# --- the scenario and the sim it builds --------------------------------------------------


def test_the_arm_sim_is_built_from_its_scenario_alone():
    scenario = load_scenario(SCENARIO)
    assert Path(scenario.robot_path()) == ARM_FILE.resolve()
    sim = build_sim(scenario, make_lcm("memq://"))
    # The robot file's controller runs it: the joint controller, inverse dynamics.
    assert isinstance(sim.controller, JointControllerSystem)
    assert sim.controller.core.law == "inverse_dynamics" and sim.controller.process is None
    # Its base is welded where the scenario puts it (on the table top); the cube is a free body on the table.
    assert not sim.joints.floating_base
    context = sim.plant.CreateDefaultContext()
    X_WB = sim.plant.GetBodyByName(sim.robot.base_link).EvalPoseInWorld(context)
    np.testing.assert_allclose(X_WB.translation(), [0.0, 0.0, 0.75], atol=1e-12)
    cube = sim.plant.GetBodyByName(CUBE)
    assert cube.is_floating_base_body() and 0.1 <= cube.default_mass() <= 0.3
    p_cube = cube.EvalPoseInWorld(context).translation()
    assert np.linalg.norm(p_cube[:2]) < 0.6 and p_cube[2] == pytest.approx(0.75 + CUBE_WIDTH / 2)


def test_the_robot_side_publishes_state_sim_status_and_plan_status_as_for_atlas():
    run = arm_rig()
    state = run.messages.states.last
    assert state.robot_name == "panda" and not state.floating_base
    assert list(state.joint_name) == run.robot.joint_names
    np.testing.assert_allclose(state.base_position, [0.0, 0.0, 0.75])
    status = run.messages.sim_status.last
    assert status.scenario == SCENARIO and status.controller_period_ms == pytest.approx(1.0)
    assert status.base_mode == "fixed"  # what the status bar shows: not the scenario's floating
    plan = run.messages.plan_status.last
    assert (plan.status, plan.plan_id, plan.controller_ok) == (plan_status_t.IDLE, -1, True)
    # The arm's joints follow the controller; joint commands move only the gripper.
    run.command(["panda_joint1"], [0.3])
    run.advance(0.1)
    assert run.messages.sim_status.last.commands_rejected == 1
    assert "follow(s) the joint controller" in run.messages.sim_status.last.last_rejection


# --- holding and tracking ---------------------------------------------------------------------


def test_the_arm_holds_its_nominal_posture():
    run = arm_rig()
    names = run.robot.joint_names
    for _ in range(6):
        run.advance(0.5)
        assert np.max(np.abs(measured(run, names) - nominal(run, names))) < HOLD
    v = run.sim.plant.GetVelocities(run.plant_context(), run.sim.robot_instance)
    assert np.max(np.abs(v)) < 1e-2
    assert run.messages.plan_status.last.status == plan_status_t.IDLE


def test_a_committed_plan_is_tracked_to_its_end_posture(postures):
    run = arm_rig()
    names = arm_joints(run)
    commit(run, 1, names, postures.above, 2.0)
    run.advance(1.0)
    halfway = run.messages.plan_status.last
    assert (halfway.plan_id, halfway.status, halfway.plan_type) == (1, plan_status_t.EXECUTING, "joint_trajectory")
    assert 0.4 < halfway.progress < 0.6
    assert_plan_status(run, 1, plan_status_t.EXECUTING)
    status = run.wait_for_plan(1, 3.0)
    assert status.status == plan_status_t.SUCCEEDED and status.reason_code == plan_status_t.REASON_NONE
    assert run.time < 0.3 + 2.0 + 0.3  # at the plan's end, not after a grace spent getting there
    assert np.max(np.abs(measured(run, names) - postures.above)) < REACHED / 10
    # Afterwards it holds there.
    run.advance(1.0)
    assert np.max(np.abs(measured(run, names) - postures.above)) < HOLD
    assert_plan_status(run, 1, plan_status_t.SUCCEEDED)


def test_plans_it_cannot_run_are_refused_with_their_reason_codes(postures):
    run = arm_rig()
    names = arm_joints(run)
    before = measured(run, run.robot.joint_names)
    run.send_plan(1, [*names, "l_arm_shz"], [0.0, 1.0], [[*run.joints_now(names), 0.0], [*postures.above, 0.0]])
    run.advance(0.1)
    assert_plan_status(run, 1, plan_status_t.FAILED, "unknown joint(s) l_arm_shz")
    assert run.messages.plan_status.last.reason_code == plan_status_t.REASON_REFUSED
    # The fingers move with gripper commands, not plans.
    fingers = run.robot.hands["left"].gripper_joints
    run.send_plan(2, fingers, [0.0, 1.0], [run.joints_now(fingers), [0.01, 0.01]])
    run.advance(0.1)
    assert_plan_status(run, 2, plan_status_t.FAILED, "move with gripper commands, not plans")
    assert run.messages.plan_status.last.reason_code == plan_status_t.REASON_REFUSED
    # No feet: a footstep plan never starts.
    run.publish_plan(footstep_message(3, [("left", [0.2, 0.1, 0.0], 0.0)]))
    run.advance(0.1)
    assert_plan_status(run, 3, plan_status_t.FAILED, "no feet")
    last = run.messages.plan_status.last
    assert (last.reason_code, last.plan_type) == (plan_status_t.REASON_REFUSED, "footsteps")
    # A plan too fast for the joints, as for any robot.
    commit(run, 4, names, postures.above, 0.2)
    run.advance(0.1)
    assert_plan_status(run, 4, plan_status_t.FAILED, "above its velocity limit")
    np.testing.assert_allclose(measured(run, run.robot.joint_names), before, atol=HOLD)
    # While a plan runs, another waits its turn.
    commit(run, 5, names, postures.above, 2.0)
    run.advance(0.5)
    commit(run, 6, names, postures.grasp, 2.0)
    run.advance(0.1)
    assert_plan_status(run, 6, plan_status_t.FAILED, "executing plan 5")
    assert run.messages.plan_status.last.reason_code == plan_status_t.REASON_BUSY
    assert run.wait_for_plan(5, 3.0).status == plan_status_t.SUCCEEDED
    # The joint controller screens plans as the balance controller does: a replayed one is refused.
    commit(run, 5, names, postures.grasp, 2.0)
    run.advance(0.2)
    assert_plan_status(run, 5, plan_status_t.FAILED, "received before")
    assert run.messages.plan_status.last.reason_code == plan_status_t.REASON_STALE
    assert run.messages.sim_status.last.refusal_channel == [run.robot.channels.plan]


def test_a_stop_mid_plan_halts_the_arm_where_it_is(postures):
    run = arm_rig()
    names = arm_joints(run)
    start = measured(run, names)
    commit(run, 1, names, postures.above, 3.0)
    run.advance(1.5)
    run.stop("operator stop")
    run.advance(0.1)
    assert_plan_status(run, 1, plan_status_t.STOPPED, "operator stop")
    run.advance(0.4)
    stopped = measured(run, names)
    run.advance(1.5)
    held = measured(run, names)
    assert np.max(np.abs(held - stopped)) < HOLD
    # Somewhere along the way, short of its end.
    moved, left = np.max(np.abs(held - start)), np.max(np.abs(held - postures.above))
    assert moved > 0.1 and left > 0.1
    assert_plan_status(run, 1, plan_status_t.STOPPED)
    # Held, it takes the next plan from there.
    commit(run, 2, names, postures.above, 2.0)
    assert run.wait_for_plan(2, 3.0).status == plan_status_t.SUCCEEDED


# --- the gripper and the cube ----------------------------------------------------------------------


def test_the_gripper_closes_on_the_cube_and_lifting_the_arm_lifts_it(postures):
    run = arm_rig()
    names, hand = arm_joints(run), run.robot.hands["left"]
    on_table = cube_position(run)
    commit(run, 1, names, postures.above, 2.0)
    assert run.wait_for_plan(1, 3.0).status == plan_status_t.SUCCEEDED
    commit(run, 2, names, postures.grasp, 1.5)
    assert run.wait_for_plan(2, 3.0).status == plan_status_t.SUCCEEDED
    np.testing.assert_allclose(cube_position(run), on_table, atol=2e-3)  # the open hand came down around it
    run.gripper("left", True)
    run.advance(1.0)
    # The fingers stop on the cube's faces, either side of it, far from closed.
    fingers = measured(run, hand.gripper_joints)
    assert np.all(np.abs(fingers - CUBE_WIDTH / 2) < PAD_SINK), fingers
    assert abs(fingers[0] - fingers[1]) < 1e-3 and np.all(fingers > hand.gripper_closed + 0.015)
    commit(run, 3, names, postures.above, 2.0)
    assert run.wait_for_plan(3, 3.0).status == plan_status_t.SUCCEEDED
    run.advance(1.0)
    lifted = cube_position(run)
    assert lifted[2] - on_table[2] > 0.11  # off the table, by the lift's 12 cm
    X_WG = run.sim.plant.GetFrameByName(hand.grasp_frame).CalcPoseInWorld(run.plant_context())
    assert np.linalg.norm(X_WG.inverse() @ lifted) < 0.01  # in the hand, where it was grasped


# --- the wrist camera ----------------------------------------------------------------------


def test_the_wrist_camera_publishes_on_its_own_channel_and_sees_the_cube():
    run = InProcessSystem.sim_only(load_scenario(SCENARIO), sensors=True)
    assert set(run.sim.sensors) == {"wrist_camera"}
    color = Collector(run.lcm, "CAMERA_WRIST_CAMERA", image_t)
    depth = Collector(run.lcm, "CAMERA_WRIST_CAMERA_DEPTH", image_t)
    head = Collector(run.lcm, "CAMERA_HEAD_CAMERA", image_t)
    run.advance(0.6)
    assert len(color.messages) == len(depth.messages) == 1 and not head.messages
    frame = color.last
    assert frame.camera == "wrist_camera"
    camera = CameraModel.from_message(frame)
    X_WC = run.sim.plant.GetFrameByName(run.robot.sensors["wrist_camera"].frame).CalcPoseInWorld(run.plant_context())
    np.testing.assert_allclose(camera.X_WC.GetAsMatrix4(), X_WC.GetAsMatrix4(), atol=1e-3)
    # The cube's top face is in the image, green, at its distance along the optical axis.
    top = cube_position(run) + [0.0, 0.0, CUBE_WIDTH / 2]
    (u, v), z = (x[0] for x in camera.project(top))
    assert 0 <= u < frame.width and 0 <= v < frame.height and z > 0
    r, g, b = decode_image(frame)[int(round(v)), int(round(u))].astype(int)
    assert g > r + 40 and g > b + 40, (r, g, b)
    assert float(decode_image(depth.last)[int(round(v)), int(round(u))]) == pytest.approx(z, abs=0.01)


# --- the joint_pd law ------------------------------------------------------------------------------


def pd_scenario(tmp_path) -> str:
    """panda_table's world with the arm's robot file set to controller: joint_pd."""
    data = yaml.safe_load(ARM_FILE.read_text())
    data.update(model=str(ARM_FILE.parent / "panda.urdf"), postures=str(ARM_FILE.parent / "postures.yaml"),
                controller="joint_pd")
    (tmp_path / "robot.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    path = tmp_path / "pd.scenario.yaml"
    path.write_text("include: panda_on_table\nname: panda_pd\nrobot: robot.yaml\n")
    return str(path)


def test_under_joint_pd_the_plant_servos_hold_and_track_without_compensation(tmp_path):
    run = arm_rig(pd_scenario(tmp_path))
    assert run.sim.controller.core.law == "joint_pd"
    run.command(["panda_joint1"], [0.3])  # the servos' targets are the controller's, not joint commands'
    run.advance(1.5)
    assert "follow(s) the joint controller" in run.messages.sim_status.last.last_rejection
    names = run.robot.joint_names
    error = measured(run, names) - nominal(run, names)
    # Plain PD: each joint sags by its gravity torque over its stiffness.
    plant, context = run.sim.plant, run.plant_context()
    tau_g = plant.CalcGravityGeneralizedForces(context)[run.sim.joints.v_index]
    kp = np.array([run.robot.gains_for(n).kp for n in names])
    np.testing.assert_allclose(error, tau_g / kp, atol=2e-3)
    assert np.max(np.abs(error)) > 0.02
    # Plans are the servos' targets: a turn of the base joint and the wrist, which gravity does not load.
    turn = ["panda_joint1", "panda_joint7"]
    commit(run, 1, turn, nominal(run, turn) + [0.4, -0.4], 1.5)
    assert run.wait_for_plan(1, 3.0).status == plan_status_t.SUCCEEDED
    np.testing.assert_allclose(measured(run, turn), nominal(run, turn) + [0.4, -0.4], atol=REACHED / 5)


# --- the robot file's sensor types -------------------------------------------------------------------


def test_sensors_are_typed_in_the_robot_files():
    atlas = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
    assert list(atlas.sensors_of_type("camera")) == ["head_camera"]
    assert list(atlas.sensors_of_type("lidar")) == ["lidar"]
    assert list(atlas.sensors_of_type("frame")) == ["head_camera_right"]
    arm = load_robot_config(ARM_FILE)
    assert list(arm.sensors_of_type("camera")) == ["wrist_camera"] and not arm.sensors_of_type("lidar")


@pytest.mark.parametrize("sensors, problem", [
    ({"wrist_camera": {"frame": "wrist_camera_optical_frame"}}, r"sensors\.wrist_camera\.type': is missing"),
    ({"wrist_camera": {"frame": "wrist_camera_optical_frame", "type": "sonar"}},
     r"got 'sonar'; valid choices are 'camera', 'lidar', 'frame'"),
    ({"a": {"frame": "panda_hand", "type": "lidar"}, "b": {"frame": "panda_hand", "type": "lidar"}},
     r"sensors\.b\.type': a second lidar \(after a\)"),
])
def test_a_sensor_without_a_valid_type_is_refused_by_name(tmp_path, sensors, problem):
    data = yaml.safe_load(ARM_FILE.read_text())
    data.update(model=str(ARM_FILE.parent / "panda.urdf"), sensors=sensors)
    data.pop("postures")
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    with pytest.raises(ConfigError, match=problem):
        load_robot_config(path)
