"""Robot configuration: everything generic code needs to know about a robot.

Generic code (sim, controller, planner, UI) never names a robot's links or
joints; it reads them from a robot file such as models/atlas/robot.yaml. A new
robot is supported by writing another such file next to its model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal, get_args

import numpy as np

from drake_director.config.typed_yaml import ConfigError, field_problem, load_typed_file

Vec3 = tuple[float, float, float]
Side = Literal["left", "right"]
Controller = Literal["whole_body_qp", "joint_pd", "inverse_dynamics"]
"""What runs the robot on the sim side: ``whole_body_qp``, the balance
controller of drake_director/control (a floating base on its feet);
``joint_pd``, joint-level PD servos with effort limits; ``inverse_dynamics``,
joint-space inverse dynamics (PD accelerations through the model's mass
matrix, gravity and Coriolis terms compensated), for a torque-controlled
fixed-base arm."""


@dataclass
class Hand:
    link: str
    palm_frame: str
    grasp_frame: str
    gripper_joints: list[str]
    gripper_open: float
    gripper_closed: float
    arm_group: str | None = None
    """The joint group that carries this hand; None: ``<side>_arm``."""
    grip_gains: Gains | None = None
    """What the closed gripper's servo adds to its joints' ``pd_gains``
    (about the closed position, within the same effort limit): a grip that
    holds hard while the open fingers stay as soft as their gains."""


@dataclass
class Foot:
    link: str
    sole_frame: str
    sole_points: list[Vec3]
    """Contact points in the foot link frame, as in the model's sole shapes."""

    def validate(self) -> None:
        if len(self.sole_points) < 3:
            raise field_problem("sole_points", "needs at least 3 points to span a support polygon")


SensorType = Literal["camera", "lidar", "frame"]
"""What the sim makes of a sensor: ``camera``, a rendered colour and depth
camera on the frame (optical: z forward, x right, y down), published on
``<channels.camera_prefix><SENSOR NAME>`` and ``..._DEPTH``; ``lidar``, a
spinning LIDAR ray cast against the world, its sweeps on
``channels.lidar_sweep``; ``frame``, a sensor the sim does not simulate
(the second eye of a stereo head): its frame, for planning and views."""


@dataclass
class Sensor:
    frame: str
    type: SensorType
    """See SensorType: generic code finds sensors by type, never by name."""


@dataclass
class Gains:
    kp: float
    kd: float

    def validate(self) -> None:
        if self.kp < 0 or self.kd < 0:
            raise field_problem("kp", "gains must not be negative")


@dataclass
class NominalPosture:
    joints: dict[str, float]
    """Joint positions; joints not listed stand at 0 (clamped into limits)."""
    base_xyz: Vec3 | None = None
    """Base position; None places a floating robot's lowest sole on z = 0."""
    base_rpy: Vec3 = (0.0, 0.0, 0.0)


@dataclass
class Channels:
    state: str = "EST_ROBOT_STATE"
    command: str = "ROBOT_JOINT_COMMAND"
    sim_status: str = "SIM_STATUS"
    plan: str = "COMMITTED_ROBOT_PLAN"
    plan_status: str = "PLAN_STATUS"
    gripper: str = "GRIPPER_COMMAND"
    stop: str = "STOP_COMMAND"
    controller_command: str = "CONTROLLER_COMMAND"
    """controller_command_t: "restart" the controller after its process died or went silent."""
    footsteps: str = "COMMITTED_FOOTSTEP_PLAN"
    planner_request: str = "PLANNER_REQUEST"
    planner_response: str = "PLANNER_RESPONSE"
    affordances: str = "AFFORDANCE_UPDATE"
    affordance_request: str = "AFFORDANCE_REQUEST"
    lidar_sweep: str = "LIDAR_SWEEP"
    sensor_request: str = "SENSOR_REQUEST"
    camera_prefix: str = "CAMERA_"
    """Camera images go on <prefix><SENSOR NAME> (colour) and ..._DEPTH."""


@dataclass
class TaskGains:
    """A PD task: desired acceleration = kp * error - kd * rate, in the QP with weight."""

    kp: float
    kd: float
    weight: float


