"""The balance controller's modes: what the QP tracks, and when that changes.

The controller is in one mode at a time. Each mode owns the references the
QP tracks (``refs``), sets them every tick (``track``) and says what comes
next: when it ends, when a stop or a fall comes, and whether it takes a new
plan (``refusal``). A mode hands its references on to the next, so what
one set (a plan's posture weights, where it left the torso) holds until
another changes it.

    Standing   --joint plan-->  TrackingPlan  --ends or stop-->  Standing
    Standing   --footsteps-->   Walking       --ends-->          Standing
    Walking    --stop-->        Landing (a foot in the air), else Standing
    Landing    --ends-->        Standing;   --footsteps-->  Walking
    any mode   --fall-->        Fallen        --back up-->       Standing

Standing takes any plan; TrackingPlan and Walking refuse new ones until
they end or are stopped; Landing takes footsteps only; Fallen takes none.
The modes send nothing: the controller (controller.py) turns the Reports
they return into plan-status messages.
"""

from __future__ import annotations

import abc
import dataclasses
import enum
from dataclasses import dataclass, field

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from scipy.spatial import ConvexHull

from drake_director.comms.lcmtypes import plan_status_t
from drake_director.config.robot_config import BalanceSettings, RobotConfig
from drake_director.control.commands import FootstepCommand, JointTrajectoryCommand
from drake_director.control.plans import (
    SHORT_OF_POSTURE,
    JointTrajectoryPlan,
    PlanRefused,
    check_feet_stay,
    check_joint_trajectory,
    check_no_servo_joints,
)
from drake_director.control.walking import (Phase, WalkingPlan, check_steps, footsteps_from, plan_put_down, plan_walking,
                                           restart_swing)
from drake_director.control.whole_body_qp import BalanceReferences, PushTarget, WholeBodyQp
from drake_director.robot.joint_map import joints_between
from drake_director.robot.planned_body import PlannedBody

REACHED = 0.05
"""A joint plan succeeds once its joints are this close [rad] to its last knot."""
REACH_GRACE = 2.0
"""How long [s] after its end a joint plan may take to get there before it fails short."""


class PlanKind(enum.Enum):
    """The plans the controller runs; the values are plan_status_t's plan_type."""

    JOINT_TRAJECTORY = "joint_trajectory"
    FOOTSTEPS = "footsteps"


@dataclass(frozen=True)
class Report:
    """A plan status for the controller to send."""

    plan_id: int
    status: int
    """A plan_status_t status: EXECUTING, SUCCEEDED, FAILED or STOPPED."""
    reason: str = ""
    code: int = plan_status_t.REASON_NONE
    """A plan_status_t REASON_*: what ``reason`` says."""


@dataclass(frozen=True)
class Refusal:
    """Why a mode takes no new plan now."""

    code: int
    """A plan_status_t REASON_*."""
    why: str


@dataclass(frozen=True)
class Transition:
    """A mode's end: the mode that follows, and what to report (None: nothing)."""

    next: Mode
    report: Report | None = None


def joint_plan_outcome(plan: JointTrajectoryPlan, elapsed: float, q_joints: np.ndarray) -> Report | None:
    """How a joint plan stands ``elapsed`` s after its start, with the joints
    at ``q_joints`` (robot-file order): None while it runs, and after its end
    while its joints are still getting there (up to REACH_GRACE); then
    SUCCEEDED within REACHED of its last knot, else FAILED short of its
    posture. Every controller's plans end by this rule."""
    if elapsed < plan.duration:
        return None
    q_end, _ = plan.reference(elapsed)
    error = np.max(np.abs(q_joints[plan.joints] - q_end))
    if error < REACHED:
        return Report(plan.plan_id, plan_status_t.SUCCEEDED)
    if elapsed > plan.duration + REACH_GRACE:
        return Report(plan.plan_id, plan_status_t.FAILED, f"{SHORT_OF_POSTURE} (error {error:.3f} rad)",
                      plan_status_t.REASON_SHORT_OF_POSTURE)
    return None


PUSH_HELD_BACK = "the push was held back"
"""What a push that met more than its force limit reports (the door did not give)."""


