"""Builds the robot-side Drake Diagram of a scenario.

One function turns a Scenario into a Diagram: MultibodyPlant with the robot
and the world, Drake's viewer messages (so ``meldis`` shows it), and the
robot's LCM interface (state out, joint commands in, sim status). Later parts
(controller, sensors) add themselves to the same builder, with the same port
names a real robot's interface would have. Which controller runs the robot
is the robot file's ``controller``: the whole-body balance QP for
``whole_body_qp``, the joint-space controller for ``inverse_dynamics`` and
``joint_pd``.
"""

from __future__ import annotations

import secrets
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from lcm import LCM
from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams, Role
from pydrake.lcm import DrakeLcmInterface
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.parsing import Parser, ProcessModelDirectives
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import JointActuatorIndex, ModelInstanceIndex, PdControllerGains
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource
from pydrake.geometry import DrakeVisualizer, DrakeVisualizerParams

from drake_director.comms.lcm_handle import LcmMessagePublisher, LcmPump
from drake_director.comms.refusals import Refusals
from drake_director.control.command_screen import CommandBounds
from drake_director.control.controller_system import ControllerSystem, WholeBodyController
from drake_director.control.joint_controller import gripper_joints
from drake_director.control.joint_controller import servo_joints as joint_controller_servos
from drake_director.control.joint_controller_system import JointControllerSystem
from drake_director.robot.joint_map import JointMap, make_joint_map
from drake_director.robot.plant import add_robot
from drake_director.comms.lcmtypes import robot_state_t
from drake_director.config.robot_config import RobotConfig, load_robot_config
from drake_director.config.scenario import Scenario, make_package_map
from drake_director.sim.disturbance import PushDisturbance
from drake_director.sim.gripper_squeeze import GripperSqueeze
from drake_director.sim.mechanisms import Mechanisms
from drake_director.sim.robot_interface import (
    JointCommandReceiver,
    RobotStateEncoder,
    SimStatusPublisher,
)
from drake_director.control.wall_account import WallAccount
from drake_director.config.typed_yaml import ConfigError

ControlMode = Literal["auto", "balance", "joint", "servo", "limp"]
_DRIVEN_BY = {"balance": "the balance controller", "joint": "the joint controller"}
"""What moves the joints that refuse joint commands, for the receiver's refusals."""


@dataclass
class Sim:
    """The built diagram and the handles tests and tools need."""

    diagram: Diagram
    plant: MultibodyPlant
    robot: RobotConfig
    robot_instance: ModelInstanceIndex
    joints: JointMap
    receiver: JointCommandReceiver | None
    controller: ControllerSystem | None
    """The balance controller (WholeBodyController) or the joint controller
    (JointControllerSystem); None on servos or limp."""
    pusher: PushDisturbance | None
    """Present when built with pushes=True."""
    X_WB_nominal: RigidTransform
    q_nominal: np.ndarray
    """Nominal joint positions, in robot-file order."""
    sensors: dict = field(default_factory=dict)
    """The sensor publishers by the robot file's sensor names (its cameras and lidar)."""
    account: WallAccount = field(default_factory=WallAccount)
    """Where the systems add their wall time (the sim status reports it)."""
    refusals: Refusals = field(default_factory=Refusals)
    """Every message the robot side refused, per channel (the sim status reports them)."""
    session_id: int = 0
    """This run of the robot: its states say it, and it takes plans planned from them only."""

    def close(self) -> None:
        """Ends the controller's process, if it has one."""
        if self.controller is not None:
            self.controller.close()


def nominal_joint_positions(robot: RobotConfig, joints: JointMap) -> np.ndarray:
    q = np.array([robot.nominal_posture.joints.get(n, 0.0) for n in joints.names])
    return joints.clamp(q)


