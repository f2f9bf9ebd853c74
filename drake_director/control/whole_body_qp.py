"""The whole-body inverse-dynamics QP, one solve per control tick.

Decision variables x = [vdot; beta]: generalized accelerations and the
non-negative weights of friction-pyramid edges at the stance feet's sole
points (contact force f_i = W beta_i, so friction limits hold by
construction; a foot in the air has no force variables, so each set of
stance feet has its own problem shape and solver).
Joint torques are not variables: they follow from the actuated rows of the
dynamics, tau = (M vdot + h - J_c' W beta)[actuated], so torque limits are
linear inequalities on x, and the unactuated floating-base rows are the
equality constraints. Stance feet do not accelerate (6 equalities each;
a foot rolling onto its toes, BalanceReferences.toe_off, keeps its toe
edge pinned and may pitch about it: 5);
CoM, pelvis and torso orientation, swing feet and posture are weighted
least-squares tasks; a small regularization keeps the problem strictly convex.

The controller's model is its own MultibodyPlant of the robot alone, parsed
from the robot file, so it never reads the simulator's internals.
"""

from __future__ import annotations

import collections
import math

import time
from dataclasses import dataclass, field

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable, JointActuatorIndex

from drake_director.control.qp_solvers import QpData, QpSolveError, make_qp_solver
from drake_director.robot.joint_map import make_joint_map
from drake_director.robot.plant import add_robot
from drake_director.config.robot_config import RobotConfig

TIMINGS_KEPT = 100_000
"""The last this many ticks' and solves' wall times are kept (over three
minutes at 500 Hz): all a benchmark reads, and bounded in a sim that runs
for days."""

_kV = JacobianWrtVariable.kV

TOE_PITCH_WEIGHT = 0.05
"""Share of the swing-foot orientation weight with which a foot on its toes
(BalanceReferences.toe_off) follows its planned heel lift (toe_pitch): the
foot is otherwise free about its toe edge, and left free it spins under
the leg (measured: 68 degrees within 0.6 s); held flat, the heel stays
down against the ankle's limit."""
TOE_DEPTH = 0.01
"""Sole points within this [m] of the sole's front (foot x) are its toe edge."""

FLAT, TOE = 1, 2
"""A stance foot's contact in a layout's key (0: in the air)."""


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


@dataclass
class FootTarget:
    """Desired pose, spatial velocity and acceleration of a swing foot (plain
    arrays: they are made and read every tick)."""

    R_WF: np.ndarray
    p_WF: np.ndarray
    V_WF: np.ndarray = field(default_factory=lambda: np.zeros(6))
    A_WF: np.ndarray = field(default_factory=lambda: np.zeros(6))


@dataclass
class PushTarget:
    """A hand pushing along a direction with a force limit
    (BalanceReferences.push): its grasp frame's origin follows ``p_des``
    stiffly across ``direction`` and softly along it; the push's resistance
    is expected to grow with how far the hand lags behind ``p_des`` along
    it, up to ``force`` (PushSettings.lag_at_limit), and the QP balances
    against that expected force (it enters the dynamics as a known
    external force on the hand), so a door's resistance does not tip the
    robot and the arm pushes with no more than ``force``."""

    frame: object
    """The hand's grasp frame in the controller's model."""
    direction: np.ndarray
    force: float
    p_des: np.ndarray
    v_des: np.ndarray = field(default_factory=lambda: np.zeros(3))
    expected: float = 0.0
    """The force [N] the last solve expected back (set by the QP)."""
    lag: float = 0.0
    """How far [m] the hand was behind p_des along the push at the last solve."""
    guard: float = 0.0
    """m; > 0: a guarded move (HandPush.guard): the arm stiff on its plan, the plan stopped past this lag."""
    R_des: np.ndarray | None = None
    """The plan's hand orientation now (3x3, world), held (PushSettings.orientation) for a push that
    asks (HandPush.hold_orientation); None: free."""