@dataclass
class StepLimits:
    """What one footstep may do, relative to the stance foot's sole frame."""

    max_forward: float = 0.45
    max_backward: float = 0.25
    min_width: float = 0.15
    """Lateral distance between the sole frames, toward the stepping side."""
    max_width: float = 0.45
    max_yaw: float = 0.8
    max_height_change: float = 0.25
    max_swing_travel: float = 0.75
    """How far [m, horizontal] a foot may swing from where it lifted off."""
    max_climb_travel: float = 0.4
    """How far it may swing when it also rises more than CLIMB_HEIGHT
    (measured: a 0.79 m swing up a 0.23 m stair toppled the robot, and one of
    0.44 m from the last tread onto a landing; 0.28-0.4 m stair to stair and
    0.41 m onto a 0.2 m block hold)."""
    max_drop_travel: float = 0.45
    """How far it may swing when it drops more than CLIMB_HEIGHT, up to
    shallow_drop (a terrain block's 0.15 m: 0.45 m held)."""
    max_deep_drop_travel: float = 0.32
    """How far it may swing dropping deep_drop or more; between the two the
    limit runs linearly. Off a running board both feet then go to its edge
    and step down one beside the other (measured: a 0.41 m stride off a
    0.237 m board put the stance ankle at its limit and the robot fell;
    0.30 m from the edge, the trailing foot rolling onto its toes, held)."""
    shallow_drop: float = 0.15
    deep_drop: float = 0.20
    max_tilted_travel: float = 0.45
    """How far it may swing from or onto a surface tilted more than
    TILTED_SURFACE (measured: a 0.71 m swing over a terrain row onto a
    block tilted 14 degrees came down on its near edge, flat, 12 degrees
    off the block's face)."""
    min_swing_height: float = 0.02
    max_swing_height: float = 0.35
    min_step_duration: float = 0.4
    min_transfer_duration: float = 0.2

    def drop_travel(self, drop):
        """The longest swing [m] down a drop [m] (positive down; arrays too)."""
        return np.interp(drop, [self.shallow_drop, self.deep_drop], [self.max_drop_travel, self.max_deep_drop_travel])

    def validate(self) -> None:
        for name in ("max_forward", "max_width", "max_yaw", "max_height_change", "max_swing_travel",
                     "max_climb_travel", "max_drop_travel", "max_deep_drop_travel", "max_tilted_travel",
                     "shallow_drop", "min_swing_height", "min_step_duration", "min_transfer_duration"):
            if not getattr(self, name) > 0.0:
                raise field_problem(name, f"{getattr(self, name)} must be more than 0")
        if not 0.0 <= self.max_backward:
            raise field_problem("max_backward", f"{self.max_backward} m must not be negative")
        if not 0.0 <= self.min_width < self.max_width:
            raise field_problem("min_width", f"{self.min_width} m is outside [0, max_width {self.max_width} m)")
        if not self.max_yaw < math.pi:
            raise field_problem("max_yaw", f"{self.max_yaw} rad must be less than pi")
        if not self.shallow_drop < self.deep_drop:
            raise field_problem("deep_drop", f"{self.deep_drop} m must be more than shallow_drop "
                                f"{self.shallow_drop} m (the drop travel limit runs linearly between them)")
        for name in ("max_climb_travel", "max_drop_travel", "max_tilted_travel"):
            if getattr(self, name) > self.max_swing_travel:
                raise field_problem(name, f"{getattr(self, name)} m is more than max_swing_travel "
                                    f"{self.max_swing_travel} m (it bounds a swing that max_swing_travel bounds too)")
        if self.max_deep_drop_travel > self.max_drop_travel:
            raise field_problem("max_deep_drop_travel", f"{self.max_deep_drop_travel} m is more than "
                                f"max_drop_travel {self.max_drop_travel} m (a deeper drop swings shorter)")
        if self.min_swing_height > self.max_swing_height:
            raise field_problem("max_swing_height", f"{self.max_swing_height} m is less than min_swing_height "
                                f"{self.min_swing_height} m")