def nominal_base_pose(robot: RobotConfig) -> RigidTransform:
    """The base pose of the nominal posture: as given, or with the lowest
    sole point on z = 0 when the robot file leaves the height open."""
    posture = robot.nominal_posture
    rotation = RollPitchYaw(np.array(posture.base_rpy)).ToRotationMatrix()
    if posture.base_xyz is not None:
        return RigidTransform(rotation, np.array(posture.base_xyz))
    if not robot.floating_base or not robot.feet:
        raise robot.error("nominal_posture.base_xyz", "is needed for a robot that does not stand on feet")
    plant = MultibodyPlant(0.0)
    instance = add_robot(plant, robot)
    plant.Finalize()
    joints = make_joint_map(plant, instance, robot)
    context = plant.CreateDefaultContext()
    base = plant.GetBodyByName(robot.base_link, instance)
    plant.SetFreeBodyPose(context, base, RigidTransform(rotation, np.zeros(3)))
    q = plant.GetPositions(context, instance)
    q[joints.q_index] = nominal_joint_positions(robot, joints)
    plant.SetPositions(context, instance, q)
    lowest = np.inf
    for foot in robot.feet.values():
        X_WF = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(foot.link, instance))
        for p in foot.sole_points:
            lowest = min(lowest, (X_WF @ np.array(p))[2])
    return RigidTransform(rotation, np.array([0.0, 0.0, -lowest]))