def _push_arm(model: ControlModel, command: JointTrajectoryCommand, plan: JointTrajectoryPlan) -> np.ndarray | None:
    """The pushing arm's joints of a push plan (robot-file indices), None
    for a plan that does not push; PlanRefused for a push the robot cannot make."""
    push = command.push
    if push is None:
        return None
    settings = model.settings.push
    if push.side not in model.robot.hands:
        raise PlanRefused(f"plan {command.plan_id}: a push with hand '{push.side}'; the robot's hands are "
                          f"{', '.join(model.robot.hands)}")
    if push.force > settings.max_force:
        raise PlanRefused(f"plan {command.plan_id}: a push of {push.force:g} N; the robot pushes with at most "
                          f"{settings.max_force:g} N")
    index = model.qp.joints.index
    arm = np.array([index[n] for n in model.robot.arm_joints(push.side) if n in index], dtype=int)
    if not np.isin(arm, plan.joints).any():
        raise PlanRefused(f"plan {command.plan_id}: a push with the {push.side} hand must move its arm")
    return arm


def inside_polygon(p: np.ndarray, points: np.ndarray, margin: float = 0.0) -> bool:
    """Whether 2D point p lies inside the convex hull of points (2 x N),
    at least ``margin`` from every edge."""
    hull = ConvexHull(points.T)
    # Hull facets: n . x + d <= 0 inside, with unit normals n.
    return bool(np.all(hull.equations[:, :2] @ p + hull.equations[:, 2] <= -margin))


def _yaw_only(R: RotationMatrix) -> RotationMatrix:
    return RotationMatrix.MakeZRotation(RollPitchYaw(R).yaw_angle())


@dataclass(frozen=True)
class ControlModel:
    """What the modes read and plan from: the controller's model of the robot
    (its state set for this tick), the robot's settings, and the joints the
    modes treat apart."""

    robot: RobotConfig
    qp: WholeBodyQp
    start_tolerance: float
    """How far [rad] a joint plan may start from the current posture."""
    X_FS: dict[str, RigidTransform]
    """Sole frame in the foot link's frame, per side."""
    leg_joints: np.ndarray
    """Robot-file indices of the joints between the base and the feet."""
    back_joints: frozenset[int]
    """Robot-file indices of the joints between the base and the torso."""

    @classmethod
    def of(cls, robot: RobotConfig, qp: WholeBodyQp, start_tolerance: float) -> ControlModel:
        def joints_to(link: str) -> list[int]:
            index = qp.joints.index
            return [index[n] for n in joints_between(qp.plant, robot.base_link, link) if n in index]

        X_FS = {side: qp.plant.GetFrameByName(f.sole_frame).GetFixedPoseInBodyFrame()
                for side, f in robot.feet.items()}
        legs = np.array(sorted({i for f in robot.feet.values() for i in joints_to(f.link)}), dtype=int)
        back = frozenset(joints_to(robot.torso_link or robot.base_link))
        return cls(robot, qp, start_tolerance, X_FS, legs, back)

    @property
    def settings(self) -> BalanceSettings:
        return self.robot.balance

    def soles(self) -> dict[str, RigidTransform]:
        """Where the soles are now (world)."""
        qp = self.qp
        return {side: qp.frame_pose(qp.feet[side]) @ self.X_FS[side] for side in qp.sides}


# --- what the modes share ---------------------------------------------------------
def _release(refs: BalanceReferences) -> np.ndarray:
    """Every joint back to the balance posture gains, no integral action;
    returns a fresh (zero) integral."""
    n = len(refs.q_posture)
    refs.posture_kp_scale = np.ones(n)
    refs.posture_bias = np.zeros(n)
    return np.zeros(n)


def _stiffen(refs: BalanceReferences, settings: BalanceSettings, joints: np.ndarray) -> np.ndarray:
    """A plan's joints held stiffer, the others at the balance posture gains;
    returns their fresh (zero) integral."""
    integral = _release(refs)
    refs.posture_kp_scale[joints] = max(1.0, settings.plan_posture_kp / settings.posture.kp)
    return integral


def _hold_still(refs: BalanceReferences, q_joints: np.ndarray) -> np.ndarray:
    """After a stop: every joint holds where it is, at the balance gains;
    returns a fresh (zero) integral."""
    integral = _release(refs)
    refs.q_posture = q_joints.copy()
    refs.v_posture[:] = 0.0
    refs.posture_weight[:] = 1.0
    return integral


