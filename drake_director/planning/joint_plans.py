"""Joint-space plans the robot can execute: reaches and posture goals.

A reach interpolates the hand from where it is to the goal (position along
a line, orientation along the shortest rotation) and solves the IK at each
knot, seeded with the previous one, so the arm moves smoothly; the knots are
timed so that no joint exceeds a fraction of its velocity limit. Every plan
carries the IK reports of its knots, the feasibility the operator approves.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform
from pydrake.trajectories import PiecewisePolynomial, PiecewiseQuaternionSlerp

from drake_director.control.commands import HandPush
from drake_director.robot.joint_map import joints_between
from drake_director.comms.lcmtypes import joint_trajectory_t
from drake_director.planning.constraints import HandGoal, IkRequest
from drake_director.planning.hand_paths import arc_poses, solve_hand_path
from drake_director.planning.ik import ConstraintCheck, IkResult, IkSolver
from drake_director.config.typed_yaml import ConfigError, load_yaml_file


MAX_KNOT_STEP = 1.0
"""rad: the most any joint may move between a reach's knots (farther, the arm has jumped to another branch)."""
MIN_PUSH = 0.1
"""m: a push the arm cannot carry this far (or all the way, if shorter) is out of reach."""
HELD_STILL = 1e-3
"""A joint a plan moves less than this [rad] is one it leaves where it is."""
TURN_GUARD = 0.02
"""m: a turn with a force limit stops once the hand lags this far behind
its path (a door swung freely lags under 5 mm)."""
HELD_ANGLE = 0.03
"""rad: how far a push that holds the hand's orientation may turn it along its path."""
SELF_CLEARANCE = 0.01
"""m: the least a reach may leave between two of the robot's links that
were further apart at its start (the planner's collision model). Measured:
a plug carried across the body by the right hand, the straight reach's
forearm planned 3.8 cm into the pelvis, and the robot knocked over."""


@dataclass
class JointPlan:
    joint_names: list[str]
    times: np.ndarray
    positions: np.ndarray
    """knots x joints"""
    reports: list[IkResult] = field(default_factory=list)
    push: HandPush | None = None
    """Set for a push: the controller holds that arm compliant along it."""
    note: str = ""
    """What the operator should know of the plan beyond its feasibility (a push cut short)."""

    @property
    def feasible(self) -> bool:
        return all(r.feasible for r in self.reports)

    def summary(self) -> str:
        bad = [k for k, r in enumerate(self.reports) if not r.feasible]
        if not bad:
            note = f"; {self.note}" if self.note else ""
            return f"feasible: {len(self.times)} knots over {self.times[-1]:.1f} s{note}"
        return f"infeasible at knot(s) {bad}: {self.reports[bad[0]].summary()}"

    def moving_only(self, still: float = HELD_STILL, keep=()) -> "JointPlan":
        """The plan of the joints it moves (more than ``still`` rad) and of
        those in ``keep`` (a posture's own): the others stay under the balance
        controller (measured: a posture plan that named the standing legs,
        unchanged, while the arms folded made the balance QP infeasible; the
        arms alone fold fine). All of them when none moves."""
        moving = (np.ptp(self.positions, axis=0) > still) | np.isin(self.joint_names, list(keep))
        if not moving.any():
            return self
        names = [n for n, m in zip(self.joint_names, moving) if m]
        return JointPlan(names, self.times, self.positions[:, moving], self.reports, self.push, self.note)

    def to_message(self, plan_id: int) -> joint_trajectory_t:
        msg = joint_trajectory_t()
        msg.plan_id = plan_id
        msg.num_joints = len(self.joint_names)
        msg.joint_name = list(self.joint_names)
        msg.num_knots = len(self.times)
        msg.times = [float(t) for t in self.times]
        msg.positions = [[float(x) for x in row] for row in self.positions]
        if self.push is not None:
            msg.push_side = self.push.side
            msg.push_direction = [float(x) for x in self.push.direction]
            msg.push_force = float(self.push.force)
            msg.push_guard = float(self.push.guard)
            msg.push_hold_orientation = bool(self.push.hold_orientation)
        return msg


def _largest_step(q_start: np.ndarray, knots: list[np.ndarray], joints) -> float:
    """The largest move of any of ``joints`` (q indices) between consecutive knots (from q_start)."""
    qs = np.array([q_start, *knots])[:, list(joints)]
    return float(np.max(np.abs(np.diff(qs, axis=0)))) if len(qs) > 1 else 0.0