@dataclass
class BalanceReferences:
    """What the QP tracks this tick; joints in robot-file order."""

    com: np.ndarray
    com_velocity: np.ndarray
    com_acceleration: np.ndarray
    R_pelvis: RotationMatrix
    R_torso: RotationMatrix
    q_posture: np.ndarray
    v_posture: np.ndarray
    posture_weight: np.ndarray
    stance: dict[str, bool]
    posture_kp_scale: np.ndarray | None = None
    """Per joint, multiplies the posture kp (and its square root the kd): the
    joints a plan moves are held stiffer (None: 1 for all)."""
    posture_bias: np.ndarray | None = None
    """Per joint, an acceleration added to the posture task: the plan's
    integral action against loads the QP does not model (None: 0)."""
    swing: dict[str, FootTarget] = field(default_factory=dict)
    toe_off: str | None = None
    """A stance foot standing on its toe edge (its heel rising as the body
    moves ahead of it, the trailing foot stepping down off a ledge): its
    contact forces at its toe points only, those pinned, its pitch led
    softly (TOE_PITCH_WEIGHT) to toe_pitch, so an ankle at its limit lifts
    the heel instead of holding the body back."""
    toe_pitch: float = 0.0
    """How far [rad] the toe_off foot's heel is to be lifted now, about its toe edge."""
    torso_weight: float = 1.0
    """Scales the torso orientation task (0 while a plan moves the back)."""
    pelvis_xy: np.ndarray | None = None
    """Hold the base here (world x, y) while a joint plan that leaves the legs
    out runs: such plans are made with the base fixed, so the CoM then
    follows the planned posture (which the planner kept over the feet)
    instead of the CoM task. (A plan that moves the legs sets the CoM task's
    target from its posture instead.)"""
    push: PushTarget | None = None
    """A hand pushing (a push plan runs)."""


@dataclass
class QpResult:
    torque: np.ndarray
    """Actuator order of the robot's model instance."""
    vdot: np.ndarray
    stance_beta: np.ndarray
    """The solved friction-pyramid weights: the stance feet's only."""
    beta_index: np.ndarray
    """Where they sit among every sole point's weights."""
    qp: "WholeBodyQp"

    @property
    def beta(self) -> np.ndarray:
        """Friction-pyramid weights, 4 per sole point, feet in the QP's order
        (zero for a foot in the air; made when asked for)."""
        beta = np.zeros(self.qp.n_beta)
        beta[self.beta_index] = self.stance_beta
        return beta

    @property
    def contact_forces(self) -> dict[str, np.ndarray]:
        """Per foot, 3 x points world-frame forces (computed when asked for:
        the controller itself needs only the torques)."""
        forces, offset, beta = {}, 0, self.beta
        for side in self.qp.sides:
            k = self.qp.sole_points[side].shape[1]
            forces[side] = self.qp.foot_pyramids[side] @ beta[offset:offset + 4 * k].reshape(k, 4).T
            offset += 4 * k
        return forces