def _integrate(settings: BalanceSettings, refs: BalanceReferences, integral: np.ndarray, joints: np.ndarray,
               q_ref: np.ndarray, q_joints: np.ndarray) -> None:
    """Integral action on a plan's joints (anti-windup by its limit)."""
    if settings.plan_posture_ki <= 0.0 or refs.posture_bias is None:
        return
    limit = settings.plan_posture_bias_limit / settings.plan_posture_ki
    i = np.minimum(np.maximum(integral[joints] + (q_ref - q_joints[joints]) * settings.control_period,
                              -limit), limit)
    integral[joints] = i
    refs.posture_bias[joints] = settings.plan_posture_ki * i


# --- the modes ------------------------------------------------------------------
class PlanAnswers:
    """What a mode of any controller answers about plans; these are an idle
    mode's answers (a mode that runs a plan says otherwise)."""

    @property
    def plan_id(self) -> int:
        """The plan this mode runs (-1: none)."""
        return -1

    def refusal(self, kind: PlanKind) -> Refusal | None:
        """Why a new plan of ``kind`` is refused now (None: it may start)."""
        return None

    def progress(self, t: float) -> float | None:
        """How far the running plan is, 0..1 (None: no plan to report on)."""
        return None


@dataclass
class Mode(PlanAnswers, abc.ABC):
    """What every mode answers; see the module's docstring."""

    refs: BalanceReferences
    """What the QP tracks: this mode's to set, handed on to the next."""

    def track(self, model: ControlModel, t: float, q_joints: np.ndarray) -> Transition | None:
        """Sets the references for this tick; a Transition when the mode ends."""
        return None

    @abc.abstractmethod
    def stop(self, model: ControlModel, t: float, q_joints: np.ndarray) -> Mode:
        """The mode after a stop command (the controller reports it)."""

    @abc.abstractmethod
    def fall(self, model: ControlModel) -> Fallen:
        """The mode once the robot has fallen (the controller reports it)."""

    def load_changed(self) -> None:
        """A gripper opened or closed: integral action learnt against the old
        load would now push (a hand letting go of a wheel would lunge), so it
        starts again from zero."""
        if self.refs.posture_bias is not None:
            self.refs.posture_bias[:] = 0.0


@dataclass
class Standing(Mode):
    """Balancing where the robot stands, no plan running. After a joint plan
    its joints hold where it ended, integral action and all (a frozen bias
    would push on; none would let a load move them)."""

    held: np.ndarray | None = None
    """The last joint plan's stiff joints, still integrating (None: none)."""
    integral: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @classmethod
    def start(cls, model: ControlModel, q_joints: np.ndarray) -> Standing:
        """Balance where the robot stands: its CoM stays put when it is well
        inside the support polygon, else it moves to the polygon's centre."""
        qp = model.qp
        stance = {side: True for side in qp.sides}
        com = qp.com()
        support = qp.support_points(stance)[:2]
        if not inside_polygon(com[:2], support, margin=0.02):
            com = np.array([*support.mean(axis=1), com[2]])
        n = len(q_joints)
        return cls(BalanceReferences(
            com=com, com_velocity=np.zeros(3), com_acceleration=np.zeros(3),
            R_pelvis=_yaw_only(qp.frame_pose(qp.base).rotation()),
            R_torso=_yaw_only(qp.frame_pose(qp.torso).rotation()),
            q_posture=q_joints.copy(), v_posture=np.zeros(n), posture_weight=np.ones(n),
            stance=stance,
        ))

    def track(self, model: ControlModel, t: float, q_joints: np.ndarray) -> Transition | None:
        if self.held is not None:
            _integrate(model.settings, self.refs, self.integral, self.held, self.refs.q_posture[self.held], q_joints)
        return None

    def stop(self, model: ControlModel, t: float, q_joints: np.ndarray) -> Standing:
        return dataclasses.replace(self, held=None, integral=_hold_still(self.refs, q_joints))

    def fall(self, model: ControlModel) -> Fallen:
        return Fallen(self.refs, self.held, self.integral)

    def load_changed(self) -> None:
        if self.refs.posture_bias is not None:
            self.integral[:] = 0.0
        super().load_changed()