def _time_knots(qs: np.ndarray, velocity_limit: np.ndarray, speed_fraction: float,
                min_segment: float) -> np.ndarray:
    times = [0.0]
    for a, b in zip(qs[:-1], qs[1:]):
        dt = np.max(np.abs(b - a) / (speed_fraction * velocity_limit))
        # A cubic through the knots peaks at ~1.5x the mean segment speed.
        times.append(times[-1] + max(min_segment, 1.5 * dt))
    return np.array(times)


class PlanningFailed(ValueError):
    """No plan meets the request; the message says which part broke and why."""


class OutOfReach(PlanningFailed):
    """The request is sound but the arm cannot carry it out from here (a turn
    longer than its range): a shorter one, or another stance, may do."""


TURN_STEP = np.radians(10.0)
"""A turn's knots are at most this far apart about its axis,"""
TURN_ARC = 0.04
"""and the hand's at most this far [m] along its arc (a door swung about its hinge, the hand 0.8 m out)."""


def turn_knots(X_WG: RigidTransform, center, axis, angle: float) -> int:
    """How many knots a turn of the grasp frame X_WG about the axis takes."""
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    r = np.asarray(X_WG.translation()) - np.asarray(center, dtype=float)
    radius = float(np.linalg.norm(r - (r @ axis) * axis))
    return max(2, int(np.ceil(abs(angle) / TURN_STEP)), int(np.ceil(abs(angle) * radius / TURN_ARC)))


