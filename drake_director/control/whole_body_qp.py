"""The whole-body inverse-dynamics QP, one solve per control tick.

Decision variables x = [vdot; beta]: generalized accelerations and the
non-negative weights of friction-pyramid edges at every sole contact point
(contact force f_i = W beta_i, so friction limits hold by construction).
Joint torques are not variables: they follow from the actuated rows of the
dynamics, tau = (M vdot + h - J_c' W beta)[actuated], so torque limits are
linear inequalities on x, and the unactuated floating-base rows are the
equality constraints. Stance feet do not accelerate (6 equalities each);
CoM, pelvis and torso orientation, swing feet and posture are weighted
least-squares tasks; a small regularization keeps the problem strictly convex.

The controller's model is its own MultibodyPlant of the robot alone, parsed
from the robot file, so it never reads the simulator's internals.
"""

from __future__ import annotations

import math

import time
from dataclasses import dataclass, field

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable, JointActuatorIndex

from drake_director.control.qp_solvers import QpData, QpSolveError, make_qp_solver
from drake_director.joint_map import make_joint_map
from drake_director.robot_config import RobotConfig, TaskGains
from drake_director.scenario import make_package_map

_kV = JacobianWrtVariable.kV


@dataclass
class FootTarget:
    """Desired pose, spatial velocity and acceleration of a swing foot."""

    X_WF: RigidTransform
    V_WF: np.ndarray = field(default_factory=lambda: np.zeros(6))
    A_WF: np.ndarray = field(default_factory=lambda: np.zeros(6))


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
    torso_weight: float = 1.0
    """Scales the torso orientation task (0 while a plan moves the back)."""
    pelvis_xy: np.ndarray | None = None
    """Hold the base here (world x, y) while a joint plan that leaves the legs
    out runs: such plans are made with the base fixed, so the CoM then
    follows the planned posture (which the planner kept over the feet)
    instead of the CoM task. (A plan that moves the legs sets the CoM task's
    target from its posture instead.)"""


@dataclass
class QpResult:
    torque: np.ndarray
    """Actuator order of the robot's model instance."""
    vdot: np.ndarray
    beta: np.ndarray
    """Friction-pyramid weights, 4 per sole point, feet in the QP's order."""
    qp: "WholeBodyQp"

    @property
    def contact_forces(self) -> dict[str, np.ndarray]:
        """Per foot, 3 x points world-frame forces (computed when asked for:
        the controller itself needs only the torques)."""
        forces, offset = {}, 0
        for side in self.qp.sides:
            k = self.qp.sole_points[side].shape[1]
            forces[side] = self.qp.pyramid @ self.beta[offset:offset + 4 * k].reshape(k, 4).T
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


