"""The robot-side balance controller as a Drake system.

Every control period it reads the robot's state, decides what to track
(balance in place, or a committed plan), solves the whole-body QP and holds
the resulting torques until the next tick. Plans, stops and their status
travel over LCM; a plan is checked whole before it moves the robot. If the
QP fails, the last torques are held briefly and then the joints are damped,
and the failure is reported, never raised.
"""

from __future__ import annotations

import collections
import logging
import time
from dataclasses import dataclass, field

import lcm
import numpy as np
from pydrake.math import RollPitchYaw, RotationMatrix
from pydrake.systems.framework import Context, DiscreteValues, EventStatus, LeafSystem

from drake_director.control.plans import JointTrajectoryPlan, PlanRefused, check_joint_trajectory
from drake_director.control.qp_solvers import QpSolveError
from drake_director.control.whole_body_qp import BalanceReferences, WholeBodyQp
from drake_director.joint_map import JointMap
from drake_director.lcm_handle import subscribe
from drake_director.lcmtypes import joint_trajectory_t, plan_status_t, robot_stop_t
from drake_director.robot_config import RobotConfig

_log = logging.getLogger(__name__)

HOLD_TICKS = 25
"""Ticks the last torques are held after a QP failure before damping."""


def inside_polygon(p: np.ndarray, points: np.ndarray, margin: float = 0.0) -> bool:
    """Whether 2D point p lies inside the convex hull of points (2 x N),
    at least ``margin`` from every edge."""
    from scipy.spatial import ConvexHull

    hull = ConvexHull(points.T)
    # Hull facets: n . x + d <= 0 inside, with unit normals n.
    return bool(np.all(hull.equations[:, :2] @ p + hull.equations[:, 2] <= -margin))


def _yaw_only(R: RotationMatrix) -> RotationMatrix:
    return RotationMatrix.MakeZRotation(RollPitchYaw(R).yaw_angle())


@dataclass
class ControllerStatus:
    plan_id: int = -1
    status: int = plan_status_t.IDLE
    plan_type: str = ""
    progress: float = 0.0
    reason: str = ""
    controller_ok: bool = True
    qp_solve_ms: list[float] = field(default_factory=list)
    """Wall time of every QP solve (assembly included), for benchmarks."""