class JointPlanner:
    """Plans for the robot's joints. With the feet fixed and the pelvis
    held (a fixed base), the legs are the balance controller's to move (it
    keeps the CoM over the feet), so such plans leave them out; a plan with
    any other base mode (crouching, leaning) carries them, and the
    controller then follows the pelvis and CoM that posture implies. A
    robot that does not stand on feet has no legs: its plans carry every
    joint but those excluded, with its base held (the only mode of a fixed
    base) and no balance. ``exclude`` names joints that are not the controller's either (the
    grippers)."""

    def __init__(self, solver: IkSolver, *, exclude: set[str] | frozenset = frozenset()):
        self.ik = solver
        robot = solver.robot
        legs = {j for f in robot.feet.values() for j in joints_between(solver.plant, robot.base_link, f.link)}
        self.body_joint_names = [n for n in robot.joint_names if n not in exclude]
        self.joint_names = [n for n in self.body_joint_names if n not in legs]
        self._q_index = self._indices(self.joint_names)
        self._self_model = None

    def self_model(self):
        """The robot's collision model with nothing around it (built on first use: a second plant)."""
        if self._self_model is None:
            from drake_director.planning.collision import CollisionReach

            self._self_model = CollisionReach(self.ik.robot, [], min_distance=2 * SELF_CLEARANCE)
        return self._self_model

    def self_clearance(self, q_start: np.ndarray, plan: JointPlan, samples: int = 40,
                       side: str | None = None) -> tuple[float, str, float]:
        """The smallest distance between two of the robot's links along
        ``plan`` as the controller interpolates it (with ``side``, only
        distances from the links of that arm), between which links ("a|b"),
        and when [s]."""
        model = self.self_model()
        involving = model.arm_bodies(side) if side else None
        q = self._normalized(q_start)
        index = [model.plant.GetJointByName(n).position_start() for n in plan.joint_names]
        trajectory = PiecewisePolynomial.CubicShapePreserving(plan.times, plan.positions.T, True)
        worst = (np.inf, "", 0.0)
        for t in np.linspace(plan.times[0], plan.times[-1], samples):
            q[index] = trajectory.value(t).ravel()
            distance, pair = model.closest(q, max_distance=0.1, involving=involving)
            if distance < worst[0]:
                worst = (distance, pair, float(t))
        return worst

    def _normalized(self, q: np.ndarray) -> np.ndarray:
        q = np.array(q, dtype=float)
        if self.ik.robot.floating_base:
            q[:4] /= np.linalg.norm(q[:4])
        return q

    def _clash(self, q_now: np.ndarray, side: str, plan: JointPlan) -> tuple[float, str, float] | None:
        """Where ``plan`` brings a link of the reaching arm closer to another
        of the robot's than SELF_CLEARANCE and than they were at its start:
        the distance, the links ("a|b") and when; None where it does not."""
        model = self.self_model()
        start, _ = model.closest(self._normalized(q_now), max_distance=0.1, involving=model.arm_bodies(side))
        worst = self.self_clearance(q_now, plan, side=side)
        return worst if worst[0] < min(SELF_CLEARANCE, start - 1e-3) else None

    def _around(self, q_now: np.ndarray, side: str, X_goal: RigidTransform, angle_tolerance: float):
        """The arm alone to X_goal around the robot's own links
        (CollisionReach): its knots (whole q) and their report, or None."""
        around, closest = self.self_model().reach(self._normalized(q_now), side, X_goal,
                                                  angle_tolerance=angle_tolerance)
        if not around.collision_free:
            return None
        knots = []
        for row in around.positions[1:]:
            q = np.array(q_now, dtype=float)
            for name, value in zip(around.joint_names, row):
                q[self.ik.q_index(name)] = value
            knots.append(q)
        X = self.ik.frame_pose(knots[-1], self.ik.robot.hands[side].grasp_frame)
        miss = float(np.linalg.norm(X.translation() - X_goal.translation()))
        turn = float((X_goal.rotation().inverse() @ X.rotation()).ToAngleAxis().angle())
        checks = [ConstraintCheck("self clearance", max(0.0, SELF_CLEARANCE - closest), 1e-3, "m"),
                  ConstraintCheck(f"{side} hand position", miss, 0.005, "m"),
                  ConstraintCheck(f"{side} hand orientation", turn, angle_tolerance + 1e-3, "rad")]
        report = IkResult(knots[-1], all(c.satisfied for c in checks), checks, "arm around the robot")
        return (knots, [report]) if report.feasible else None

    def _clear_of_itself(self, q_now: np.ndarray, side: str, plan: JointPlan, around, timing) -> JointPlan:
        """``plan``, or where it passes a link of the robot through another
        the plan ``around()`` gives (the arm led around the robot), or,
        failing that, ``plan`` with the clearance as a violated check."""
        if not plan.feasible or (clash := self._clash(q_now, side, plan)) is None:
            return plan
        worst, pair, when = clash
        if (detour := around()) is not None:
            other = self._plan(np.array(q_now, dtype=float), *detour, *timing)
            if other.feasible and self._clash(q_now, side, other) is None:
                a, b = pair.split("|")
                other.note = (f"the straight reach brought {a} and {b} to {100 * worst:+.1f} cm: the arm goes "
                              "around the robot instead")
                return other
        last = plan.reports[-1]
        plan.reports[-1] = dataclasses.replace(last, feasible=False, checks=[
            *last.checks, ConstraintCheck(f"self clearance ({pair} at {when:.1f} s)", SELF_CLEARANCE - worst,
                                          0.0, "m")])
        return plan

    def _indices(self, names: list[str]) -> np.ndarray:
        return np.array([self.ik.q_index(n) for n in names], dtype=int)

    def velocity_limits(self, names: list[str] | None = None) -> np.ndarray:
        """The joints' speed limits [rad/s] (default: the planned joints'); plans move at a fraction of them."""
        names = self.joint_names if names is None else names
        return np.array([self.ik.plant.GetJointByName(n).velocity_upper_limits()[0] for n in names])

    def _plan(self, q_start: np.ndarray, knots: list[np.ndarray], reports, speed_fraction, min_segment,
              base: str = "fixed"):
        names = self.joint_names if base == "fixed" else self.body_joint_names
        index = self._indices(names)
        # From where the robot is, inside its limits: a joint pressed against its stop reads a hair past it
        # in the sim, and the controller refuses a plan outside them (a wrist turned to its stop: measured).
        lower, upper = self.ik.plant.GetPositionLowerLimits(), self.ik.plant.GetPositionUpperLimits()
        qs = np.array([np.clip(q_start[index], lower[index], upper[index])] + [k[index] for k in knots])
        times = _time_knots(qs, self.velocity_limits(names), speed_fraction, min_segment)
        return JointPlan(names, times, qs, reports)

    def reach(self, q_now: np.ndarray, side: str, X_goal: RigidTransform, *, knots: int = 5,
              base="fixed", back="free", position_tolerance: float = 0.005, angle_tolerance: float = 0.02,
              speed_fraction: float = 0.2, min_segment: float = 0.3) -> JointPlan:
        """The hand's grasp frame from where it is to X_goal (``back`` fixed:
        the torso stays, e.g. going in to a grasp chosen with the arm alone)."""
        out, reports = self._reach_knots(q_now, side, X_goal, knots, base, back, position_tolerance,
                                         angle_tolerance)
        plan = self._plan(np.array(q_now, dtype=float), out, reports, speed_fraction, min_segment, base)
        return self._clear_of_itself(q_now, side, plan, lambda: self._around(q_now, side, X_goal, angle_tolerance),
                                     (speed_fraction, min_segment))

    def retract(self, q_now: np.ndarray, side: str, X_goal: RigidTransform) -> JointPlan:
        """The hand's grasp frame straight back to X_goal, base and back
        fixed (an open hand backing out of a grasp). Where the straight line
        would swing the arm to another branch, a short move in joint space
        to the goal instead, if no joint moves more than MAX_KNOT_STEP on it
        (measured: a valve trial's retract jumped 3.2 rad between knots)."""
        out, reports = self._reach_knots(q_now, side, X_goal, 5, "fixed", "fixed", 0.005, 0.02, curved_ok=True,
                                         curved_step=MAX_KNOT_STEP)
        note = ""
        if not all(r.feasible for r in reports) and (dragged := self._dragged_line(q_now, side, X_goal, 5)):
            # Both jumped (measured: a valve trial's wrist 3.2 rad after a full turn): the line followed by
            # the drag's differential IK instead, small steps from where the arm is, so it keeps its branch,
            # as far as the arm reaches (there: 11 of 12 cm, 1.9 cm off the line, the shoulder at its limit).
            out, reports, reached = dragged
            distance = float(np.linalg.norm(X_goal.translation() - self.ik.frame_pose(
                q_now, self.ik.robot.hands[side].grasp_frame).translation()))
            if reached < distance - 0.005:
                note = f"backs out {100 * reached:.0f} of {100 * distance:.0f} cm: as far as the arm reaches"
        plan = self._plan(np.array(q_now, dtype=float), out, reports, 0.2, 0.3, "fixed")
        plan.note = note or plan.note
        return plan

    def _dragged_line(self, q_now: np.ndarray, side: str, X_goal: RigidTransform, knots: int, *,
                      min_fraction: float = 2 / 3, off_line: float = 0.025, angle_tolerance: float = 0.1):
        """Knots along the straight line to X_goal by differential IK of the
        arm alone (planning/drag.ArmDrag, limits respected, 20 sub-steps a
        knot), so no knot can leave the arm's branch, and how far along the
        line the hand got [m]. None when it got less than ``min_fraction`` of
        the way, or strayed ``off_line`` from it or ``angle_tolerance`` off
        the goal's orientation."""
        from drake_director.planning.drag import ArmDrag

        drag = ArmDrag(self.ik, side, iterations=3)
        frame = self.ik.robot.hands[side].grasp_frame
        X0 = self.ik.frame_pose(q_now, frame)
        line = X_goal.translation() - X0.translation()
        length = float(np.linalg.norm(line))
        if length < 1e-6:
            return None
        u = line / length
        slerp = PiecewiseQuaternionSlerp([0.0, 1.0], [X0.rotation(), X_goal.rotation()])
        q, out = np.array(q_now, dtype=float), []
        for s in np.linspace(0.0, 1.0, 20 * knots + 1)[1:]:
            q, _ = drag.update(q, RigidTransform(slerp.orientation(s), X0.translation() + s * line))
            out.append(q.copy())
        X = self.ik.frame_pose(q, frame)
        moved = X.translation() - X0.translation()
        reached = float(moved @ u)
        stray = float(np.linalg.norm(moved - reached * u))
        angle = float((X_goal.rotation().inverse() @ X.rotation()).ToAngleAxis().angle())
        if reached < min_fraction * length or stray > off_line or angle > angle_tolerance:
            return None
        checks = [ConstraintCheck("hand off the line (differential IK)", stray, off_line, "m"),
                  ConstraintCheck("hand orientation (differential IK)", angle, angle_tolerance, "rad")]
        knots_q = out[19::20]
        return knots_q, [IkResult(k, True, checks, "differential IK") for k in knots_q], reached

    def _reach_knots(self, q_now, side, X_goal, knots, base, back, position_tolerance, angle_tolerance,
                     curved_ok: bool = False, curved_step: float = np.inf):
        """The knots of a straight reach. A knot the IK solved from a random
        restart may sit on another branch of the arm (measured: a door
        reach's wrist swinging 2.7 rad between knots, the arm flailing and
        the robot knocked over): then every knot is solved again on from
        the last alone. If the arm still jumps more than MAX_KNOT_STEP, a
        ``curved_ok`` reach (to a pregrasp: the hand's path there need not be
        straight) goes to the goal in joint space (no joint moving more than
        ``curved_step`` on the way); any other says so as a violated check."""
        joints = self.ik.joint_q_indices
        passes = [self._reach_pass(q_now, side, X_goal, knots, base, back, position_tolerance, angle_tolerance)]
        if _largest_step(q_now, passes[0][0], joints) > MAX_KNOT_STEP:
            passes.append(self._reach_pass(q_now, side, X_goal, knots, base, back, position_tolerance,
                                           angle_tolerance, restarts=0))
        for out, reports in passes:
            if all(r.feasible for r in reports) and _largest_step(q_now, out, joints) <= MAX_KNOT_STEP:
                return out, reports
        if curved_ok:
            request = self.ik.request(np.array(q_now, dtype=float), base=base, back=back, hands={
                side: HandGoal("pose", X_goal, position_tolerance, angle_tolerance)}, com_margin=self._com_margin(base))
            result = self.ik.solve(request)
            if result.feasible and _largest_step(q_now, [result.q], joints) <= curved_step:
                return [result.q], [result]
        out, reports = passes[0]
        step = _largest_step(q_now, out, joints)
        if step > MAX_KNOT_STEP:
            last = reports[-1]
            reports[-1] = dataclasses.replace(last, feasible=False, checks=[
                *last.checks, ConstraintCheck("joint step between knots", step, MAX_KNOT_STEP, "rad")])
        return out, reports

    def _reach_pass(self, q_now, side, X_goal, knots, base, back, position_tolerance, angle_tolerance,
                    restarts: int | None = None):
        frame = self.ik.robot.hands[side].grasp_frame
        X0 = self.ik.frame_pose(q_now, frame)
        slerp = PiecewiseQuaternionSlerp([0.0, 1.0], [X0.rotation(), X_goal.rotation()])
        seed = np.array(q_now, dtype=float)
        out, reports = [], []
        for s in np.linspace(0.0, 1.0, knots + 1)[1:]:
            p = (1 - s) * X0.translation() + s * X_goal.translation()
            X = RigidTransform(slerp.orientation(s), p)
            request = self.ik.request(seed, base=base, back=back, hands={
                side: HandGoal("pose", X, position_tolerance, angle_tolerance)}, com_margin=self._com_margin(base))
            if restarts is not None:
                request.restarts = restarts
            result = self.ik.solve(request)
            out.append(result.q)
            reports.append(result)
            seed = result.q
        return out, reports

    def _com_margin(self, base: str) -> float:
        """The CoM's margin in the support polygon for a plan with this base
        mode: more where the base moves, so the controller can balance it."""
        balance = self.ik.robot.balance
        return IkRequest.com_margin if base == "fixed" else balance.moving_base_com_margin

    def reach_via_pregrasp(self, q_now: np.ndarray, side: str, X_grasp: RigidTransform, *,
                           standoff: float = 0.1, knots: int = 5, approach_knots: int = 4, base="fixed",
                           back="free", position_tolerance: float = 0.005, angle_tolerance: float = 0.02,
                           speed_fraction: float = 0.2, min_segment: float = 0.3) -> JointPlan:
        """To a pregrasp ``standoff`` back from X_grasp along the approach axis
        (the grasp frame's +y, out of the palm), then straight in to X_grasp
        (to the pregrasp in joint space if the arm cannot follow a line there
        without jumping branches: _reach_knots)."""
        approach = X_grasp.rotation().col(1)
        X_pre = RigidTransform(X_grasp.rotation(), X_grasp.translation() - standoff * approach)
        tolerances = (position_tolerance, angle_tolerance)
        first, first_reports = self._reach_knots(q_now, side, X_pre, knots, base, back, *tolerances, curved_ok=True)
        second, second_reports = self._reach_knots(first[-1], side, X_grasp, approach_knots, base, back,
                                                   *tolerances)
        plan = self._plan(np.array(q_now, dtype=float), first + second, first_reports + second_reports,
                          speed_fraction, min_segment, base)

        def around():  # to the pregrasp around the robot, then straight in from there
            if (detour := self._around(q_now, side, X_pre, angle_tolerance)) is None:
                return None
            knots, reports = detour
            approach, approach_reports = self._reach_knots(knots[-1], side, X_grasp, approach_knots, "fixed",
                                                           "fixed", *tolerances)
            return knots + approach, reports + approach_reports

        return self._clear_of_itself(q_now, side, plan, around, (speed_fraction, min_segment))

    # --- turns (wheels, cranks) ---------------------------------------------------
    def _arm_only(self, q_seed: np.ndarray, side: str) -> IkRequest:
        """The arm of ``side`` alone: base and every other joint held, so the
        feet and the grasp stay where they are while the hand turns."""
        arm = set(self.ik.robot.arm_joints(side))
        others = [n for n in self.ik.robot.joint_names if n not in arm]
        return IkRequest(q_seed=q_seed, base="fixed", feet={}, joint_locks=others, balance=False)

    def _turn_path(self, q_start: np.ndarray, side: str, poses: list[RigidTransform], attempts: int,
                   what: str, *, position_tolerance: float = 0.003, angle_tolerance: float = 0.03):
        path = solve_hand_path(self.ik, q_start, side, poses, self._arm_only(q_start, side),
                               position_tolerance=position_tolerance, angle_tolerance=angle_tolerance,
                               attempts=attempts)
        if not path.ok:
            raise OutOfReach(f"{what}: {path.problem}. Stand closer to or more squarely in front of the "
                                 f"axis, use the other hand, or turn less")
        return path

    def turn(self, q_now: np.ndarray, side: str, center, axis, angle: float, *, speed_fraction: float = 0.1,
             min_segment: float = 0.8, force: float = 0.0) -> JointPlan:
        """The hand's grasp frame carried from where it is about the axis
        through ``center`` along ``axis`` by ``angle`` (rad, right-hand rule),
        the arm alone moving, every knot continuous with the one before.
        ``force`` > 0: a guarded turn (HandPush.guard, TURN_GUARD): the
        arm as stiff as any plan's (it holds a handle down), the controller
        balancing against up to ``force`` [N] along the turn's chord, and the
        plan stopping once the hand is held back (a door swung open by its
        handle, still latched: measured, the stiff arm pushed the robot over)."""
        if not np.isfinite(angle) or abs(angle) < 1e-6:
            raise PlanningFailed(f"a turn needs a non-zero finite angle, not {angle}")
        if not (np.isfinite(force) and force >= 0.0):
            raise PlanningFailed(f"a turn's force limit must be >= 0 N (0: none), not {force}")
        X0 = self.ik.frame_pose(q_now, self.ik.robot.hands[side].grasp_frame)
        poses = [X0, *arc_poses(X0, center, axis, angle, turn_knots(X0, center, axis, angle))]
        path = self._turn_path(np.array(q_now, dtype=float), side, poses, 1,
                               f"the {side} hand cannot turn {np.degrees(angle):.0f} degrees from here")
        plan = self._plan(np.array(q_now, dtype=float), path.q[1:], path.reports[1:], speed_fraction, min_segment)
        if force > 0.0:
            chord = poses[-1].translation() - X0.translation()
            try:
                plan.push = HandPush.checked(side, chord, force, guard=TURN_GUARD)
            except ValueError as e:
                raise PlanningFailed(f"a turn with a force limit must move the hand: {e}") from None
        return plan

    def push(self, q_now: np.ndarray, side: str, direction, distance: float, force: float, *,
             speed: float = 0.15, spacing: float = 0.03, angle_tolerance: float = 0.25,
             guard: float = 0.0, hold_orientation: bool = False) -> JointPlan:
        """The hand's grasp frame from where it is along ``direction``
        (world) by ``distance`` [m] in a straight line at ``speed`` [m/s],
        its orientation kept to ``angle_tolerance`` (a palm pushes as well
        turned a little; held exactly, the arm's reach is 5 cm shorter), the arm alone
        moving: a push with at most ``force`` [N] (the controller holds
        the arm compliant along it). Where the arm's reach ends first, the
        push ends there (at least MIN_PUSH; its summary says so). ``guard`` >
        0: a guarded move instead (HandPush.guard: the arm stiff, holding the
        hand's orientation, as an insertion with an object in hand needs).
        ``hold_orientation``: the hand's orientation kept exactly on the path
        (to HELD_ANGLE) and held by the controller (HandPush.hold_orientation:
        an object in hand pulled or pushed in along a line)."""
        if hold_orientation:
            angle_tolerance = min(angle_tolerance, HELD_ANGLE)
        try:
            push = HandPush.checked(side, direction, force, guard, hold_orientation)
        except ValueError as e:
            raise PlanningFailed(str(e)) from None
        if not (np.isfinite(distance) and 0.0 < distance <= 1.0):
            raise PlanningFailed(f"a push goes 0 to 1 m, not {distance} m")
        if not (np.isfinite(speed) and speed > 0.0):
            raise PlanningFailed(f"a push's speed must be > 0 m/s, not {speed}")
        q0 = np.array(q_now, dtype=float)
        X0 = self.ik.frame_pose(q0, self.ik.robot.hands[side].grasp_frame)
        knots = max(2, int(np.ceil(distance / spacing)))
        poses = [X0, *(RigidTransform(X0.rotation(), X0.translation() + (k / knots) * distance * push.direction)
                       for k in range(1, knots + 1))]
        path = solve_hand_path(self.ik, q0, side, poses, self._arm_only(q0, side), position_tolerance=0.003,
                               angle_tolerance=angle_tolerance, attempts=1)
        reached = len(poses) - 1 if path.ok else len(path.q) - 2  # the knots the arm carried the hand to
        if reached * distance / knots < min(MIN_PUSH, distance):
            raise OutOfReach(f"the {side} hand cannot push {100 * distance:.0f} cm along "
                             f"{np.round(push.direction, 2).tolist()} from here: {path.problem}. Stand closer, "
                             "or push with the other hand")
        plan = self._plan(q0, path.q[1:reached + 1], path.reports[1:reached + 1], 1.0, distance / knots / speed)
        # Evenly timed: the hand moves at the push's speed (no joint faster than the plan's limit allows).
        limit = self.velocity_limits(plan.joint_names) * 0.5
        steps = np.max(np.abs(np.diff(plan.positions, axis=0)) / limit, axis=1)
        plan.times = np.concatenate([[0.0], np.cumsum(np.maximum(distance / knots / speed, steps))])
        plan.push = push
        if reached < knots:  # as far as the arm reaches
            plan.note = f"pushes {100 * reached * distance / knots:.0f} of {100 * distance:.0f} cm: as far as the arm reaches"
        return plan

    def reach_for_turn(self, q_now: np.ndarray, side: str, X_grasp: RigidTransform, center, axis,
                       angle: float, *, standoff: float, knots: int = 5, speed_fraction: float = 0.2,
                       min_segment: float = 0.3) -> JointPlan:
        """To the pregrasp ``standoff`` back from X_grasp, in the arm posture
        (the IK branch) from which going in to X_grasp and then turning by
        ``angle`` about the axis are feasible: the grasp and the whole turn are
        solved first, and the pregrasp is the one nearest that grasp posture.
        The hand moves along a line, its posture cost pulled toward it."""
        if not standoff > 0.0:
            raise PlanningFailed(f"a reach for a turn goes to a pregrasp: the standoff must be > 0, not {standoff}")
        knots = turn_knots(X_grasp, center, axis, angle)
        grasp_and_turn = [X_grasp, *arc_poses(X_grasp, center, axis, angle, knots)]
        q0 = np.array(q_now, dtype=float)
        path = self._turn_path(q0, side, grasp_and_turn, 6, f"no grasp posture of the {side} hand turns "
                               f"{np.degrees(angle):.0f} degrees")
        q_grasp = path.q[0]
        X_pre = RigidTransform(X_grasp.rotation(), X_grasp.translation() - standoff * X_grasp.rotation().col(1))
        # Seeded with the grasp posture first; random postures of the arm after.
        # Held looser than the grasp: the pregrasp is clear of the rim, and
        # the approach from it goes to the grasp exactly.
        pre = self._turn_path(q_grasp, side, [X_pre], 4, f"the {side} hand's pregrasp", position_tolerance=0.01,
                              angle_tolerance=0.1)
        q_pre = pre.q[0]
        arm = self.ik.robot.arm_joints(side)
        arm_q = np.array([self.ik.q_index(n) for n in arm])
        frame = self.ik.robot.hands[side].grasp_frame
        X0 = self.ik.frame_pose(q0, frame)
        slerp = PiecewiseQuaternionSlerp([0.0, 1.0], [X0.rotation(), X_pre.rotation()])
        out, reports, seed = [], [], q0
        for s in np.linspace(0.0, 1.0, knots + 1)[1:-1]:
            X = RigidTransform(slerp.orientation(s), (1 - s) * X0.translation() + s * X_pre.translation())
            toward = (1 - s) * q0[arm_q] + s * q_pre[arm_q]
            request = self._arm_only(seed, side)
            request.hands = {side: HandGoal("pose", X, 0.03, 0.2)}  # a via point: only the pregrasp is exact
            request.posture = dict(zip(arm, map(float, toward)))
            request.restarts = 0
            result = self.ik.solve(request)
            out.append(result.q)
            reports.append(result)
            seed = result.q
        out.append(q_pre)
        reports.append(pre.reports[0])
        return self._plan(q0, out, reports, speed_fraction, min_segment)

    def refine(self, plan: JointPlan, **kwargs) -> JointPlan:
        """``plan`` smoothed by trajectory optimization (see
        refine_with_trajectory_optimization) within this robot's limits."""
        plant = self.ik.plant
        index = self._indices(plan.joint_names)
        lower = plant.GetPositionLowerLimits()[index]
        upper = plant.GetPositionUpperLimits()[index]
        return refine_with_trajectory_optimization(plan, self.velocity_limits(plan.joint_names), lower, upper,
                                                   **kwargs)

    def solve(self, q_now: np.ndarray, request: IkRequest, *, speed_fraction: float = 0.2,
              min_segment: float = 0.5) -> JointPlan:
        """To the solution of a whole-body request (the teleop panel's), from
        q_now; a request that moves the base keeps at least the CoM margin
        the controller needs."""
        if request.base != "fixed" and request.balance:
            request = dataclasses.replace(request, com_margin=max(request.com_margin, self._com_margin(request.base)))
        result = self.ik.solve(request)
        return self._plan(np.array(q_now, dtype=float), [result.q], [result], speed_fraction, min_segment,
                          request.base)

    def posture(self, q_now: np.ndarray, targets: dict[str, float], *, speed_fraction: float = 0.2,
                min_segment: float = 0.5) -> JointPlan:
        """To a named posture: the targets as joint goals, the base held (and
        the feet fixed and the CoM balanced over them, for a robot on feet)."""
        result = self.ik.solve(self.ik.request(q_now, base="fixed", joint_targets=targets))
        plan = self._plan(np.array(q_now, dtype=float), [result.q], [result], speed_fraction, min_segment)
        return plan.moving_only(keep=targets)