@dataclass
class Fallen(Standing):
    """The robot is down (its base far below its standing height above the
    feet): it takes no plan until it is back up, then it stands."""

    def refusal(self, kind: PlanKind) -> Refusal | None:
        return Refusal(plan_status_t.REASON_FELL, "the robot has fallen; help it up or reset the sim")

    def recover(self) -> Standing:
        return Standing(self.refs, self.held, self.integral)


@dataclass
class TrackingPlan(Mode):
    """A joint-space plan: its joints follow the trajectory, held stiff with
    integral action. A plan that moves the legs carries the CoM and pelvis
    along the posture it plans (as in walking); one that leaves them out
    holds the base where it is, and the CoM follows the posture. A push
    (the command's HandPush) holds its arm compliant along the push instead:
    the hand follows the plan's hand path stiffly across it and softly
    along it, pushing with at most the push's force (PushTarget)."""

    plan: JointTrajectoryPlan
    start_time: float
    driven: np.ndarray
    """The plan's joints held stiff: all of them but the legs (and a pushing arm)."""
    integral: np.ndarray
    body: PlannedBody | None
    """Set when the plan moves the legs: the pelvis and CoM it implies."""
    push: PushTarget | None = None
    push_arm: np.ndarray | None = None
    """The pushing arm's joints (robot-file indices)."""
    q_base: np.ndarray | None = None
    """The base's positions at the start: the plan's hand path is where the plan puts the hand from there."""

    @classmethod
    def start(cls, model: ControlModel, previous: Mode, command: JointTrajectoryCommand, t: float,
              q_joints: np.ndarray) -> TrackingPlan:
        """The plan checked whole (PlanRefused says why not) and started from
        ``previous``'s references."""
        qp, settings = model.qp, model.settings
        check_no_servo_joints(command, qp.servo_joints)
        plan = check_joint_trajectory(command, qp.joints, q_joints, model.start_tolerance)
        body = None
        if np.isin(plan.joints, model.leg_joints).any():
            soles, side = model.soles(), qp.sides[0]
            body = PlannedBody(qp.plant, qp.joints, model.robot, side, soles[side])
            check_feet_stay(plan, body, soles, q_joints)
        push_arm = _push_arm(model, command, plan)
        refs = previous.refs
        if body is None:
            refs.pelvis_xy = qp.frame_pose(qp.base).translation()[:2].copy()
        driven = plan.joints[~np.isin(plan.joints, model.leg_joints)]
        guarded = command.push is not None and command.push.guard > 0.0
        if push_arm is not None and not guarded:  # a compliant push: the arm's joints let the hand give
            driven = driven[~np.isin(driven, push_arm)]
        integral = _stiffen(refs, settings, driven)
        if guarded and isinstance(previous, Standing) and previous.held is not None \
                and len(previous.integral) == len(integral):
            # A guarded move goes on from a hand holding a loaded mechanism (a door's handle pressed down
            # against its spring): the joints the last plan left holding it keep their integral action (a
            # fresh one let the handle spring up 15 degrees as the swing began: measured). Other plans start
            # afresh, as before (carried into every plan, one valve trial's wheel ended 6.6 degrees short of
            # what its hand turned: measured, the cause not isolated).
            kept = np.intersect1d(previous.held, driven)
            integral[kept] = previous.integral[kept]
            if refs.posture_bias is not None and settings.plan_posture_ki > 0.0:
                refs.posture_bias[kept] = settings.plan_posture_ki * integral[kept]
        # The weights hold for the whole plan (and after it, until the next).
        refs.posture_weight[:] = 1.0
        refs.posture_weight[driven] = settings.plan_posture_weight
        if body is not None:
            refs.posture_weight[model.leg_joints] = settings.walking_leg_posture_weight
        refs.torso_weight = 0.0 if model.back_joints & set(plan.joints.tolist()) else 1.0
        mode = cls(refs, plan, t, driven, integral, body)
        if push_arm is not None:
            if not guarded:
                refs.posture_weight[push_arm] = settings.push.arm_posture_weight
                refs.posture_kp_scale[push_arm] = settings.push.arm_posture_kp_scale
            frame = qp.plant.GetFrameByName(model.robot.hands[command.push.side].grasp_frame)
            mode.push_arm, mode.q_base = push_arm, qp.plant.GetPositions(qp.context)[:7].copy()
            q_ref, _ = mode._posture_at(0.0)
            X_des = qp.frame_pose_at(q_ref, frame, mode.q_base)
            # A compliant push may hold the hand's orientation to the plan's (a guarded one's arm is stiff anyway).
            mode.push = refs.push = PushTarget(frame, command.push.direction, command.push.force,
                                               X_des.translation(), guard=command.push.guard,
                                               R_des=X_des.rotation().matrix()
                                               if command.push.hold_orientation and not guarded else None)
        return mode

    def _posture_at(self, elapsed: float) -> tuple[np.ndarray, np.ndarray]:
        """The whole posture (robot-file order) with the plan's joints at ``elapsed``."""
        q_ref, v_ref = self.plan.reference(elapsed)
        q = self.refs.q_posture.copy()
        q[self.plan.joints] = q_ref
        return q, v_ref

    @property
    def plan_id(self) -> int:
        return self.plan.plan_id

    def refusal(self, kind: PlanKind) -> Refusal | None:
        return busy(self.plan_id)

    def progress(self, t: float) -> float | None:
        return self.plan.progress(t - self.start_time)

    def track(self, model: ControlModel, t: float, q_joints: np.ndarray) -> Transition | None:
        plan, refs = self.plan, self.refs
        elapsed = t - self.start_time
        q_ref, v_ref = plan.reference(elapsed)
        refs.q_posture[plan.joints] = q_ref
        refs.v_posture[plan.joints] = v_ref if elapsed < plan.duration else 0.0
        if self.body is not None:  # the legs move: follow the CoM and pelvis they carry
            X_WB, com = self.body.at(refs.q_posture)
            refs.com = com
            refs.R_pelvis = X_WB.rotation()
        _integrate(model.settings, refs, self.integral, self.driven, refs.q_posture[self.driven], q_joints)
        if self.push is not None:
            X_des = model.qp.frame_pose_at(refs.q_posture, self.push.frame, self.q_base)
            p_des = X_des.translation()
            if self.push.R_des is not None:
                self.push.R_des = X_des.rotation().matrix()
            period = model.settings.control_period
            self.push.v_des = (p_des - self.push.p_des) / period if elapsed < plan.duration else np.zeros(3)
            self.push.p_des = p_des
            ended = self._push_outcome(model, elapsed, q_joints)
        else:
            ended = joint_plan_outcome(plan, elapsed, q_joints)
        if ended is None:
            return None
        self._settle(model)
        return Transition(Standing(refs, self.driven, self.integral), ended)

    def _push_outcome(self, model: ControlModel, elapsed: float, q_joints: np.ndarray) -> Report | None:
        """A push ends when its time is up and its hand is within reach of
        the plan's end along the push (the other joints at theirs): held
        back longer than REACH_GRACE, it fails, saying by how much."""
        if self.push.guard > 0.0 and self.push.lag > self.push.guard:
            return Report(self.plan.plan_id, plan_status_t.FAILED,
                          f"{PUSH_HELD_BACK}: the hand is {100 * self.push.lag:.0f} cm behind its path, past the "
                          f"{100 * self.push.guard:.0f} cm its guarded move allows (stopped there)",
                          plan_status_t.REASON_SHORT_OF_POSTURE)
        if elapsed < self.plan.duration:
            return None
        others = ~np.isin(self.plan.joints, self.push_arm)
        q_end, _ = self.plan.reference(elapsed)
        error = float(np.max(np.abs(q_joints[self.plan.joints][others] - q_end[others]), initial=0.0))
        reach = model.settings.push.reached
        if self.push.lag < reach and error < REACHED:
            return Report(self.plan.plan_id, plan_status_t.SUCCEEDED)
        if elapsed > self.plan.duration + REACH_GRACE:
            return Report(self.plan.plan_id, plan_status_t.FAILED,
                          f"{PUSH_HELD_BACK}: the hand is {100 * self.push.lag:.0f} cm short of the push's end, "
                          f"pushing with {self.push.expected:.0f} N of its {self.push.force:.0f} N limit",
                          plan_status_t.REASON_SHORT_OF_POSTURE)
        return None

    def stop(self, model: ControlModel, t: float, q_joints: np.ndarray) -> Standing:
        integral = _hold_still(self.refs, q_joints)
        self._settle(model)
        return Standing(self.refs, None, integral)

    def fall(self, model: ControlModel) -> Fallen:
        self._settle(model)
        return Fallen(self.refs, self.driven, self.integral)

    def load_changed(self) -> None:
        if self.refs.posture_bias is not None:
            self.integral[:] = 0.0
        super().load_changed()

    def _settle(self, model: ControlModel) -> None:
        """After a joint plan the robot balances where the plan left it: the
        CoM task takes over from the held base at the CoM's place, after a
        plan that moved the back the torso stays where the plan put it, and
        after one that moved the legs the pelvis keeps its planned attitude."""
        refs, qp = self.refs, model.qp
        if self.push is not None:
            # The arm holds where the push left it, as stiff as a plan's joints (left soft, it drifted
            # and the next plan, made from where it was, started 0.06-0.12 rad away: measured).
            settings = model.settings
            refs.push = None
            refs.q_posture[self.push_arm] = model.qp.joint_positions()[self.push_arm]
            refs.v_posture[self.push_arm] = 0.0
            refs.posture_weight[self.push_arm] = settings.plan_posture_weight
            refs.posture_kp_scale[self.push_arm] = max(1.0, settings.plan_posture_kp / settings.posture.kp)
            self.driven = np.union1d(self.driven, self.push_arm)
        if refs.pelvis_xy is not None:
            refs.pelvis_xy = None
            refs.com = qp.com()
            refs.com_velocity[:] = 0.0
        if refs.torso_weight == 0.0:
            refs.R_torso = qp.frame_pose(qp.torso).rotation()
            refs.torso_weight = 1.0


