"""A client of the planning service: each request returns a Future.

The UI and tasks call it without blocking: a background thread handles the
responses and resolves the futures; ``result(timeout)`` waits when a caller
wants the plan now.

Several clients (two operator instances, a script) share one planner and
one response channel, so each request carries the client's id and a
response is taken only when both its client id and its request id are
this client's. A response that does not decode is counted, never raised
into the LCM thread.
"""

from __future__ import annotations

import itertools
import threading
import uuid
from concurrent.futures import Future

import lcm
from pydrake.math import RigidTransform

from drake_director.comms.lcm_handle import subscribe
from drake_director.comms.refusals import Refusals
from drake_director.comms.lcmtypes import planner_request_t, planner_response_t, robot_state_t
from drake_director.config.robot_config import Channels


class PlannerClient:
    """``client_id``: this client's name on the planner's channels (a random
    one when not given); ``refusals``: where undecodable responses are
    counted (its own when not given); ``pump``: handle LCM on a thread of
    its own (False when another thread pumps the handle)."""

    def __init__(self, handle: lcm.LCM, channels: Channels, *, pump: bool = True, client_id: str | None = None,
                 refusals: Refusals | None = None):
        self._handle = handle
        self._channels = channels
        self.client_id = client_id or uuid.uuid4().hex
        self.refusals = refusals if refusals is not None else Refusals()
        self._pending: dict[int, Future] = {}
        self._lock = threading.Lock()
        self._ids = itertools.count(1)
        subscribe(handle, channels.planner_response, self._on_response, self.refusals)
        self._stop = threading.Event()
        self._thread = None
        if pump:
            self._thread = threading.Thread(target=self._pump, daemon=True)
            self._thread.start()

    def _pump(self) -> None:
        while not self._stop.is_set():
            try:
                self._handle.handle_timeout(20)
            except OSError:  # a signal interrupted the wait (EINTR): wait again
                continue

    def close(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5)

    def _on_response(self, data: bytes) -> None:
        msg = planner_response_t.decode(data)  # what does not decode raises into the refusals guard
        if msg.client_id != self.client_id:
            return  # another client's answer
        with self._lock:
            future = self._pending.pop(msg.request_id, None)
        if future is not None and not future.done():
            future.set_result(msg)

    @property
    def pending(self) -> int:
        """Requests sent and not yet answered (nor given up)."""
        with self._lock:
            return len(self._pending)

    def request(self, msg: planner_request_t) -> Future:
        """Sends ``msg`` under this client's id and a new request id; the
        future resolves to the planner's response (cancel it to give up)."""
        future: Future = Future()
        with self._lock:
            msg.client_id = self.client_id
            msg.request_id = next(self._ids)
            self._pending[msg.request_id] = future
        request_id = msg.request_id
        future.add_done_callback(lambda _: self._forget(request_id))
        try:
            self._handle.publish(self._channels.planner_request, msg.encode())
        except Exception:
            self._forget(request_id)
            raise
        return future

    def _forget(self, request_id: int) -> None:
        with self._lock:
            self._pending.pop(request_id, None)

    @staticmethod
    def request_from_state(state: robot_state_t, kind: str) -> planner_request_t:
        msg = planner_request_t()
        msg.kind = kind
        msg.base_position = list(state.base_position)
        msg.base_quaternion = list(state.base_quaternion)
        msg.num_joints = state.num_joints
        msg.joint_name = list(state.joint_name)
        msg.joint_position = list(state.joint_position)
        msg.goal_quaternion = [1.0, 0.0, 0.0, 0.0]
        return msg

    def retract(self, state: robot_state_t, side: str, X_WG: RigidTransform) -> Future:
        """Hand ``side`` backed out to ``X_WG`` (base and back fixed), in a
        straight line or, where that would swing the arm to another branch,
        a short joint-space move (JointPlanner.retract)."""
        msg = self.request_from_state(state, "retract")
        msg.side = side
        msg.goal_position = list(X_WG.translation())
        msg.goal_quaternion = list(X_WG.rotation().ToQuaternion().wxyz())
        msg.base_mode, msg.back_mode = "fixed", "fixed"
        return self.request(msg)

    def reach(self, state: robot_state_t, side: str, X_WG: RigidTransform, base: str = "fixed",
              boxes=None, min_distance: float = 0.03, standoff: float = 0.0, refine: bool = False,
              turn: tuple | None = None, back: str = "free") -> Future:
        """``boxes``: (RigidTransform, size) pairs to keep min_distance from;
        given, the reach is collision-aware (the robot avoids itself too).
        ``standoff`` > 0 reaches via a pregrasp that far back along the approach.
        ``turn`` (centre, axis, angle [rad]): the reach stops at that pregrasp, in
        the arm posture from which the grasp and then this turn are feasible."""
        msg = self.request_from_state(state, "reach")
        if turn is not None:
            self._set_turn(msg, *turn)
        msg.side = side
        msg.standoff = standoff
        msg.refine = refine
        msg.goal_position = list(X_WG.translation())
        msg.goal_quaternion = list(X_WG.rotation().ToQuaternion().wxyz())
        msg.base_mode = base
        msg.back_mode = back
        if boxes is not None:
            msg.avoid_collisions = True
            msg.min_distance = min_distance
            msg.num_boxes = len(boxes)
            msg.box_pose = [[*X.translation(), *X.rotation().ToQuaternion().wxyz()] for X, _ in boxes]
            msg.box_size = [list(map(float, size)) for _, size in boxes]
        return self.request(msg)

    @staticmethod
    def _set_turn(msg: planner_request_t, center, axis, angle: float) -> None:
        msg.turn_center = [float(x) for x in center]
        msg.turn_axis = [float(x) for x in axis]
        msg.turn_angle = float(angle)

    def turn(self, state: robot_state_t, side: str, center, axis, angle: float, force: float = 0.0) -> Future:
        """Hand ``side`` carried from where it is about the axis through
        ``center`` along ``axis`` by ``angle`` (rad, right-hand rule);
        ``force`` > 0: pushing with at most that [N] along the turn's chord."""
        msg = self.request_from_state(state, "turn")
        msg.side = side
        msg.push_force = float(force)
        self._set_turn(msg, center, axis, angle)
        return self.request(msg)

    def push(self, state: robot_state_t, side: str, direction, distance: float, force: float,
             speed: float = 0.15, guard: float = 0.0, hold_orientation: bool = False) -> Future:
        """Hand ``side`` from where it is along ``direction`` (world) by
        ``distance`` [m] at ``speed`` [m/s], pushing with at most ``force`` [N]
        (``guard`` > 0: a guarded move, HandPush.guard; ``hold_orientation``:
        HandPush.hold_orientation)."""
        msg = self.request_from_state(state, "push")
        msg.push_guard = float(guard)
        msg.push_hold_orientation = bool(hold_orientation)
        msg.push_speed = float(speed)
        msg.side = side
        msg.push_direction = [float(x) for x in direction]
        msg.push_distance = float(distance)
        msg.push_force = float(force)
        return self.request(msg)

    def posture(self, state: robot_state_t, name: str, refine: bool = False) -> Future:
        msg = self.request_from_state(state, "posture")
        msg.posture = name
        msg.refine = refine
        return self.request(msg)

    def ik(self, state: robot_state_t, request, posture: str = "") -> Future:
        """A whole-body IK (an IkRequest: every body part's mode; its seed is
        ``state``), answered with a plan from state to the solution."""
        from drake_director.planning.ik_messages import fill_ik_fields
        return self.request(fill_ik_fields(self.request_from_state(state, "ik"), request, posture))

    def footsteps(self, state: robot_state_t, goal_xy, goal_yaw: float) -> Future:
        msg = self.request_from_state(state, "footsteps")
        msg.goal_position = [float(goal_xy[0]), float(goal_xy[1]), 0.0]
        msg.goal_yaw = float(goal_yaw)
        return self.request(msg)

    def passage(self, state: robot_state_t, X_WP: RigidTransform, half_width: float, boxes, goal_xy,
                goal_yaw: float, min_distance: float = 0.05) -> Future:
        """Footsteps through the opening at X_WP (x out of the face the robot
        is before, y across; ``half_width`` of it) to goal_xy facing goal_yaw,
        the robot in its posture now keeping ``min_distance`` from ``boxes``
        ((RigidTransform, size) pairs: the frame's jambs, the open door)."""
        msg = self.request_from_state(state, "passage")
        msg.num_frames = 1
        msg.frame_pose = [[*map(float, X_WP.translation()), *map(float, X_WP.rotation().ToQuaternion().wxyz()),
                           float(half_width)]]
        msg.num_boxes = len(boxes)
        msg.box_pose = [[*map(float, X.translation()), *map(float, X.rotation().ToQuaternion().wxyz())] for X, _ in boxes]
        msg.box_size = [list(map(float, size)) for _, size in boxes]
        msg.min_distance = float(min_distance)
        msg.goal_position = [float(goal_xy[0]), float(goal_xy[1]), 0.0]
        msg.goal_yaw = float(goal_yaw)
        return self.request(msg)

    def surface_footsteps(self, state: robot_state_t, tops, goal_xy, goal_yaw: float, *,
                          ground_z: float | None = None, max_steps: int = 0) -> Future:
        """Steps onto support surfaces (surface_footsteps.SupportTop) to both feet
        at goal_xy facing goal_yaw; the ground counts at ground_z when given; at
        most max_steps of them (0: all; the response's steps_remaining says how
        many more reach the goal)."""
        msg = self.request_from_state(state, "footsteps")
        msg.goal_position = [float(goal_xy[0]), float(goal_xy[1]), 0.0]
        msg.goal_yaw = float(goal_yaw)
        rows = [top.to_rows() for top in tops]
        msg.num_surfaces = len(rows)
        msg.surface_pose = [pose for pose, _ in rows]
        msg.surface_size = [size for _, size in rows]
        msg.ground_allowed = ground_z is not None
        msg.ground_z = float(ground_z) if ground_z is not None else 0.0
        msg.max_steps = int(max_steps)
        return self.request(msg)

    def pattern_footsteps(self, state: robot_state_t, pattern: str, surfaces) -> Future:
        """Steps of a stored pattern on support surfaces (footstep_patterns.Surface, in order)."""
        msg = self.request_from_state(state, "footsteps")
        msg.pattern = pattern
        msg.num_frames = len(surfaces)
        msg.frame_pose = [s.to_row() for s in surfaces]
        return self.request(msg)


__all__ = ["PlannerClient"]
