"""The planning service: answers planner_request_t messages over LCM.

Requests are decoded as they arrive and solved one at a time on a worker
thread, so the LCM loop never blocks and several requests can wait. Every
decodable request gets a response: a plan, or an error saying what to do
(a bad request, a planner bug, or a full queue: "planner busy"). An
undecodable one has no request id to answer: it is counted in
``refusals`` and logged. Nothing a request holds ends the LCM loop or the
worker.
"""

from __future__ import annotations

import logging
import queue
import threading
import time

import lcm
import numpy as np
from pydrake.math import RigidTransform
from pydrake.common.eigen_geometry import Quaternion

from drake_director.control.plans import PlanRefused
from drake_director.control.walking import Footstep
from drake_director.comms.lcm_handle import subscribe
from drake_director.comms.refusals import Refusals
from drake_director.comms.lcmtypes import planner_request_t, planner_response_t
from drake_director.planning.collision import BoxObstacle, CollisionReach
from drake_director.planning.footstep_patterns import Surface, load_patterns, plan_pattern
from drake_director.planning.footsteps import footstep_message, plan_footsteps
from drake_director.planning.passage import Opening, PassageBlocked, PassagePlan, PassagePlanner, plan_passage
from drake_director.planning.surface_footsteps import SupportTop, plan_on_surfaces, sole_points_in_sole_frames
from drake_director.planning.constraints import IkRequestError, base_modes
from drake_director.planning.ik import ConstraintCheck, IkSolver
from drake_director.planning.ik_messages import ik_request_from_message
from drake_director.planning.joint_plans import JointPlan, JointPlanner, OutOfReach, PlanningFailed, load_postures
from drake_director.config.robot_config import RobotConfig

_log = logging.getLogger(__name__)

MAX_PENDING = 32
"""Requests that may wait for the worker; one more is answered "planner busy" at once."""


class _Report:
    """The checks of a plan made without a per-knot IkResult."""

    def __init__(self, checks):
        self.checks = checks
        self.feasible = all(c.satisfied for c in checks)

    def summary(self) -> str:
        bad = [str(c) for c in self.checks if not c.satisfied]
        return "infeasible: " + "; ".join(bad) if bad else "feasible"


class BadRequest(ValueError):
    """A request the planner cannot plan; the message goes back to the sender."""