@dataclass
class PushSettings:
    """A hand pushing along a direction with a force limit (a door pushed
    open): the arm held compliant along the push, stiff across it."""

    across: TaskGains = field(default_factory=lambda: TaskGains(kp=400.0, kd=40.0, weight=50.0))
    """The hand's position across the push follows the plan's hand path."""
    along: TaskGains = field(default_factory=lambda: TaskGains(kp=25.0, kd=10.0, weight=50.0))
    """Along the push, softly: the hand may lag behind its path."""
    orientation: TaskGains = field(default_factory=lambda: TaskGains(kp=200.0, kd=28.0, weight=20.0))
    """A push that holds the hand's orientation (HandPush.hold_orientation)
    follows the plan's with these: with the arm's posture soft nothing else
    holds it, and a plug pulled out of its socket came out turned 29
    degrees in a wrist that gave (measured)."""
    lag_at_limit: float = 0.05
    """How far [m] behind its planned point along the push the hand lags
    when it pushes with the force limit: the force the controller expects
    back (and balances against) grows with the lag up to the limit."""
    arm_posture_weight: float = 0.1
    """The pushing arm's posture weight (the null space of the hand's position)."""
    arm_posture_kp_scale: float = 0.1
    """...and its posture kp's scale: the planned arm posture shapes the arm, it does not push it."""
    max_force: float = 150.0
    """N: the most a plan may push with."""
    reached: float = 0.03
    """A push succeeds when, at its end, the hand is this close [m] to its planned end along the push."""


@dataclass
class BalanceSettings:
    """Tuning of the whole-body QP balance controller (see drake_director/control)."""

    control_period: float = 0.002
    control_delay: float = 0.001
    """How long [s] after the state it answers a tick's torques apply: a real
    controller's latency, one plant step here. In the sim the controller's
    own process computes the tick meanwhile, while the plant steps (0: the
    sim waits for the torques at each tick)."""
    mu: float = 0.7
    """Friction coefficient the controller assumes (below the sim's)."""
    com: TaskGains = field(default_factory=lambda: TaskGains(kp=60.0, kd=16.0, weight=100.0))
    pelvis_orientation: TaskGains = field(default_factory=lambda: TaskGains(kp=100.0, kd=20.0, weight=20.0))
    torso_orientation: TaskGains = field(default_factory=lambda: TaskGains(kp=100.0, kd=20.0, weight=10.0))
    posture: TaskGains = field(default_factory=lambda: TaskGains(kp=100.0, kd=20.0, weight=1.0))
    plan_posture_weight: float = 10.0
    """Posture weight of the joints a running plan moves."""
    plan_posture_kp: float = 900.0
    """Posture kp [1/s^2] of the joints a plan moves (kd scales with its root):
    inverse dynamics is only as stiff as kp times a joint's inertia, and a
    wrist's is tiny, so a held wheel rim would push a soft wrist aside."""
    plan_posture_ki: float = 3000.0
    """Integral gain [1/s^3] on the plan joints' error: unmodelled loads (a
    wheel's drag, a held object) leave no standing error. Stable below
    plan_posture_kp x its kd."""
    plan_posture_bias_limit: float = 2000.0
    """Largest integral acceleration [rad/s^2] (anti-windup)."""
    foot_damping: float = 20.0
    """Stance feet: commanded acceleration -foot_damping * velocity."""
    regularization: float = 1e-4
    swing_foot: TaskGains = field(default_factory=lambda: TaskGains(kp=400.0, kd=40.0, weight=100.0))
    walking_leg_posture_weight: float = 0.01
    """Posture weight of the leg joints while walking (the feet lead them),
    and while a plan moves them (the CoM task leads them)."""
    moving_base_com_margin: float = 0.04
    """How far (m) inside the support polygon plans that move the base keep
    the CoM: a quasi-static 2 cm is too little room to balance the motion."""
    settle_duration: float = 1.0
    """Double support after the last footstep before the plan succeeds."""
    zmp_height: float | None = None
    """CoM height for the ZMP planner; None uses the height at the start."""
    landing_tolerance: float = 0.04
    """How far [m] a foot may land from its planned foothold before the plan
    stops (the paper's clipped foot: an edge caught, a block not where it was
    fitted); twice its value in rad, how far the sole may tilt from the plan's."""
    steps: StepLimits = field(default_factory=StepLimits)
    push: PushSettings = field(default_factory=lambda: PushSettings())

    def validate(self) -> None:
        if not 0.0 < self.control_period <= 0.01:
            raise field_problem("control_period", f"{self.control_period} s is outside (0, 0.01]")
        if not 0.0 <= self.control_delay < self.control_period:
            raise field_problem("control_delay", f"{self.control_delay} s is outside [0, control_period "
                                f"{self.control_period} s); one plant step is usual")
        if not 0.0 <= self.moving_base_com_margin < 0.2:
            raise field_problem("moving_base_com_margin", f"{self.moving_base_com_margin} m is outside [0, 0.2)")