def load_postures(path: str | Path, joint_names: list[str]) -> dict[str, dict[str, float]]:
    """A robot's posture library: name -> joint positions (robot-file names)."""
    data = load_yaml_file(path)
    if not isinstance(data, dict) or not isinstance(data.get("postures"), dict):
        raise ConfigError(path, "postures", "expected a mapping of posture names to joint positions")
    out = {}
    known = set(joint_names)
    for name, joints in data["postures"].items():
        if not isinstance(joints, dict):
            raise ConfigError(path, f"postures.{name}", "expected a mapping of joint names to positions")
        for joint, value in joints.items():
            if joint not in known:
                raise ConfigError(path, f"postures.{name}.{joint}", "is not a joint of the robot")
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
                raise ConfigError(path, f"postures.{name}.{joint}", f"expected a finite number, got {value!r}")
        out[name] = {j: float(v) for j, v in joints.items()}
    return out


def refine_with_trajectory_optimization(plan: JointPlan, velocity_limit: np.ndarray, lower: np.ndarray,
                                        upper: np.ndarray, *, speed_fraction: float = 0.2,
                                        acceleration: float = 1.5, knot_tolerance: float = 0.05,
                                        control_points: int = 12, samples: int = 25) -> JointPlan:
    """The per-knot plan as one smooth, time-optimal B-spline (Drake's
    KinematicTrajectoryOptimization): same start and end postures, passing
    within ``knot_tolerance`` rad of every knot (so the hand keeps the IK's
    path), at rest at both ends, no joint above ``speed_fraction`` of its
    velocity limit and none accelerating faster than ``acceleration``
    rad/s^2 (the balance controller's comfort). Returns the plan resampled at ``samples`` knots; on a
    solver failure, the original plan, unchanged."""
    from pydrake.planning import KinematicTrajectoryOptimization
    from pydrake.solvers import SnoptSolver
    from pydrake.trajectories import BsplineTrajectory, PiecewisePolynomial

    qs, times = np.asarray(plan.positions, dtype=float), np.asarray(plan.times, dtype=float)
    n = qs.shape[1]
    kto = KinematicTrajectoryOptimization(n, control_points, 4)
    prog = kto.get_mutable_prog()
    kto.AddDurationCost(1.0)
    kto.AddPathEnergyCost(1.0)  # smooth (a path-length cost is not, where joints rest)
    kto.AddPositionBounds(lower, upper)
    vmax = speed_fraction * np.asarray(velocity_limit, dtype=float)
    kto.AddVelocityBounds(-vmax, vmax)
    kto.AddAccelerationBounds(np.full(n, -acceleration), np.full(n, acceleration))
    kto.AddDurationConstraint(0.1, max(10.0, 2.0 * times[-1]))
    kto.AddPathPositionConstraint(qs[0], qs[0], 0.0)
    kto.AddPathPositionConstraint(qs[-1], qs[-1], 1.0)
    zero = np.zeros(n)
    kto.AddPathVelocityConstraint(zero, zero, 0.0)
    kto.AddPathVelocityConstraint(zero, zero, 1.0)
    s_knots = times / times[-1]
    for s, q in zip(s_knots[1:-1], qs[1:-1]):
        kto.AddPathPositionConstraint(q - knot_tolerance, q + knot_tolerance, float(s))
    # Start from the per-knot path itself.
    guess = PiecewisePolynomial.CubicShapePreserving(times, qs.T, zero_end_point_derivatives=True)
    s_guess = np.linspace(0.0, 1.0, control_points)
    points = [guess.value(s * times[-1]) for s in s_guess]
    kto.SetInitialGuess(BsplineTrajectory(_scaled_basis(control_points, times[-1]), points))
    result = SnoptSolver().Solve(prog)
    if not result.is_success():
        import logging
        logging.getLogger(__name__).warning("trajectory refinement failed: %s (SNOPT info %s)",
                                            result.get_solution_result(), result.get_solver_details().info)
        return plan
    trajectory = kto.ReconstructTrajectory(result)
    t = np.linspace(trajectory.start_time(), trajectory.end_time(), samples)
    positions = np.array([trajectory.value(x).ravel() for x in t])
    return JointPlan(plan.joint_names, t - t[0], positions, plan.reports)


def _scaled_basis(control_points: int, duration: float):
    from pydrake.math import BsplineBasis, KnotVectorType

    return BsplineBasis(4, control_points, KnotVectorType.kClampedUniform, 0.0, duration)