class PlannerService:
    """``max_pending``: how many requests may wait (a burst past it is told
    to try again rather than left to time out); ``refusals``: where the
    undecodable requests are counted (its own when not given)."""

    def __init__(self, robot: RobotConfig, handle: lcm.LCM, *, max_pending: int = MAX_PENDING,
                 refusals: Refusals | None = None):
        if max_pending < 1:
            raise ValueError(f"max_pending must be at least 1, got {max_pending}")
        self.robot = robot
        self.handle = handle
        self.ik = IkSolver(robot)
        servo = {j for hand in robot.hands.values() for j in hand.gripper_joints}
        self.planner = JointPlanner(self.ik, exclude=servo)
        path = robot.postures_path()
        self.postures = load_postures(path, robot.joint_names) if path is not None else {}
        patterns = robot.footstep_patterns_path()
        self.patterns = load_patterns(patterns) if patterns is not None else {}
        self.refusals = refusals if refusals is not None else Refusals()
        self.answered = 0
        """Responses sent (plans, errors and busy answers)."""
        self.busy_answers = 0
        """Requests turned away because the queue was full."""
        self.max_pending = max_pending
        self._queue: queue.Queue[planner_request_t] = queue.Queue(maxsize=max_pending)
        self._count_lock = threading.Lock()
        self._sole_points: np.ndarray | None = None
        subscribe(handle, robot.channels.planner_request, self._on_request, self.refusals)

    @property
    def undecodable(self) -> int:
        """Requests that did not decode (counted in ``refusals``, never answered)."""
        return self.refusals.count(self.robot.channels.planner_request)

    def _on_request(self, data: bytes) -> None:
        """On the LCM thread: decodes (what does not decode raises into
        the refusals guard) and queues, or answers "busy" when the queue is full."""
        msg = planner_request_t.decode(data)
        try:
            self._queue.put_nowait(msg)
        except queue.Full:
            waiting = self._queue.qsize()
            response = self._response_to(msg)
            response.error = (f"planner busy: {waiting} requests waiting; try again when the planner has "
                              "answered some")
            with self._count_lock:
                self.busy_answers += 1
            self._publish(response)
            _log.warning("planner busy: turned away request %d of client %s (%d waiting)",
                         msg.request_id, msg.client_id or "?", waiting)

    # --- one request -----------------------------------------------------------
    def _q_from(self, msg: planner_request_t) -> np.ndarray:
        try:
            return self.ik.q_from_state(msg)
        except ValueError as e:
            raise BadRequest(str(e)) from None

    @staticmethod
    def _response_to(msg: planner_request_t) -> planner_response_t:
        """An empty (not ok) response addressed to the request's sender."""
        response = planner_response_t()
        response.client_id = msg.client_id
        response.request_id = msg.request_id
        response.kind = msg.kind
        return response

    def plan(self, msg: planner_request_t) -> planner_response_t:
        """The response to one request: never raises, whatever the request
        holds; what the planner could not do comes back as the error."""
        response = self._response_to(msg)
        start = time.perf_counter()
        try:
            q = self._q_from(msg)
            if msg.kind in ("reach", "retract", "posture", "turn", "push"):
                plan = self._joint_plan(msg, q)
                if msg.refine and plan.feasible:
                    plan = self.planner.refine(plan)
                response.trajectory = plan.to_message(msg.request_id)
                response.feasible = plan.feasible
                response.summary = plan.summary()
                self._fill_checks(response, plan)
            elif msg.kind == "passage":
                passage = self._passage(msg, q)
                response.footsteps = footstep_message(msg.request_id, passage.steps)
                response.feasible = True
                response.summary = passage.summary()
                response.num_checks = 1
                response.check_name = ["shoulder and arm clearance"]
                response.check_violation = [max(0.0, float(msg.min_distance - passage.clearance))]
                response.check_tolerance = [1e-3]
            elif msg.kind == "ik":
                plan = self._ik_plan(msg, q)
                response.trajectory = plan.to_message(msg.request_id)
                response.feasible = plan.feasible
                response.summary = plan.summary()
                self._fill_checks(response, plan)
            elif msg.kind == "footsteps":
                steps, remaining = self._footsteps(msg, q)
                response.footsteps = footstep_message(msg.request_id, steps)
                response.steps_remaining = remaining
                response.feasible = True
                response.summary = f"{len(steps)} footsteps" + (f", {remaining} more to the goal" if remaining else "")
            else:
                raise BadRequest(f"unknown request kind '{msg.kind}'; kinds are reach, retract, posture, turn, push, "
                                 "ik, footsteps, passage")
            response.ok = True
        except (BadRequest, IkRequestError, PlanRefused, PlanningFailed, PassageBlocked) as e:
            response = self._response_to(msg)
            response.error = str(e)
            response.reason = (planner_response_t.REASON_OUT_OF_REACH if isinstance(e, OutOfReach)
                               else planner_response_t.REASON_BAD_REQUEST)
        except Exception as e:  # noqa: BLE001 - a request the checks missed must not end the worker
            _log.exception("the planner failed on %s request %d of client %s", msg.kind, msg.request_id,
                           msg.client_id or "?")
            response = self._response_to(msg)
            response.reason = planner_response_t.REASON_PLANNER_FAILED
            response.error = (f"the planner failed on this {msg.kind or 'unnamed'} request "
                              f"({type(e).__name__}: {e}); check the request's values (poses, "
                              "quaternions, sizes) and send it again; the planner's log has the traceback")
        response.solve_time = time.perf_counter() - start
        return response

    @staticmethod
    def _fill_checks(response: planner_response_t, plan: JointPlan) -> None:
        worst = {}
        for c in (c for r in plan.reports for c in r.checks):  # each constraint's worst over the knots
            if c.name not in worst or c.violation > worst[c.name].violation:
                worst[c.name] = c
        response.num_checks = len(worst)
        response.check_name = list(worst)
        response.check_violation = [float(c.violation) for c in worst.values()]
        response.check_tolerance = [float(c.tolerance) for c in worst.values()]

    def _ik_plan(self, msg: planner_request_t, q: np.ndarray) -> JointPlan:
        try:
            request = ik_request_from_message(msg, q, hand_sides=self.robot.hands, foot_sides=self.robot.feet,
                                              joint_names=self.robot.joint_names, postures=self.postures)
        except ValueError as e:
            raise BadRequest(str(e)) from None
        return self.planner.solve(q, request)

    def _joint_plan(self, msg: planner_request_t, q: np.ndarray) -> JointPlan:
        if msg.kind == "posture":
            if msg.posture not in self.postures:
                raise BadRequest(f"no posture '{msg.posture}'; postures are {', '.join(self.postures)}")
            return self.planner.posture(q, self.postures[msg.posture])
        if msg.side not in self.robot.hands:
            raise BadRequest(f"no hand '{msg.side}'; hands are {', '.join(self.robot.hands)}")
        if msg.kind == "push":
            return self.planner.push(q, msg.side, msg.push_direction, msg.push_distance, msg.push_force,
                                     speed=msg.push_speed or 0.15, guard=msg.push_guard,
                                     hold_orientation=msg.push_hold_orientation)
        if msg.kind == "turn" or msg.turn_angle != 0.0:
            center, axis = self._turn_axis(msg)
            if msg.kind == "turn":
                return self.planner.turn(q, msg.side, center, axis, msg.turn_angle, force=msg.push_force)
        goal = np.concatenate([msg.goal_position, msg.goal_quaternion])
        if not np.all(np.isfinite(goal)) or np.linalg.norm(msg.goal_quaternion) < 1e-9:
            raise BadRequest("the goal pose is not finite or its quaternion is zero")
        w, x, y, z = np.asarray(msg.goal_quaternion, dtype=float) / np.linalg.norm(msg.goal_quaternion)
        X = RigidTransform(Quaternion(w, x, y, z), np.asarray(msg.goal_position, dtype=float))
        if msg.kind == "retract":
            return self.planner.retract(q, msg.side, X)
        base = msg.base_mode or "fixed"
        if base not in base_modes(self.robot):
            why = "" if self.robot.floating_base else f" ({self.robot.name}'s base is fixed to the world)"
            raise BadRequest(f"unknown base mode '{base}'{why}; valid choices are "
                             f"{', '.join(base_modes(self.robot))}")
        if msg.avoid_collisions:
            if msg.refine:
                raise BadRequest("refine and avoid_collisions cannot be combined: the refinement keeps "
                                 "no distance from obstacles; ask for one or the other")
            return self._collision_reach(msg, q, X)
        if not np.isfinite(msg.standoff) or msg.standoff < 0.0:
            raise BadRequest(f"standoff must be >= 0, got {msg.standoff}")
        if msg.turn_angle != 0.0:
            return self.planner.reach_for_turn(q, msg.side, X, center, axis, msg.turn_angle, standoff=msg.standoff)
        back = msg.back_mode or "free"
        if back not in ("fixed", "free", "limited"):
            raise BadRequest(f"unknown back mode '{back}'; modes are fixed, free and limited")
        if msg.standoff > 0.0:
            return self.planner.reach_via_pregrasp(q, msg.side, X, standoff=msg.standoff, base=base, back=back)
        return self.planner.reach(q, msg.side, X, base=base, back=back)

    @staticmethod
    def _turn_axis(msg: planner_request_t) -> tuple[np.ndarray, np.ndarray]:
        center, axis = np.asarray(msg.turn_center, dtype=float), np.asarray(msg.turn_axis, dtype=float)
        if not (np.all(np.isfinite(center)) and np.all(np.isfinite(axis)) and np.isfinite(msg.turn_angle)):
            raise BadRequest("the turn's centre, axis or angle is not finite")
        if np.linalg.norm(axis) < 1e-9:
            raise BadRequest("the turn axis is zero: give the direction to turn about")
        if msg.kind == "turn" and msg.turn_angle == 0.0:
            raise BadRequest("a turn of 0 degrees: give the angle to turn")
        if abs(msg.turn_angle) > 2.0 * np.pi:
            raise BadRequest(f"a turn of {np.degrees(msg.turn_angle):.0f} degrees is more than one revolution; "
                             "turn in parts, regrasping between them")
        return center, axis / np.linalg.norm(axis)

    def _passage(self, msg: planner_request_t, q: np.ndarray) -> PassagePlan:
        """Footsteps through the opening of frame_pose[0] (x y z qw qx qy qz,
        half width) to the goal, the robot in its posture now, min_distance
        from the boxes."""
        if not self.robot.stands_on_feet:
            raise BadRequest(f"passage: {self.robot.name} does not walk")
        if msg.num_frames != 1:
            raise BadRequest(f"a passage crosses one opening: give its frame (frame_pose[0]), not {msg.num_frames}")
        row = np.asarray(msg.frame_pose[0], dtype=float)
        if not np.all(np.isfinite(row)) or np.linalg.norm(row[3:7]) < 1e-9 or not row[7] > 0.0:
            raise BadRequest("the opening's frame must be finite, its quaternion non-zero and its half width > 0")
        if not msg.min_distance > 0.0:
            raise BadRequest("min_distance must be positive for a passage")
        if not np.all(np.isfinite([*msg.goal_position[:2], msg.goal_yaw])):
            raise BadRequest("the walking goal is not finite")
        w, x, y, z = row[3:7] / np.linalg.norm(row[3:7])
        opening = Opening(RigidTransform(Quaternion(w, x, y, z), row[:3]), float(row[7]))
        planner = PassagePlanner(self.robot, self._boxes(msg))
        return plan_passage(planner, q, opening, np.asarray(msg.goal_position[:2], dtype=float), float(msg.goal_yaw),
                            self.robot.balance.steps, float(msg.min_distance))

    @staticmethod
    def _boxes(msg: planner_request_t) -> list[BoxObstacle]:
        """The request's boxes, refusing malformed ones by number."""
        boxes = []
        for k in range(msg.num_boxes):
            pose, size = np.asarray(msg.box_pose[k], dtype=float), np.asarray(msg.box_size[k], dtype=float)
            if not (np.all(np.isfinite(pose)) and np.all(np.isfinite(size)) and np.all(size > 0)):
                raise BadRequest(f"box {k} has a non-finite pose or a non-positive size")
            if np.linalg.norm(pose[3:]) < 1e-9:
                raise BadRequest(f"box {k}'s quaternion is zero: give its orientation as w, x, y, z "
                                 "(1, 0, 0, 0 for none)")
            w, x, y, z = pose[3:] / np.linalg.norm(pose[3:])
            boxes.append(BoxObstacle(f"box_{k}", RigidTransform(Quaternion(w, x, y, z), pose[:3]), tuple(size)))
        return boxes

    def _collision_reach(self, msg: planner_request_t, q: np.ndarray, X: RigidTransform) -> JointPlan:
        boxes = self._boxes(msg)
        if not msg.min_distance > 0.0:
            raise BadRequest("min_distance must be positive for a collision-aware reach")
        reach = CollisionReach(self.robot, boxes, min_distance=msg.min_distance)
        arm_plan, worst = reach.reach(q, msg.side, X)
        # Report it like the other plans: one check for the clearance, one for the goal.
        plant = reach.plant
        q_end = q.copy()
        for name, value in zip(arm_plan.joint_names, arm_plan.positions[-1]):
            q_end[plant.GetJointByName(name).position_start()] = value
        reach.plant.SetPositions(reach.plant_context, q_end)
        frame = self.robot.hands[msg.side].grasp_frame
        miss = float(np.linalg.norm(plant.GetFrameByName(frame).CalcPoseInWorld(reach.plant_context).translation()
                                    - X.translation()))
        arm_plan.reports = [_Report([ConstraintCheck("minimum distance", max(0.0, msg.min_distance - worst),
                                                     1e-3, "m"),
                                     ConstraintCheck(f"{msg.side} hand position", miss, 0.005, "m")])]
        return arm_plan

    def _footsteps(self, msg: planner_request_t, q: np.ndarray) -> tuple[list[Footstep], int]:
        """The steps, and how many more reach the goal past them (surface plans with max_steps)."""
        if not self.robot.stands_on_feet:
            why = [*(["has no feet"] if not self.robot.feet else []),
                   *(["its base is fixed to the world"] if not self.robot.floating_base else [])]
            raise BadRequest(f"footsteps: {self.robot.name} {' and '.join(why)}, so it does not walk; move it with "
                             "reach, posture and ik requests")
        plant, ctx = self.ik.plant, self.ik.context
        plant.SetPositions(ctx, q)
        soles = {side: plant.GetFrameByName(f.sole_frame).CalcPoseInWorld(ctx)
                 for side, f in self.robot.feet.items()}
        if msg.pattern:
            pattern = self.patterns.get(msg.pattern)
            if pattern is None:
                raise BadRequest(f"no footstep pattern '{msg.pattern}'; the robot has: "
                                 f"{', '.join(self.patterns) or 'none'}")
            try:
                surfaces = [Surface.from_row(row) for row in msg.frame_pose]
            except ValueError as e:
                raise BadRequest(str(e)) from None
            return plan_pattern(soles, surfaces, pattern, self.robot.balance.steps), 0
        if not np.all(np.isfinite([*msg.goal_position[:2], msg.goal_yaw])):
            raise BadRequest("the walking goal is not finite")
        goal = np.asarray(msg.goal_position[:2], dtype=float)
        if msg.num_surfaces > 0:
            tops = self._support_tops(msg)
            return plan_on_surfaces(soles, tops, goal, msg.goal_yaw, self.robot.balance.steps, self._sole_outline(),
                                    ground_z=msg.ground_z if msg.ground_allowed else None, max_steps=msg.max_steps)
        return plan_footsteps(soles, goal, msg.goal_yaw, self.robot.balance.steps), 0

    @staticmethod
    def _support_tops(msg: planner_request_t) -> list[SupportTop]:
        """The request's support surfaces, refusing malformed rows by number."""
        tops = []
        for k in range(msg.num_surfaces):
            try:
                tops.append(SupportTop.from_rows(msg.surface_pose[k], msg.surface_size[k]))
            except ValueError as e:
                raise BadRequest(f"support surface {k}: {e}") from None
        if msg.ground_allowed and not np.isfinite(msg.ground_z):
            raise BadRequest(f"ground_z {msg.ground_z} is not finite: give the ground's height, or do not allow "
                             "the ground")
        if msg.max_steps < 0:
            raise BadRequest(f"max_steps must be >= 0 (0: all the way to the goal), got {msg.max_steps}")
        return tops

    def _sole_outline(self) -> np.ndarray:
        """Both feet's sole corners in their sole frames (computed once)."""
        if self._sole_points is None:
            self._sole_points = sole_points_in_sole_frames(self.ik.plant, self.ik.context, self.robot.feet)
        return self._sole_points

    @property
    def pending(self) -> int:
        """Requests received and not yet answered."""
        return self._queue.qsize()

    # --- the loop --------------------------------------------------------------
    def process_one(self, timeout: float) -> bool:
        """Answers one queued request; False when none came within timeout."""
        try:
            msg = self._queue.get(timeout=timeout)
        except queue.Empty:
            return False
        response = self.plan(msg)
        response.client_id, response.request_id = msg.client_id, msg.request_id  # whoever made it, it goes back
        self._publish(response)
        return True

    def _publish(self, response: planner_response_t) -> None:
        """Sends a response; one that does not encode goes as an error instead."""
        response.utime = int(time.time() * 1e6)
        try:
            data = response.encode()
        except Exception as e:  # noqa: BLE001 - a plan the encoder refuses is the planner's bug, not the sender's
            _log.exception("could not encode the response to request %d", response.request_id)
            error = planner_response_t()
            error.client_id, error.request_id, error.kind, error.utime = (
                response.client_id, response.request_id, response.kind, response.utime)
            error.error = (f"the planner made a response it cannot send ({type(e).__name__}: {e}); "
                           "send the request again, and report it with the planner's log if it recurs")
            data = error.encode()
        with self._count_lock:
            self.answered += 1  # counted before it can arrive, so a reader never sees fewer
        self.handle.publish(self.robot.channels.planner_response, data)

    def serve(self, stop: threading.Event) -> None:
        """Runs until stop is set: LCM on this thread, planning on a worker."""
        worker = threading.Thread(target=self.answer_requests, args=(stop,), daemon=True)
        worker.start()
        while not stop.is_set():
            try:
                self.handle.handle_timeout(50)
            except OSError:  # a signal interrupted the wait (EINTR); the loop checks stop
                continue
        worker.join(timeout=10)

    def answer_requests(self, stop: threading.Event) -> None:
        """Answers queued requests, in turn, until stop is set: serve's worker,
        and the planner of a rig whose LCM another thread pumps (in-process
        systems, tests)."""
        while not stop.is_set():
            try:
                self.process_one(0.1)
            except Exception:  # noqa: BLE001 - publishing failed (the LCM socket); the next request may pass
                _log.exception("the planner could not send a response; it goes on with the next request")


__all__ = ["BadRequest", "PlannerService"]