def build_sim(
    scenario: Scenario,
    lcm: LCM | None,
    *,
    viewer_lcm: DrakeLcmInterface | None = None,
    meshcat: Meshcat | None = None,
    builder: DiagramBuilder | None = None,
    control: ControlMode = "auto",
    qp_solver: str = "proxqp",
    qp_equality_first: bool = True,
    controller_process: bool = True,
    pushes: bool = False,
    sensors: bool = True,
    bounds: CommandBounds | None = None,
) -> Sim:
    """Builds the sim Diagram of ``scenario``.

    ``lcm`` carries the robot interface (None: no LCM, for benchmarks and
    tests). ``control`` picks what drives the joints: ``balance``, the
    whole-body QP controller (grippers on servos); ``joint``, the
    joint-space controller (control/joint_controller.py; grippers on
    servos); ``servo``, joint-level PD servos holding their targets;
    ``limp``, nothing (the plant alone); ``auto``, the robot file's
    ``controller``: balance for ``whole_body_qp`` (servos when the scenario
    harnesses its base), the joint controller for ``inverse_dynamics`` and
    ``joint_pd``.
    ``qp_solver`` and ``qp_equality_first`` pick the balance QP's solver
    (see drake_director/control/qp_solvers.py); ``controller_process`` runs
    that controller in a process of its own (the same motion, faster: see
    drake_director/control/controller_process.py), else in this one.
    ``viewer_lcm``, when given, receives Drake's viewer messages for meldis.
    ``pushes`` adds a PushDisturbance to shove the robot with.
    ``sensors`` adds the scenario's head camera and LIDAR (they publish, so
    only with ``lcm``). ``bounds`` are what the robot refuses of the plans it
    is sent (command_screen.CommandBounds; the scenario's max plan age).
    """
    builder = builder or DiagramBuilder()
    config = MultibodyPlantConfig(
        time_step=scenario.plant.time_step,
        discrete_contact_approximation=scenario.plant.discrete_contact_approximation,
    )
    plant, scene_graph = AddMultibodyPlant(config, builder)
    parser = Parser(plant)
    parser.package_map().AddMap(make_package_map())
    robot = load_robot_config(scenario.robot_path())
    instance = add_robot(plant, robot, parser=parser)
    try:
        ProcessModelDirectives(scenario.model_directives(), plant, parser)
    except RuntimeError as e:
        raise ConfigError(scenario.source, "directives", str(e)) from e

    X_WB = scenario.robot_pose.transform() @ nominal_base_pose(robot)
    base = plant.GetBodyByName(robot.base_link, instance)
    welded = scenario.base == "harnessed" or not robot.floating_base
    if welded:
        if scenario.base == "harnessed" and robot.floating_base:  # (a fixed base is welded where it stands)
            X_WB = RigidTransform(X_WB.rotation(), X_WB.translation() + [0, 0, scenario.harness.clearance])
        plant.WeldFrames(plant.world_frame(), base.body_frame(), X_WB)
    if control == "auto":
        if robot.controller == "whole_body_qp":
            control = "servo" if welded else "balance"
        else:
            control = "joint"
    if control == "balance" and welded:
        raise ConfigError(scenario.source, "base", "the balance controller needs base: floating")
    if control == "joint" and not welded:
        raise ConfigError(scenario.source, "base", "the joint controller drives a welded base's joints: a robot "
                          "file with floating_base: false, or base: harnessed")
    servo_joints = _servo_joints(robot, control)
    # Joint commands move the servos no controller drives (under the joint controller, the grippers).
    commanded = set(gripper_joints(robot)) if control == "joint" else servo_joints
    for k in range(plant.num_actuators()):  # the per-instance list exists only once finalized
        actuator = plant.get_mutable_joint_actuator(JointActuatorIndex(k))
        if actuator.model_instance() != instance or actuator.joint().name() not in servo_joints:
            continue
        gains = robot.gains_for(actuator.joint().name())
        actuator.set_controller_gains(PdControllerGains(p=gains.kp, d=gains.kd))
    plant.Finalize()

    joints = make_joint_map(plant, instance, robot)
    q_nominal = nominal_joint_positions(robot, joints)
    q0 = plant.GetDefaultPositions(instance)
    q0[joints.q_index] = q_nominal
    if joints.floating_base:
        q0[0:4] = X_WB.rotation().ToQuaternion().wxyz()
        q0[4:7] = X_WB.translation()
    plant.SetDefaultPositions(instance, q0)

    receiver = controller = None
    account = WallAccount()
    refusals = Refusals()
    session_id = secrets.randbits(62) + 1
    bounds = bounds or CommandBounds(max_plan_age=scenario.lcm.max_plan_age)
    screening = dict(session_id=session_id, refusals=refusals, bounds=bounds)
    if control == "balance":
        controller = builder.AddSystem(WholeBodyController(robot, joints, lcm, solver=qp_solver,
                                                           equality_first=qp_equality_first,
                                                           own_process=controller_process, account=account,
                                                           hold=_hold_inertia(plant, instance, joints,
                                                                              scenario.plant.time_step),
                                                           **screening))
        controller.set_name("whole_body_controller")
    elif control == "joint":
        controller = builder.AddSystem(JointControllerSystem(robot, joints, lcm, X_WB, q_nominal, account=account,
                                                             **screening))
        controller.set_name("joint_controller")
    actuation = []
    if controller is not None:
        builder.Connect(plant.get_state_output_port(instance), controller.GetInputPort("state"))
        actuation.append(controller.GetOutputPort("actuation"))
    servo_targets = None
    if lcm is not None:
        receiver = _add_lcm_interface(builder, plant, scenario, robot, instance, joints,
                                      lcm, None if joints.floating_base else X_WB, q_nominal,
                                      commanded, account, controller,
                                      _DRIVEN_BY.get(control, _DRIVEN_BY["balance"]), refusals, session_id)
        servo_targets = receiver.GetOutputPort("desired_state")
        if GripperSqueeze.needed(robot):  # a closed gripper's squeeze beside the controller's torques
            squeeze = builder.AddSystem(GripperSqueeze(robot, joints))
            squeeze.set_name("gripper_squeeze")
            builder.Connect(plant.get_state_output_port(instance), squeeze.GetInputPort("state"))
            builder.Connect(servo_targets, squeeze.GetInputPort("desired_state"))
            actuation.append(squeeze.GetOutputPort("actuation"))
    if len(actuation) == 1:
        builder.Connect(actuation[0], plant.get_actuation_input_port(instance))
    elif actuation:
        total = builder.AddSystem(Adder(len(actuation), plant.num_actuated_dofs(instance)))
        total.set_name("actuation_sum")
        for k, port in enumerate(actuation):
            builder.Connect(port, total.get_input_port(k))
        builder.Connect(total.get_output_port(), plant.get_actuation_input_port(instance))
    elif control != "limp":
        act = joints.actuated_to_joint
        hold = builder.AddSystem(
            ConstantVectorSource(np.concatenate([q_nominal[act], np.zeros(len(act))]))
        )
        servo_targets = hold.get_output_port()
    if servo_targets is not None:
        if control == "joint":  # the joint controller sets the targets of the joints it drives
            builder.Connect(servo_targets, controller.GetInputPort("servo_targets"))
            servo_targets = controller.GetOutputPort("desired_state")
        builder.Connect(servo_targets, plant.get_desired_state_input_port(instance))
    sensor_systems = {}
    if sensors and lcm is not None:
        from drake_director.sim.sensors import add_sensors  # open3d and the renderer: only when used
        sensor_systems = add_sensors(builder, plant, scene_graph, robot, instance, scenario.sensors, lcm, account,
                                     refusals)
    if scenario.mechanisms:  # the latches: through the plant's generalized-force input
        try:
            mechanisms = builder.AddSystem(Mechanisms(plant, scenario.mechanisms))
        except ValueError as e:
            raise ConfigError(scenario.source, "mechanisms", str(e)) from e
        mechanisms.set_name("mechanisms")
        builder.Connect(plant.get_state_output_port(), mechanisms.get_input_port())
        builder.Connect(mechanisms.get_output_port(), plant.get_applied_generalized_force_input_port())
    pusher = None
    if pushes:  # a Python system the plant evaluates every step: only when wanted
        pusher = builder.AddSystem(PushDisturbance())
        pusher.set_name("push_disturbance")
        builder.Connect(pusher.get_output_port(), plant.get_applied_spatial_force_input_port())
    if viewer_lcm is not None:
        DrakeVisualizer.AddToBuilder(
            builder, scene_graph, lcm=viewer_lcm,
            params=DrakeVisualizerParams(publish_period=scenario.lcm.viewer_period),
        )
    if meshcat is not None:
        MeshcatVisualizer.AddToBuilder(
            builder, scene_graph, meshcat, MeshcatVisualizerParams(role=Role.kIllustration)
        )
    diagram = builder.Build()
    diagram.set_name(f"drake_director_sim_{scenario.name}")
    return Sim(diagram, plant, robot, instance, joints, receiver, controller, pusher, X_WB, q_nominal,
               sensor_systems, account, refusals, session_id)