def _rotation_error(R_desired: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Axis times angle of R_desired R', both 3x3 arrays (the SO(3) log)."""
    E = R_desired @ R.T
    # Scalars in plain Python: numpy's per-call overhead dominates at 3x3.
    (e00, e01, e02), (e10, e11, e12), (e20, e21, e22) = E.tolist()
    wx, wy, wz = e21 - e12, e02 - e20, e10 - e01
    cos = min(1.0, max(-1.0, 0.5 * (e00 + e11 + e22 - 1.0)))
    angle = math.acos(cos)
    sin = math.sin(angle)
    if sin > 1e-6:
        k = 0.5 * angle / sin
        return np.array([wx * k, wy * k, wz * k])
    if cos > 0.0:
        return np.array([0.5 * wx, 0.5 * wy, 0.5 * wz])  # small angle
    # Near pi: the axis is the column of E + I with the largest norm.
    B = E + np.eye(3)
    axis = B[:, int(np.argmax(np.linalg.norm(B, axis=0)))]
    return np.pi * axis / np.linalg.norm(axis)


@dataclass
class _Layout:
    """The QP's shape for one set of stance feet: only their contact forces
    are variables and only they have no-slip rows, so a single-support
    problem is smaller (and not padded with forces pinned to zero)."""

    stance: list[int]
    """Indices into the QP's sides."""
    toe: list[bool]
    """Per stance foot: on its toe edge (TOE) rather than flat."""
    points: list[np.ndarray]
    """Per stance foot: the indices of its sole points in contact."""
    beta_index: np.ndarray
    """Where this layout's pyramid weights sit in the full beta."""
    solver: object
    A: np.ndarray
    b: np.ndarray
    C: np.ndarray
    H: np.ndarray
    H_diag: np.ndarray
    g: np.ndarray
    lb: np.ndarray
    ub: np.ndarray
    Jp: np.ndarray
    JcW: np.ndarray
    pyramid_blocks: np.ndarray


class WholeBodyQp:
    def __init__(self, robot: RobotConfig, solver: str = "proxqp", equality_first: bool = True):
        self.robot = robot
        self.settings = robot.balance
        plant = MultibodyPlant(0.0)
        instance = add_robot(plant, robot)
        # The grippers run on their own servos: the controller's model has
        # their fingers welded open, which keeps the QP smaller.
        self.servo_joints = {j for hand in robot.hands.values() for j in hand.gripper_joints}
        actuators = [plant.get_joint_actuator(JointActuatorIndex(a)) for a in range(plant.num_actuators())]
        for actuator in actuators:
            if actuator.joint().name() in self.servo_joints:
                plant.RemoveJointActuator(actuator)
        for name in sorted(self.servo_joints):
            joint = plant.GetJointByName(name, instance)
            parent, child = joint.frame_on_parent(), joint.frame_on_child()
            plant.RemoveJoint(joint)
            plant.WeldFrames(parent, child, RigidTransform())
        plant.Finalize()
        self.plant = plant
        self.context = plant.CreateDefaultContext()
        self.joints = make_joint_map(plant, instance, robot, exclude=self.servo_joints)
        if not self.joints.floating_base:
            raise robot.error("floating_base", "the balance controller needs a floating-base robot")
        self.nv = plant.num_velocities()
        self.mass = plant.CalcTotalMass(self.context)
        self.world = plant.world_frame()
        self.base = plant.GetBodyByName(robot.base_link).body_frame()
        torso = robot.torso_link or robot.base_link
        self.torso = plant.GetBodyByName(torso).body_frame()
        self.feet = {side: plant.GetBodyByName(f.link).body_frame() for side, f in robot.feet.items()}
        self.sole_points = {side: np.array(f.sole_points, dtype=float).T for side, f in robot.feet.items()}
        self.sides = list(self.feet)
        self.toe_points = {side: np.flatnonzero(p[0] >= p[0].max() - TOE_DEPTH) for side, p in self.sole_points.items()}
        """Per foot, the sole points of its toe edge (the front ones)."""
        self._toe_R: dict[str, np.ndarray] = {}
        """A foot on its toes: its attitude when it rose onto them (held softly)."""
        self.n_points = sum(p.shape[1] for p in self.sole_points.values())
        self.n_beta = 4 * self.n_points
        """Pyramid weights of every sole point (QpResult.beta's length)."""
        actuators = [plant.get_joint_actuator(a) for a in plant.GetJointActuatorIndices(instance)]
        self.actuated_rows = np.array([a.joint().velocity_start() for a in actuators])
        self.effort_limit = np.array([a.effort_limit() for a in actuators])
        self.damping = np.zeros(self.nv)
        for j in plant.GetJointIndices(instance):
            joint = plant.get_joint(j)
            if joint.num_velocities():
                self.damping[joint.velocity_start():joint.velocity_start() + joint.num_velocities()] = (
                    joint.default_damping_vector())
        # Joint rows of vdot, robot-file order.
        self.joint_rows = self.joints.v_index
        mu = self.settings.mu
        edges = np.array([[mu, 0, 1], [-mu, 0, 1], [0, mu, 1], [0, -mu, 1]], dtype=float).T
        self.pyramid = edges / np.linalg.norm(edges, axis=0)  # 3 x 4, in a sole's frame, its normal +z
        self.foot_pyramids = {side: self.pyramid.copy() for side in self.sides}
        """Each foot's pyramid in world, turned with the sole at its last stance tick."""
        self.n_in = len(actuators)
        self._zero3 = np.zeros(3)
        self._spare_context = None
        self._solver_name = solver
        self._equality_first = equality_first
        self._layouts: dict[tuple[int, ...], _Layout] = {}
        self.period = self.settings.control_period
        self.limit_lookahead = 0.05
        self.limit_margin = 0.15
        self.solve_ms: collections.deque[float] = collections.deque(maxlen=TIMINGS_KEPT)
        """Wall time of each solver call (not the assembly), for benchmarks."""
        self.retries = 0
        """Ticks solved again with the dynamics and the contacts alone (see solve)."""
        self._gravity = plant.gravity_field().gravity_vector()
        self._check_model_layout()
        # Everything per tick is laid out in velocity order: numpy's cost at
        # this size is per call, so one slice beats a gather. The actuated
        # rows and the joint rows are both the non-base rows, permuted.
        nv = self.nv
        joint_v = np.arange(6, nv)
        if not (np.array_equal(np.sort(self.actuated_rows), joint_v)
                and np.array_equal(np.sort(self.joint_rows), joint_v)):
            raise robot.error("joints", "the balance controller needs every non-gripper joint actuated")
        self._tau_order = self.actuated_rows - 6
        """Actuator order from the velocity-ordered joint rows."""
        self._effort_v = np.empty(nv - 6)
        self._effort_v[self._tau_order] = self.effort_limit
        margin = 0.01
        self._q_lower_v = np.empty(nv - 6)
        self._q_upper_v = np.empty(nv - 6)
        self._q_lower_v[self.joint_rows - 6] = self.joints.lower + margin
        self._q_upper_v[self.joint_rows - 6] = self.joints.upper - margin
        if not np.array_equal(self.joints.q_index, self.joint_rows + 1):
            raise robot.error("joints", "the balance controller needs one position per joint")
        # The Jacobians with a bias term, stacked so that J'v (from their
        # change over a tick) and J v take one product each: 6 rows per foot,
        # then the CoM's 3 and the torso's angular 3. (The pelvis is the
        # floating base, whose Jacobians are constant selections of v.)
        nf = 6 * len(self.sides)
        self._rows_com = slice(nf, nf + 3)
        self._rows_torso = slice(nf + 3, nf + 6)
        self._J = np.zeros((nf + 6, nv))
        self._J_prev: np.ndarray | None = None
        self._task_b = np.zeros(nf + 6)
        self._task_w = np.zeros(nf + 6)
        # Standing on both feet comes first (an unknown solver fails here).
        self._layout = self._layout_for({side: True for side in self.sides})

    @property
    def solver(self):
        """The solver of the last tick's stance (each stance has its own,
        warm-started from its own last solution)."""
        return self._layout.solver

    @property
    def solvers(self) -> list:
        """Every stance's solver so far."""
        return [layout.solver for layout in self._layouts.values()]

    def _layout_for(self, stance: dict[str, bool], toe_off: str | None = None) -> _Layout:
        key = tuple(0 if not stance.get(side) else TOE if side == toe_off else FLAT for side in self.sides)
        layout = self._layouts.get(key)
        if layout is None:
            nv = self.nv
            feet = [k for k, on in enumerate(key) if on]
            toe = [key[k] == TOE for k in feet]
            used = [self.toe_points[self.sides[k]] if on_toe else np.arange(self.sole_points[self.sides[k]].shape[1])
                    for k, on_toe in zip(feet, toe)]
            points = [len(u) for u in used]
            offsets = np.cumsum([0] + [4 * self.sole_points[side].shape[1] for side in self.sides])
            beta_index = np.concatenate([offsets[k] + (4 * u[:, None] + np.arange(4)).ravel()
                                         for k, u in zip(feet, used)] + [np.zeros(0, dtype=int)])
            n_beta = 4 * sum(points)
            n, n_eq = nv + n_beta, 6 + sum(5 if on_toe else 6 for on_toe in toe)
            H = np.zeros((n, n))
            H_diag = H.reshape(-1)[:: n + 1]  # a writable view
            H_diag[nv:] = self.settings.regularization
            layout = self._layouts[key] = _Layout(
                stance=feet, toe=toe, points=used, beta_index=beta_index,
                solver=make_qp_solver(self._solver_name, n, n_eq, self.n_in, n_coupled=nv,
                                      equality_first=self._equality_first),
                A=np.zeros((n_eq, n)), b=np.zeros(n_eq), C=np.zeros((self.n_in, n)), H=H, H_diag=H_diag,
                g=np.zeros(n), lb=np.concatenate([np.full(nv, -np.inf), np.zeros(n_beta)]),
                ub=np.full(n, np.inf), Jp=np.zeros((3 * sum(points), nv)), JcW=np.zeros((nv, n_beta)),
                pyramid_blocks=np.kron(np.eye(sum(points)), self.pyramid))
        return layout

    def _check_model_layout(self) -> None:
        """The QP reads the base's position and velocity straight from q and v
        (Drake's quaternion floating joint: q = [quaternion; p_WB], v =
        [w_WB; v_WB], both in world) and gravity's generalized force from
        the mass matrix: check both hold for this model."""
        plant, ctx = self.plant, self.context
        body = plant.GetBodyByName(self.robot.base_link)
        ok = body.is_floating_base_body() and body.floating_positions_start() == 0 and (
            body.floating_velocities_start_in_v() == 0)
        if ok:  # at a tilted, turned base, so that a body-frame layout would show
            q = plant.GetPositions(ctx)
            q_tilted = q.copy()
            q_tilted[:4] = np.array([0.9, 0.2, -0.3, 0.25]) / np.linalg.norm([0.9, 0.2, -0.3, 0.25])
            q_tilted[7:] += 0.3
            plant.SetPositions(ctx, q_tilted)
            J = plant.CalcJacobianSpatialVelocity(ctx, _kV, self.base, self._zero3, self.world, self.world)
            tau_g = plant.CalcGravityGeneralizedForces(ctx)
            M = plant.CalcMassMatrix(ctx)
            plant.SetPositions(ctx, q)
            ok = (np.allclose(J[:, :6], np.eye(6)) and np.allclose(J[:, 6:], 0.0)
                  and np.allclose(M[:, 3:6] @ self._gravity, tau_g, rtol=1e-9, atol=1e-6))
        if not ok:
            raise self.robot.error("base_link", "the balance controller needs the base on a quaternion "
                                   "floating joint first in q and v")

    # --- state -----------------------------------------------------------------
    def set_state(self, q: np.ndarray, v: np.ndarray) -> None:
        """q, v of the controller's model (base first, model joint order)."""
        self.plant.SetPositionsAndVelocities(self.context, np.concatenate([q, v]))

    def com(self) -> np.ndarray:
        return self.plant.CalcCenterOfMassPositionInWorld(self.context)

    def com_velocity(self) -> np.ndarray:
        return self.plant.CalcCenterOfMassTranslationalVelocityInWorld(self.context)

    def frame_pose(self, frame) -> RigidTransform:
        return frame.CalcPoseInWorld(self.context)

    def support_points(self, stance: dict[str, bool]) -> np.ndarray:
        """World positions (3 x N) of the sole points of the stance feet."""
        pts = [self.frame_pose(self.feet[s]) @ self.sole_points[s] for s in self.sides if stance.get(s)]
        return np.hstack(pts) if pts else np.zeros((3, 0))

    # --- the QP ----------------------------------------------------------------
    def _pin_toes(self, k: int, used: np.ndarray, pitch: float, J, V, bias, A, b, row: int, target,
                  weight) -> int:
        """A foot on its toes: the middle of its toe edge does not accelerate,
        nor does the foot turn about its own x (roll) and z (yaw); its pitch
        is led softly to ``pitch`` from the attitude it rose from. Returns
        the next row."""
        side = self.sides[k]
        rows = slice(6 * k, 6 * k + 6)
        X = self.frame_pose(self.feet[side])
        R = X.rotation().matrix()
        r = R @ self.sole_points[side][:, used].mean(axis=1)  # foot origin to toe edge, world
        J_ang, J_tr = J[rows][:3], J[rows][3:]
        w = V[rows][:3]
        S = _skew(r)
        J_toe = J_tr - S @ J_ang
        v_toe = V[rows][3:] + np.cross(w, r)
        a_bias = bias[rows][3:] - S @ bias[rows][:3] + np.cross(w, np.cross(w, r))
        A[row:row + 3, :self.nv] = J_toe
        b[row:row + 3] = -self.settings.foot_damping * v_toe - a_bias
        axes = R[:, [0, 2]].T  # d/dt (R' w) = R' wdot: the roll and yaw rates' rows
        A[row + 3:row + 5, :self.nv] = axes @ J_ang
        b[row + 3:row + 5] = axes @ (-self.settings.foot_damping * w - bias[rows][:3])
        gains = self.settings.swing_foot
        R_flat = self._toe_R.get(side, R)
        c, s_ = math.cos(pitch), math.sin(pitch)
        R_goal = R_flat @ np.array([[c, 0.0, s_], [0.0, 1.0, 0.0], [-s_, 0.0, c]])  # heel up about the foot's y
        target[rows.start:rows.start + 3] = (gains.kp * _rotation_error(R_goal, R) - gains.kd * w
                                             - bias[rows][:3])
        weight[rows.start:rows.start + 3] = gains.weight * TOE_PITCH_WEIGHT
        return row + 5

    def _push_rows(self, push: PushTarget, v: np.ndarray, h: np.ndarray):
        """The pushing hand's task rows (its Jacobian, the task's weight
        matrix and target acceleration; None for a guarded move); adds the force expected back to the
        bias ``h`` in place (a known external force on the hand: the torques
        then push with it and the feet hold against it)."""
        s = self.settings.push
        Jh = self.plant.CalcJacobianTranslationalVelocity(self.context, _kV, push.frame, self._zero3,
                                                          self.world, self.world)
        d = push.direction
        e = push.p_des - push.frame.CalcPoseInWorld(self.context).translation()
        e_rate = push.v_des - Jh @ v
        push.lag = float(e @ d)
        push.expected = min(push.force, max(0.0, push.force * push.lag / s.lag_at_limit))
        h += push.expected * (Jh.T @ d)  # the environment pushes back on the hand with -expected * d
        if push.guard > 0.0:
            # A guarded move's arm is stiff on its plan, its joints' integral action and all: hand rows
            # beside them, blind to that action, would share the load with it and let the arm give (a
            # held plug dropped 10 mm as its insertion began: measured).
            return None
        along = np.outer(d, d)
        across = np.eye(3) - along
        # Along the push the hand is led by a spring that fades out as the
        # expected force reaches its limit: held back, the hand pushes with
        # the limit alone (measured: a spring that kept pulling added 20%).
        lead = push.lag * max(0.0, 1.0 - push.lag / s.lag_at_limit) if push.lag > 0.0 else push.lag
        a = (across @ (s.across.kp * e + s.across.kd * e_rate)
             + d * (s.along.kp * lead + s.along.kd * float(e_rate @ d)))
        W = s.across.weight * across + s.along.weight * along
        if push.R_des is None:
            return Jh, W, a
        Jr = self.plant.CalcJacobianSpatialVelocity(self.context, _kV, push.frame, self._zero3, self.world,
                                                    self.world)[:3]
        g = s.orientation
        R = push.frame.CalcPoseInWorld(self.context).rotation().matrix()
        a_rot = g.kp * _rotation_error(push.R_des, R) - g.kd * (Jr @ v)
        return np.vstack([Jh, Jr]), np.block([[W, np.zeros((3, 3))], [np.zeros((3, 3)), g.weight * np.eye(3)]]), \
            np.concatenate([a, a_rot])

    def joint_positions(self) -> np.ndarray:
        """The joints' positions of this tick's state, robot-file order."""
        return self.plant.GetPositions(self.context)[self.joint_rows + 1]

    def frame_pose_at(self, q_joints: np.ndarray, frame, q_base: np.ndarray | None = None) -> RigidTransform:
        """Where ``frame`` is with the joints at ``q_joints`` (robot-file
        order) and the base where it is now (or at ``q_base``, the base's 7
        positions): a plan's hand pose, on a spare context so the state of
        this tick is untouched."""
        if self._spare_context is None:
            self._spare_context = self.plant.CreateDefaultContext()
        q = self.plant.GetPositions(self.context).copy()
        if q_base is not None:
            q[:7] = q_base
        q[self.joint_rows + 1] = q_joints
        self.plant.SetPositions(self._spare_context, q)
        return frame.CalcPoseInWorld(self._spare_context)

    def solve(self, refs: BalanceReferences) -> QpResult:
        plant, ctx, nv = self.plant, self.context, self.nv
        s = self.settings
        x_now = plant.GetPositionsAndVelocities(ctx)
        q, v = x_now[: nv + 1], x_now[nv + 1:]
        M = plant.CalcMassMatrix(ctx)
        # Gravity's generalized force is J_com' m g, and J_com = M[3:6] / m
        # (below): M's base-translation columns give it without another call.
        h = plant.CalcBiasTerm(ctx) - M[:, 3:6] @ self._gravity + self.damping * v
        push_rows = self._push_rows(refs.push, v, h) if refs.push is not None else None

        # The stacked Jacobians, their J'v (from the change since the last
        # tick: as accurate as Drake's bias terms at this rate, at a fraction
        # of the cost) and velocities J v.
        L = self._layout = self._layout_for(refs.stance, refs.toe_off)
        J, Jp = self._J, L.Jp
        for k, side in enumerate(self.sides):
            J[6 * k:6 * k + 6] = plant.CalcJacobianSpatialVelocity(ctx, _kV, self.feet[side], self._zero3,
                                                                   self.world, self.world)
        for side in [side for side in self._toe_R if side != refs.toe_off or not refs.stance.get(side)]:
            del self._toe_R[side]  # down flat (or lifted): the next rise onto the toes starts afresh
        p0 = 0
        blocks = L.pyramid_blocks
        for k, on_toe, used in zip(L.stance, L.toe, L.points):
            side = self.sides[k]
            pts = self.sole_points[side][:, used]
            p1 = p0 + 3 * pts.shape[1]
            Jp[p0:p1] = plant.CalcJacobianTranslationalVelocity(ctx, _kV, self.feet[side], pts,
                                                                self.world, self.world)
            # The friction pyramid about the sole's normal: a foot on a tilted
            # block pushes along that block's normal, not the world's z (a
            # foot on its toes pushes along the normal it stood flat on).
            R_WF = self.frame_pose(self.feet[side]).rotation().matrix()
            if on_toe:
                self._toe_R.setdefault(side, R_WF)
                pyramid = self.foot_pyramids[side]
            else:
                pyramid = self.foot_pyramids[side] = R_WF @ self.pyramid
            for i in range(p0 // 3, p1 // 3):
                blocks[3 * i:3 * i + 3, 4 * i:4 * i + 4] = pyramid
            p0 = p1
        # For a floating base the base-translation rows of M v are the total
        # linear momentum, so J_com = M[3:6] / m.
        np.multiply(M[3:6], 1.0 / self.mass, out=J[self._rows_com])
        J[self._rows_torso] = plant.CalcJacobianAngularVelocity(ctx, _kV, self.torso, self.world, self.world)
        if self._J_prev is None:
            self._J_prev = J.copy()
        bias = (J - self._J_prev) @ v / self.period
        self._J_prev, self._J = J, self._J_prev  # this tick's J is the next one's previous
        V = J @ v
        # Each stance point's force is pyramid @ beta_i: its generalized force is Jp_i' pyramid beta_i.
        JcW = np.matmul(Jp.T, L.pyramid_blocks, out=L.JcW)

        # Least-squares tasks on the stacked rows: || J vdot - target ||^2 weighted.
        target, weight = self._task_b, self._task_w
        weight[:] = 0.0
        A, b = L.A, L.b
        row = 6
        for k, on_toe, used in zip(L.stance, L.toe, L.points):  # stance feet do not accelerate
            rows = slice(6 * k, 6 * k + 6)
            if not on_toe:
                A[row:row + 6, :nv] = J[rows]
                b[row:row + 6] = -s.foot_damping * V[rows] - bias[rows]
                row += 6
                continue
            row = self._pin_toes(k, used, refs.toe_pitch, J, V, bias, A, b, row, target, weight)
        for k, side in enumerate(self.sides):
            goal = refs.swing.get(side)
            if goal is not None and k not in L.stance:
                rows = slice(6 * k, 6 * k + 6)
                X = self.frame_pose(self.feet[side])
                err = np.concatenate([_rotation_error(goal.R_WF, X.rotation().matrix()),
                                      goal.p_WF - X.translation()])
                gains = s.swing_foot
                target[rows] = goal.A_WF + gains.kp * err + gains.kd * (goal.V_WF - V[rows]) - bias[rows]
                weight[rows] = gains.weight

        # Floating-base (unactuated) rows of the dynamics.
        A[:6, :nv] = M[:6]
        np.negative(JcW[:6], out=A[:6, nv:])
        np.negative(h[:6], out=b[:6])

        # Torque limits on the actuated rows (velocity order).
        C = L.C
        M_act, JcW_act, h_act = M[6:], JcW[6:], h[6:]
        C[:, :nv] = M_act
        np.negative(JcW_act, out=C[:, nv:])
        lower = -self._effort_v - h_act
        upper = self._effort_v - h_act

        rc = self._rows_com
        c = plant.CalcCenterOfMassPositionInWorld(ctx)
        a_com = (refs.com_acceleration + s.com.kp * (refs.com - c)
                 + s.com.kd * (refs.com_velocity - V[rc]))
        target[rc] = a_com - bias[rc]
        weight[rc] = s.com.weight
        if refs.pelvis_xy is not None:
            weight[rc.start:rc.start + 2] = 0.0  # the base holds x, y instead
        rt = self._rows_torso
        if refs.torso_weight > 0.0:
            g_t = s.torso_orientation
            R = self.frame_pose(self.torso).rotation().matrix()
            target[rt] = g_t.kp * _rotation_error(refs.R_torso.matrix(), R) - g_t.kd * V[rt] - bias[rt]
            weight[rt] = g_t.weight * refs.torso_weight

        H, g = L.H, L.g
        Jw = J.T * weight
        np.matmul(Jw, J, out=H[:nv, :nv])
        np.matmul(Jw, -target, out=g[:nv])
        if push_rows is not None:  # the pushing hand's position task
            Jh, W, a_hand = push_rows
            JhW = Jh.T @ W
            H[:nv, :nv] += JhW @ Jh
            g[:nv] -= JhW @ a_hand

        # The base's own tasks: its Jacobians select rows of v, so they land
        # on H's diagonal. Pelvis attitude on v[0:3]; while a plan holds the
        # base, its x, y on v[3:5] (as stiff as the attitude).
        g_p = s.pelvis_orientation
        R_base = self.frame_pose(self.base).rotation().matrix()
        alpha = g_p.kp * _rotation_error(refs.R_pelvis.matrix(), R_base) - g_p.kd * v[:3]
        Hd = L.H_diag
        Hd[:3] += g_p.weight
        g[:3] -= g_p.weight * alpha
        if refs.pelvis_xy is not None:
            a_base = g_p.kp * (refs.pelvis_xy - q[4:6]) - g_p.kd * v[3:5]
            Hd[3:5] += s.com.weight
            g[3:5] -= s.com.weight * a_base

        # Posture of every joint: identity rows, straight onto the diagonal.
        jr = self.joint_rows
        q_joint = q[jr + 1]
        w_post = refs.posture_weight * s.posture.weight
        if refs.posture_kp_scale is None:
            a_post = s.posture.kp * (refs.q_posture - q_joint) + s.posture.kd * (refs.v_posture - v[jr])
        else:
            scale = refs.posture_kp_scale
            a_post = (s.posture.kp * scale * (refs.q_posture - q_joint)
                      + s.posture.kd * np.sqrt(scale) * (refs.v_posture - v[jr]))
        if refs.posture_bias is not None:
            a_post = a_post + refs.posture_bias
        Hd[jr] += w_post
        g[jr] -= w_post * a_post
        Hd[:nv] += s.regularization

        # Joint limits: accelerations that stop each joint before its limit
        # within the look-ahead, q + v h + vdot h^2 / 2 in [lower, upper].
        lb, ub = L.lb, L.ub
        hla = self.limit_lookahead
        qj, vj = q[7:], v[6:]
        reach = qj + vj * hla
        lo = (self._q_lower_v - reach) * (2.0 / hla**2)
        hi = (self._q_upper_v - reach) * (2.0 / hla**2)
        # Only joints near a limit get bounds: finite bounds cost the solver
        # iterations even when they are far from active.
        far = np.minimum(qj - self._q_lower_v, self._q_upper_v - qj) >= self.limit_margin
        np.minimum(lo, hi, out=lb[6:nv])
        np.maximum(lo, hi, out=ub[6:nv])
        lb[6:nv][far] = -np.inf
        ub[6:nv][far] = np.inf
        start = time.perf_counter()
        try:
            x = L.solver.solve(QpData(H, g, A, b, C, lower, upper, lb, ub))
        except QpSolveError:
            # The joint-limit look-ahead and the torque limits can leave no
            # answer that also holds the stance feet still (a stance ankle
            # at its limit on a tilted block, a knee straightening fast):
            # solved again with the dynamics and the contacts alone, the
            # torques clipped below, the joints' own stops holding them.
            # (Measured on terrain trial 19: 191 failed ticks and a fall;
            # with the joint limits dropped, none failed and it crossed.)
            self.retries += 1
            lb[6:nv], ub[6:nv] = -np.inf, np.inf
            lower[:], upper[:] = -np.inf, np.inf
            x = L.solver.solve(QpData(H, g, A, b, C, lower, upper, lb, ub))
        self.solve_ms.append(1e3 * (time.perf_counter() - start))
        vdot, beta = x[:nv], x[nv:]
        tau_v = M_act @ vdot + h_act - JcW_act @ beta
        if not math.isfinite(float(tau_v.sum())):
            raise QpSolveError("non-finite torques")
        # (np.clip's overhead would double this at this size)
        np.minimum(np.maximum(tau_v, -self._effort_v, out=tau_v), self._effort_v, out=tau_v)
        return QpResult(tau_v[self._tau_order], vdot, beta, L.beta_index, self)