class WholeBodyQp:
    def __init__(self, robot: RobotConfig, solver: str = "proxqp"):
        self.robot = robot
        self.settings = robot.balance
        plant = MultibodyPlant(0.0)
        parser = Parser(plant)
        parser.package_map().AddMap(make_package_map())
        (instance,) = parser.AddModels(robot.model_path())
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
        self.n_points = sum(p.shape[1] for p in self.sole_points.values())
        self.n_beta = 4 * self.n_points
        self.n = self.nv + self.n_beta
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
        self.pyramid = edges / np.linalg.norm(edges, axis=0)  # 3 x 4, world frame, ground normal +z
        self.n_eq = 6 + 6 * len(self.feet)
        self.n_in = len(actuators)
        self.solver = make_qp_solver(solver, self.n, self.n_eq, self.n_in)
        self._J_prev: dict[str, np.ndarray] = {}
        self.period = self.settings.control_period
        self._zero3 = np.zeros(3)
        self._lb = np.concatenate([np.full(self.nv, -np.inf), np.zeros(self.n_beta)])
        self._ub = np.full(self.n, np.inf)
        self._diag = np.diag_indices(self.n)
        self.limit_lookahead = 0.05
        self.limit_margin = 0.15
        self.solve_ms: list[float] = []
        """Wall time of each solver call (not the assembly), for benchmarks."""
        margin = 0.01
        self._q_lower = self.joints.lower + margin
        self._q_upper = self.joints.upper - margin
        self._A = np.zeros((self.n_eq, self.n))
        self._b = np.zeros(self.n_eq)
        self._C = np.zeros((self.n_in, self.n))
        self._JcW = np.zeros((self.nv, self.n_beta))
        self._pyramids = {side: np.kron(np.eye(p.shape[1]), self.pyramid) for side, p in self.sole_points.items()}
        # Room for every task's rows: swing feet, CoM, base, pelvis and torso.
        task_rows = 6 * len(self.sides) + 3 + 2 + 3 + 3
        self._task_J = np.zeros((task_rows, self.nv))
        self._task_b = np.zeros(task_rows)
        self._task_w = np.zeros(task_rows)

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
    def solve(self, refs: BalanceReferences) -> QpResult:
        plant, ctx, nv, n = self.plant, self.context, self.nv, self.n
        s = self.settings
        v = plant.GetVelocities(ctx)
        q = plant.GetPositions(ctx)
        M = plant.CalcMassMatrix(ctx)
        h = plant.CalcBiasTerm(ctx) - plant.CalcGravityGeneralizedForces(ctx) + self.damping * v

        # Least-squares tasks || J vdot - target ||^2, stacked into one
        # preallocated weighted system.
        task_J, task_b, task_w = self._task_J, self._task_b, self._task_w
        rows_used = [0]

        def add_task(J: np.ndarray, target: np.ndarray, weight: float) -> None:
            r0 = rows_used[0]
            r1 = r0 + target.shape[0]
            task_J[r0:r1] = J
            task_b[r0:r1] = target
            task_w[r0:r1] = weight
            rows_used[0] = r1

        A = self._A
        A[6:] = 0.0
        b = self._b
        b[6:] = 0.0
        JcW = self._JcW
        ub = self._ub
        ub[nv:] = np.inf
        col = 0
        row = 6
        for side in self.sides:
            foot = self.feet[side]
            J6 = plant.CalcJacobianSpatialVelocity(ctx, _kV, foot, self._zero3, self.world, self.world)
            pts = self.sole_points[side]
            k = pts.shape[1]
            Jp = plant.CalcJacobianTranslationalVelocity(ctx, _kV, foot, pts, self.world, self.world)
            # Each point's force is pyramid @ beta_i, so its generalized force is Jp_i' pyramid beta_i.
            JcW[:, col:col + 4 * k] = Jp.T @ self._pyramids[side]
            bias6 = self._bias(side, J6, v)
            V = J6 @ v
            if refs.stance.get(side):
                A[row:row + 6, :nv] = J6
                b[row:row + 6] = -s.foot_damping * V - bias6
            else:
                ub[nv + col: nv + col + 4 * k] = 0.0
                target = refs.swing.get(side)
                if target is not None:
                    X = self.frame_pose(foot)
                    err = np.concatenate([_rotation_error(target.X_WF.rotation().matrix(),
                                                          X.rotation().matrix()),
                                          target.X_WF.translation() - X.translation()])
                    gains = s.swing_foot
                    a_des = target.A_WF + gains.kp * err + gains.kd * (target.V_WF - V)
                    add_task(J6, a_des - bias6, gains.weight)
            row += 6
            col += 4 * k

        # Floating-base (unactuated) rows of the dynamics.
        A[:6, :nv] = M[:6]
        A[:6, nv:] = -JcW[:6]
        b[:6] = -h[:6]

        # Torque limits on the actuated rows.
        rows = self.actuated_rows
        C = self._C
        M_rows, JcW_rows = M[rows], JcW[rows]
        C[:, :nv] = M_rows
        C[:, nv:] = -JcW_rows
        lower = -self.effort_limit - h[rows]
        upper = self.effort_limit - h[rows]

        # CoM: for a floating base, the base-translation rows of M v are the
        # total linear momentum, so J_com = M[3:6] / m. Its bias J'v comes
        # from the Jacobian's change since the last tick.
        J_com = M[3:6] / self.mass
        bias_com = self._bias("com", J_com, v)
        c = plant.CalcCenterOfMassPositionInWorld(ctx)
        cd = J_com @ v
        a_com = refs.com_acceleration + s.com.kp * (refs.com - c) + s.com.kd * (refs.com_velocity - cd)
        if refs.pelvis_xy is None:
            add_task(J_com, a_com - bias_com, s.com.weight)
        else:
            add_task(J_com[2:], a_com[2:] - bias_com[2:], s.com.weight)
            J_base = plant.CalcJacobianTranslationalVelocity(ctx, _kV, self.base, self._zero3,
                                                             self.world, self.world)[:2]
            p_base = self.frame_pose(self.base).translation()[:2]
            g = s.pelvis_orientation  # the same stiffness as the pelvis attitude
            a_base = g.kp * (refs.pelvis_xy - p_base) - g.kd * (J_base @ v)
            add_task(J_base, a_base - self._bias("base_xy", J_base, v), s.com.weight)

        self._orientation_task(add_task, self.base, refs.R_pelvis, s.pelvis_orientation, v, 1.0)
        if refs.torso_weight > 0.0:
            self._orientation_task(add_task, self.torso, refs.R_torso, s.torso_orientation, v,
                                   refs.torso_weight)

        used = rows_used[0]
        Jt, bt, wt = task_J[:used], task_b[:used], task_w[:used]
        H = np.zeros((n, n))
        g = np.zeros(n)
        Jtw = Jt.T * wt
        H[:nv, :nv] = Jtw @ Jt
        g[:nv] = -Jtw @ bt

        # Posture of every joint: identity rows, straight onto the diagonal.
        jr = self.joint_rows
        w_post = refs.posture_weight * s.posture.weight
        if refs.posture_kp_scale is None:
            a_post = (s.posture.kp * (refs.q_posture - q[self.joints.q_index])
                      + s.posture.kd * (refs.v_posture - v[jr]))
        else:
            scale = refs.posture_kp_scale
            a_post = (s.posture.kp * scale * (refs.q_posture - q[self.joints.q_index])
                      + s.posture.kd * np.sqrt(scale) * (refs.v_posture - v[jr]))
        if refs.posture_bias is not None:
            a_post = a_post + refs.posture_bias
        H[jr, jr] += w_post
        g[jr] -= w_post * a_post

        H[self._diag] += s.regularization
        # Joint limits: accelerations that stop each joint before its limit
        # within the look-ahead, q + v h + vdot h^2 / 2 in [lower, upper].
        lb = self._lb
        hla = self.limit_lookahead
        qj = q[self.joints.q_index]
        vj = v[jr]
        lo = 2.0 * (self._q_lower - qj - vj * hla) / hla**2
        hi = 2.0 * (self._q_upper - qj - vj * hla) / hla**2
        # Only joints near a limit get bounds: finite bounds cost the solver
        # iterations even when they are far from active.
        near = np.minimum(qj - self._q_lower, self._q_upper - qj) < self.limit_margin
        lb[jr] = np.where(near, np.minimum(lo, hi), -np.inf)
        ub[jr] = np.where(near, np.maximum(lo, hi), np.inf)
        start = time.perf_counter()
        x = self.solver.solve(QpData(H, g, A, b, C, lower, upper, lb, ub))
        self.solve_ms.append(1e3 * (time.perf_counter() - start))
        vdot, beta = x[:nv], x[nv:]
        tau = M_rows @ vdot + h[rows] - JcW_rows @ beta
        if not math.isfinite(float(tau.sum())):
            raise QpSolveError("non-finite torques")
        np.minimum(np.maximum(tau, -self.effort_limit, out=tau), self.effort_limit, out=tau)
        return QpResult(tau, vdot, beta, self)

    def _bias(self, key, J: np.ndarray, v: np.ndarray) -> np.ndarray:
        """J'v from the Jacobian's change over the last control period: as
        accurate as Drake's bias terms at this rate, at a fraction of the cost."""
        previous = self._J_prev.get(key)
        self._J_prev[key] = J
        if previous is None:
            return np.zeros(J.shape[0])
        return (J - previous) @ v / self.period

    def _orientation_task(self, add_task, frame, R_des: RotationMatrix, gains: TaskGains, v,
                          scale: float) -> None:
        plant, ctx = self.plant, self.context
        J = plant.CalcJacobianAngularVelocity(ctx, _kV, frame, self.world, self.world)
        bias = self._bias(frame.index(), J, v)
        R = self.frame_pose(frame).rotation().matrix()
        alpha = gains.kp * _rotation_error(R_des.matrix(), R) - gains.kd * (J @ v)
        add_task(J, alpha - bias, gains.weight * scale)