@dataclass
class Walking(Mode):
    """A footstep plan: the CoM follows its ZMP plan, the swinging foot its
    trajectory; support and posture weights change between phases."""

    walk: WalkingPlan
    start_time: float
    phase: Phase | None = None
    """The phase the references were last set up for."""
    landed: int | None = None
    """The step whose foot came down last and is not yet checked."""

    @classmethod
    def start(cls, model: ControlModel, previous: Mode, command: FootstepCommand, t: float) -> Walking:
        """The steps checked whole (PlanRefused says why not), then planned
        from where the feet and the CoM are, from ``previous``'s references."""
        qp, settings = model.qp, model.settings
        steps = footsteps_from(command, qp.sides)
        soles = model.soles()
        check_steps(command.plan_id, steps, soles, settings.steps)
        walk = plan_walking(command.plan_id, steps, soles, model.X_FS, qp.com(), qp.com_velocity(), t,
                            settings.settle_duration, settings.zmp_height)
        _release(previous.refs)
        return cls(previous.refs, walk, t)

    @property
    def plan_id(self) -> int:
        return self.walk.plan_id

    def refusal(self, kind: PlanKind) -> Refusal | None:
        return busy(self.plan_id)

    def progress(self, t: float) -> float | None:
        return min(1.0, (t - self.start_time) / (self.walk.duration - self.start_time))

    def track(self, model: ControlModel, t: float, q_joints: np.ndarray) -> Transition | None:
        walk, refs = self.walk, self.refs
        phase = walk.phase_at(t)
        if phase is not self.phase and self.phase is not None and self.phase.step is not None:
            self.landed = self.phase.step
        if self.landed is not None and ((phase is not self.phase and phase.swing is not None)
                                        or t >= walk.duration):
            # Before the next foot lifts (or the plan ends), the last one
            # down must be where it was planned.
            off = self._landed_off(model, self.landed, t, q_joints)
            self.landed = None
            if off is not None:
                return off
        if phase is not self.phase:  # support and weights change only between phases
            if phase.swing is not None and self.phase is not None and self.phase.toe_off == phase.swing:
                restart_swing(walk, phase, model.soles()[phase.swing])  # off its toes, heel up
            self.phase = phase
            refs.stance = {side: side != phase.swing for side in model.qp.sides}
            refs.toe_off = phase.toe_off
            refs.posture_weight[:] = 1.0
            refs.posture_weight[model.leg_joints] = model.settings.walking_leg_posture_weight
        refs.swing = {} if phase.swing is None else {phase.swing: walk.swing_target(phase, t)}
        refs.toe_pitch = walk.toe_pitch_at(phase, t)
        x, xd, xdd = walk.body_references(t)
        refs.com, refs.com_velocity, refs.com_acceleration = x[:3], xd[:3], xdd[:3]
        # The torso upright over a pelvis that rolls a hip down (Phase.pelvic_drop).
        refs.R_torso = RotationMatrix.MakeZRotation(x[3]) @ RotationMatrix.MakeYRotation(walk.lean_at(t))
        refs.R_pelvis = refs.R_torso @ RotationMatrix.MakeXRotation(walk.pelvis_roll_at(t))
        if t < walk.duration:
            return None
        refs.swing = {}
        refs.toe_off = None
        refs.com_velocity[:] = 0.0
        refs.com_acceleration[:] = 0.0
        refs.q_posture = q_joints.copy()
        refs.posture_weight[:] = 1.0
        return Transition(Standing(refs), self._ended())

    def _ended(self) -> Report | None:
        return Report(self.plan_id, plan_status_t.SUCCEEDED)

    def _landed_off(self, model: ControlModel, index: int, t: float, q_joints: np.ndarray) -> Transition | None:
        """After a touchdown and its weight transfer: a foot off its planned
        foothold (caught on an edge, or on a surface not where it was fitted)
        stops the plan; the robot balances on its feet where they are."""
        step = self.walk.steps[index]
        X = model.soles()[step.side]
        miss = float(np.linalg.norm(X.translation() - step.X_WS.translation()))
        tilt = float(np.arccos(np.clip(X.rotation().col(2) @ step.X_WS.rotation().col(2), -1.0, 1.0)))
        tolerance = model.settings.landing_tolerance
        if miss <= tolerance and tilt <= 2.0 * tolerance:
            return None
        what = (f"{miss:.3f} m from its planned foothold" if miss > tolerance
                else f"tilted {np.degrees(tilt):.0f} deg from its planned foothold")
        reason = (f"step {index} ({step.side} foot) landed {what} (tolerance {tolerance:g} m, "
                  f"{np.degrees(2.0 * tolerance):.1f} deg): the surface is not where it was fitted or the foot "
                  "caught an edge; refit the surfaces and plan a recovery step")
        standing = self.stop(model, t, q_joints)
        return Transition(standing, Report(self.plan_id, plan_status_t.FAILED, reason,
                                           plan_status_t.REASON_FOOT_OFF_SURFACE))

    def stop(self, model: ControlModel, t: float, q_joints: np.ndarray) -> Mode:
        """A swinging foot goes straight down (Landing); with both feet down
        the robot balances between them."""
        refs, qp = self.refs, model.qp
        _hold_still(refs, q_joints)
        refs.toe_off = None
        down = plan_put_down(self.walk, t, model.soles(), qp.com(), qp.com_velocity(),
                             model.settings.settle_duration)
        if down is not None:
            return Landing(refs, down, self.start_time)
        refs.stance = {side: True for side in qp.sides}
        refs.swing = {}
        support = qp.support_points(refs.stance)
        refs.com = np.array([*support[:2].mean(axis=1), qp.com()[2]])
        refs.com_velocity[:] = 0.0
        refs.com_acceleration[:] = 0.0
        return Standing(refs)

    def fall(self, model: ControlModel) -> Fallen:
        return Fallen(self.refs)


@dataclass
class Landing(Walking):
    """After a stop in mid-swing: the swinging foot goes straight down, then
    the robot settles between its feet. Part of the stopped plan (its
    plan_id), whose end is no success; a footstep plan may take over, a
    joint plan waits for both feet to be down."""

    def refusal(self, kind: PlanKind) -> Refusal | None:
        if kind is PlanKind.FOOTSTEPS:
            return None
        return Refusal(plan_status_t.REASON_BUSY,
                       f"the robot is putting a foot down after stopping plan {self.plan_id}; "
                       "wait for it to finish")

    def progress(self, t: float) -> float | None:
        return None

    def _ended(self) -> Report | None:
        return None


def busy(plan_id: int) -> Refusal:
    """Why no new plan starts while plan ``plan_id`` runs (every controller's words)."""
    return Refusal(plan_status_t.REASON_BUSY,
                   f"the robot is executing plan {plan_id}; stop it or wait for it to finish")