@dataclass
class RobotConfig:
    name: str
    model: str
    """Model file, relative to the robot file (or a package:// URL)."""
    base_link: str
    floating_base: bool
    joint_groups: dict[str, list[str]]
    nominal_posture: NominalPosture
    pd_gains: dict[str, Gains]
    """PD gains per joint group, used for joint-level position commands."""
    hands: dict[Side, Hand] = field(default_factory=dict)
    feet: dict[Side, Foot] = field(default_factory=dict)
    sensors: dict[str, Sensor] = field(default_factory=dict)
    channels: Channels = field(default_factory=Channels)
    postures: str | None = None
    """Posture library file, relative to the robot file."""
    footstep_patterns: str | None = None
    """Footstep patterns on support surfaces, relative to the robot file."""
    torso_link: str | None = None
    """Link whose orientation the balance controller keeps upright."""
    balance: BalanceSettings = field(default_factory=BalanceSettings)
    """Used only by the whole_body_qp controller."""
    controller: Controller = "whole_body_qp"
    """What runs the robot on the sim side (see Controller)."""
    source: str = ""
    """The file this configuration came from (filled in by the loader)."""

    def validate(self) -> None:
        grouped = [j for joints in self.joint_groups.values() for j in joints]
        seen = set()
        for j in grouped:
            if j in seen:
                raise field_problem("joint_groups", f"joint '{j}' is in more than one group")
            seen.add(j)
        for group in self.pd_gains:
            if group not in self.joint_groups:
                raise field_problem(
                    f"pd_gains.{group}",
                    f"is not a joint group; groups are {', '.join(self.joint_groups)}",
                )
        for group in self.joint_groups:
            if group not in self.pd_gains:
                raise field_problem(f"pd_gains.{group}", "is missing (every joint group needs gains)")
        for side, hand in self.hands.items():
            group = hand.arm_group or f"{side}_arm"
            if group not in self.joint_groups:
                unset = "" if hand.arm_group else " (arm_group is unset, so the arm is '<side>_arm')"
                raise field_problem(f"hands.{side}.arm_group", f"no joint group '{group}'{unset}; "
                                    f"groups are {', '.join(self.joint_groups)}")
            for j in hand.gripper_joints:
                if j not in seen:
                    raise field_problem(f"hands.{side}.gripper_joints", f"'{j}' is in no joint group")
        if not self.stands_on_feet and self.nominal_posture.base_xyz is None:
            raise field_problem("nominal_posture.base_xyz",
                                "is needed for a robot that does not stand on feet (a fixed base, or no feet)")
        lidars = [name for name, sensor in self.sensors.items() if sensor.type == "lidar"]
        if len(lidars) > 1:
            raise field_problem(f"sensors.{lidars[1]}.type", f"a second lidar (after {lidars[0]}); lidar sweeps "
                                "go on one channel (channels.lidar_sweep), so a robot has at most one")
        if self.controller == "whole_body_qp" and not self.stands_on_feet:
            others = ", ".join(repr(c) for c in get_args(Controller) if c != "whole_body_qp")
            raise field_problem("controller", "'whole_body_qp' balances a floating base on its feet, and this "
                                f"robot has {'no feet' if self.floating_base else 'a fixed base'}; "
                                f"valid choices for it are {others}")

    @property
    def stands_on_feet(self) -> bool:
        """A floating base on feet: the robot must balance (the QP controller,
        balance constraints in plans). Derived from the file, not a flag."""
        return self.floating_base and bool(self.feet)

    def sensors_of_type(self, kind: SensorType) -> dict[str, Sensor]:
        """This robot's sensors of type ``kind``, by name, in the file's order."""
        return {name: sensor for name, sensor in self.sensors.items() if sensor.type == kind}

    def arm_joints(self, side: Side) -> list[str]:
        """The joints of the arm that carries ``side``'s hand, base to hand."""
        hand = self.hands[side]
        return list(self.joint_groups[hand.arm_group or f"{side}_arm"])

    @property
    def joint_names(self) -> list[str]:
        """Every joint of the robot, in the order of its joint groups."""
        return [j for joints in self.joint_groups.values() for j in joints]

    def model_path(self) -> str:
        """The model as a file path, or as the package URL it was given as."""
        if "://" in self.model:
            return self.model
        return str((Path(self.source).parent / self.model).resolve())

    def postures_path(self) -> Path | None:
        return None if self.postures is None else (Path(self.source).parent / self.postures).resolve()

    def footstep_patterns_path(self) -> Path | None:
        if self.footstep_patterns is None:
            return None
        return (Path(self.source).parent / self.footstep_patterns).resolve()

    def gains_for(self, joint: str) -> Gains:
        for group, joints in self.joint_groups.items():
            if joint in joints:
                return self.pd_gains[group]
        raise KeyError(joint)

    def error(self, field_name: str, problem: str) -> ConfigError:
        """A ConfigError that points at this robot file."""
        return ConfigError(self.source, field_name, problem)

    def check_against_plant(self, plant, model_instance) -> None:
        """Checks that every name in this file exists in the parsed model."""
        def has_joint(name: str) -> bool:
            return plant.HasJointNamed(name, model_instance)

        def has_frame(name: str) -> bool:
            return plant.HasFrameNamed(name, model_instance)

        if not plant.HasBodyNamed(self.base_link, model_instance):
            raise self.error("base_link", f"the model has no link '{self.base_link}'")
        if self.torso_link is not None and not plant.HasBodyNamed(self.torso_link, model_instance):
            raise self.error("torso_link", f"the model has no link '{self.torso_link}'")
        for group, joints in self.joint_groups.items():
            for j in joints:
                if not has_joint(j):
                    raise self.error(f"joint_groups.{group}", f"the model has no joint '{j}'")
        movable = [
            plant.get_joint(i).name()
            for i in plant.GetJointIndices(model_instance)
            if plant.get_joint(i).num_velocities() == 1
        ]
        missing = sorted(set(movable) - set(self.joint_names))
        if missing:
            raise self.error("joint_groups", f"joints in no group: {', '.join(missing)}")
        for j in self.nominal_posture.joints:
            if j not in self.joint_names:
                raise self.error(f"nominal_posture.joints.{j}", "is not a joint of the robot")
        for side, hand in self.hands.items():
            for attr in ("palm_frame", "grasp_frame"):
                if not has_frame(getattr(hand, attr)):
                    raise self.error(f"hands.{side}.{attr}", f"the model has no frame '{getattr(hand, attr)}'")
            for j in hand.gripper_joints:
                if j not in self.joint_names:
                    raise self.error(f"hands.{side}.gripper_joints", f"'{j}' is not a joint of the robot")
        for side, foot in self.feet.items():
            if not has_frame(foot.sole_frame):
                raise self.error(f"feet.{side}.sole_frame", f"the model has no frame '{foot.sole_frame}'")
            if not plant.HasBodyNamed(foot.link, model_instance):
                raise self.error(f"feet.{side}.link", f"the model has no link '{foot.link}'")
        for name, sensor in self.sensors.items():
            if not has_frame(sensor.frame):
                raise self.error(f"sensors.{name}.frame", f"the model has no frame '{sensor.frame}'")


def load_robot_config(path: str | Path) -> RobotConfig:
    """Loads a robot file; any wrong or missing field fails here, by name."""
    config = load_typed_file(path, RobotConfig)
    config.source = str(Path(path).resolve())
    return config