def _hold_inertia(plant: MultibodyPlant, instance: ModelInstanceIndex, joints: JointMap,
                  time_step: float) -> tuple[np.ndarray, float]:
    """Each actuated joint's inertia with every other joint free, 1 / (M^-1)_ii
    in the default posture (what a joint's own torque moves), and the plant's
    step: what bounds the gains of the damped hold (safe_hold.py)."""
    context = plant.CreateDefaultContext()
    M_inverse = np.linalg.inv(plant.CalcMassMatrix(context))
    starts = [plant.GetJointByName(name, instance).velocity_start() for name in joints.actuated]
    return np.array([1.0 / M_inverse[i, i] for i in starts]), time_step


def _servo_joints(robot: RobotConfig, control: str) -> set[str]:
    """Joints on PD servos: all of them, only the grippers (under the
    balance controller), those the joint controller leaves to them, or none
    (limp)."""
    if control == "servo":
        return set(robot.joint_names)
    if control == "balance":
        return {j for hand in robot.hands.values() for j in hand.gripper_joints}
    if control == "joint":
        return set(joint_controller_servos(robot))
    return set()


def _add_lcm_interface(builder, plant, scenario, robot, instance, joints, lcm,
                       X_WB_fixed, q_nominal, commanded, account, controller,
                       driven_by: str, refusals: Refusals, session_id: int) -> JointCommandReceiver:
    """State out, joint commands (for the ``commanded`` joints) and gripper
    commands in (the receiver's ``desired_state``, for the caller to
    connect), sim status out."""
    builder.AddSystem(LcmPump(lcm, scenario.lcm.command_poll_period)).set_name("lcm_pump")
    encoder = builder.AddSystem(RobotStateEncoder(robot.name, joints, X_WB_fixed, session_id))
    encoder.set_name("robot_state_encoder")
    builder.Connect(plant.get_state_output_port(instance), encoder.GetInputPort("state"))
    builder.Connect(plant.get_net_actuation_output_port(instance), encoder.GetInputPort("actuation"))
    publisher = builder.AddSystem(
        LcmMessagePublisher(lcm, robot.channels.state, robot_state_t, scenario.lcm.robot_state_period, account)
    )
    publisher.set_name("robot_state_publisher")
    builder.Connect(encoder.get_output_port(), publisher.get_input_port())

    receiver = builder.AddSystem(
        JointCommandReceiver(lcm, robot, joints, q_nominal, scenario.lcm.command_poll_period, commanded,
                             driven_by, refusals)
    )
    receiver.set_name("joint_command_receiver")
    status = builder.AddSystem(
        SimStatusPublisher(lcm, robot.channels.sim_status, scenario.name,
                           scenario.base if robot.floating_base else "fixed",
                           scenario.lcm.sim_status_period, receiver, account, controller,
                           controller.period if controller is not None else 0.0, refusals)
    )
    status.set_name("sim_status_publisher")
    builder.Connect(receiver.GetOutputPort("counters"), status.get_input_port())
    return receiver