class WholeBodyController(LeafSystem):
    """Input ``state``: the robot instance's [q; v] in the sim. Output
    ``actuation``: torques in the sim instance's actuator order (zero for the
    servo-driven gripper joints)."""

    def __init__(
        self,
        robot: RobotConfig,
        sim_joints: JointMap,
        handle: lcm.LCM | None,
        *,
        solver: str = "proxqp",
        start_tolerance: float = 0.1,
    ):
        super().__init__()
        self.robot = robot
        self.qp = WholeBodyQp(robot, solver)
        self.status = ControllerStatus()
        self._sim = sim_joints
        self._ctrl = self.qp.joints
        self._handle = handle
        self._start_tolerance = start_tolerance
        period = robot.balance.control_period
        nq, nv = 7 + len(sim_joints.names), 6 + len(sim_joints.names)
        self._nq = nq
        self._state = self.DeclareVectorInputPort("state", nq + nv)
        nu = len(sim_joints.actuated)
        # Map controller actuators (model order) onto the sim's actuator order.
        ctrl_index = {n: i for i, n in enumerate(self._ctrl.actuated)}
        self._to_sim = np.array([ctrl_index[n] for n in sim_joints.actuated])
        self._same_layout = (np.array_equal(sim_joints.q_index, self._ctrl.q_index)
                             and np.array_equal(sim_joints.v_index, self._ctrl.v_index))
        servo = {j for hand in robot.hands.values() for j in hand.gripper_joints}
        self._servo_mask = np.array([n in servo for n in sim_joints.actuated])
        self._tau = self.DeclareDiscreteState(nu)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._tick)
        self.DeclareStateOutputPort("actuation", self._tau)
        self._inbox: collections.deque = collections.deque()
        if handle is not None:
            subscribe(handle, robot.channels.plan, lambda d: self._inbox.append(("plan", d)))
            subscribe(handle, robot.channels.stop, lambda d: self._inbox.append(("stop", d)))
            self.DeclarePeriodicPublishEvent(0.05, 0.0, self._publish_status)
        self._refs: BalanceReferences | None = None
        self._plan: JointTrajectoryPlan | None = None
        self._plan_start = 0.0
        self._failures = 0
        self._t = 0.0

    # --- state mapping ---------------------------------------------------------
    def _set_model_state(self, x: np.ndarray) -> np.ndarray:
        """Copies the sim's robot state into the controller's model; returns
        the joint positions in robot-file order."""
        q_sim, v_sim = x[: self._nq], x[self._nq:]
        if self._same_layout:
            q, v = q_sim, v_sim
        else:
            q = np.zeros(self.qp.plant.num_positions())
            v = np.zeros(self.qp.nv)
            q[:7], v[:6] = q_sim[:7], v_sim[:6]
            q[self._ctrl.q_index] = q_sim[self._sim.q_index]
            v[self._ctrl.v_index] = v_sim[self._sim.v_index]
        self.qp.set_state(q, v)
        return q[self._ctrl.q_index]

    def _initial_references(self, q_joints: np.ndarray) -> BalanceReferences:
        """Balance where the robot stands: its CoM stays put when it is well
        inside the support polygon, else it moves to the polygon's centre."""
        qp = self.qp
        stance = {side: True for side in qp.sides}
        com = qp.com()
        support = qp.support_points(stance)[:2]
        if not inside_polygon(com[:2], support, margin=0.02):
            com = np.array([*support.mean(axis=1), com[2]])
        n = len(q_joints)
        return BalanceReferences(
            com=com, com_velocity=np.zeros(3), com_acceleration=np.zeros(3),
            R_pelvis=_yaw_only(qp.frame_pose(qp.base).rotation()),
            R_torso=_yaw_only(qp.frame_pose(qp.torso).rotation()),
            q_posture=q_joints.copy(), v_posture=np.zeros(n), posture_weight=np.ones(n),
            stance=stance,
        )

    # --- messages --------------------------------------------------------------
    def _handle_messages(self, t: float, q_joints: np.ndarray) -> None:
        while self._inbox:
            kind, data = self._inbox.popleft()
            try:
                if kind == "plan":
                    self._start_plan(joint_trajectory_t.decode(data), t, q_joints)
                else:
                    self._stop(robot_stop_t.decode(data), q_joints)
            except (ValueError, IndexError) as e:  # undecodable bytes
                self._report(-1, plan_status_t.FAILED, f"undecodable {kind} message ({e})")

    def _start_plan(self, msg: joint_trajectory_t, t: float, q_joints: np.ndarray) -> None:
        try:
            plan = check_joint_trajectory(msg, self._sim, q_joints, self._start_tolerance)
        except PlanRefused as e:
            _log.warning("refused plan: %s", e)
            self._report(int(msg.plan_id), plan_status_t.FAILED, str(e))
            return
        if self._plan is not None:
            _log.info("plan %d replaces plan %d", plan.plan_id, self._plan.plan_id)
        self._plan = plan
        self._plan_start = t
        self._report(plan.plan_id, plan_status_t.EXECUTING, "", "joint_trajectory")

    def _stop(self, msg: robot_stop_t, q_joints: np.ndarray) -> None:
        refs = self._refs
        refs.q_posture = q_joints.copy()
        refs.v_posture[:] = 0.0
        refs.posture_weight[:] = 1.0
        plan_id = self._plan.plan_id if self._plan is not None else -1
        self._plan = None
        self._report(plan_id, plan_status_t.STOPPED, msg.reason or "stop command")

    def _report(self, plan_id: int, status: int, reason: str, plan_type: str | None = None) -> None:
        st = self.status
        st.plan_id, st.status, st.reason = plan_id, status, reason
        if plan_type is not None:
            st.plan_type = plan_type
        if status == plan_status_t.EXECUTING:
            st.progress = 0.0
        if self._handle is not None:
            self._publish_status(None)

    # --- the tick --------------------------------------------------------------
    def _tick(self, context: Context, discrete_state: DiscreteValues) -> EventStatus:
        t = context.get_time()
        self._t = t
        q_joints = self._set_model_state(self._state.Eval(context))
        if self._refs is None:
            self._refs = self._initial_references(q_joints)
        self._handle_messages(t, q_joints)
        self._track_plan(t, q_joints)
        tau_out = discrete_state.get_mutable_vector(self._tau).get_mutable_value()
        start = time.perf_counter()
        try:
            result = self.qp.solve(self._refs)
        except QpSolveError as e:
            self._failures += 1
            if self.status.controller_ok:
                _log.error("balance QP failed: %s", e)
            self.status.controller_ok = False
            self.status.reason = f"balance QP failed: {e}"
            if self._failures > HOLD_TICKS:
                v = self.qp.plant.GetVelocities(self.qp.context)
                damp = -5.0 * v[self.qp.actuated_rows]
                tau_out[:] = np.clip(damp, -self.qp.effort_limit, self.qp.effort_limit)[self._to_sim]
            return EventStatus.Succeeded()
        self.status.qp_solve_ms.append(1e3 * (time.perf_counter() - start))
        if not self.status.controller_ok:
            self.status.controller_ok = True
            self.status.reason = ""
        self._failures = 0
        tau = result.torque[self._to_sim]
        tau[self._servo_mask] = 0.0
        tau_out[:] = tau
        return EventStatus.Succeeded()

    def _track_plan(self, t: float, q_joints: np.ndarray) -> None:
        plan, refs = self._plan, self._refs
        if plan is None:
            return
        elapsed = t - self._plan_start
        q_ref, v_ref = plan.reference(elapsed)
        refs.q_posture[plan.joints] = q_ref
        refs.v_posture[plan.joints] = v_ref if elapsed < plan.duration else 0.0
        refs.posture_weight[:] = 1.0
        refs.posture_weight[plan.joints] = self.robot.balance.plan_posture_weight
        self.status.progress = min(1.0, elapsed / plan.duration)
        if elapsed >= plan.duration:
            error = np.max(np.abs(q_joints[plan.joints] - q_ref))
            if error < 0.05 or elapsed > plan.duration + 2.0:
                self._plan = None
                if error < 0.05:
                    self._report(plan.plan_id, plan_status_t.SUCCEEDED, "")
                else:
                    self._report(plan.plan_id, plan_status_t.FAILED,
                                 f"did not reach the final posture (error {error:.3f} rad)")

    def _publish_status(self, context: Context | None) -> EventStatus:
        st = self.status
        msg = plan_status_t()
        msg.utime = int(round(self._t * 1e6))
        msg.plan_id = st.plan_id
        msg.status = st.status
        msg.progress = st.progress
        msg.plan_type = st.plan_type
        msg.reason = st.reason
        msg.controller_ok = st.controller_ok
        self._handle.publish(self.robot.channels.plan_status, msg.encode())
        return EventStatus.Succeeded()
