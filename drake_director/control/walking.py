"""Walking from a footstep plan: checks, ZMP-planned CoM, swing-foot trajectories.

A footstep plan becomes a timeline of phases. Each step is a weight
transfer in double support (the ZMP moves onto the stance foot) followed by
a single-support swing of the other foot; after the last step the ZMP moves
between the feet and the robot settles. Drake's ZmpPlanner turns the ZMP
timeline into a CoM trajectory (with its acceleration as feed-forward for
the QP); swing feet follow smooth trajectories that clear the higher of
their start and goal by the step's swing height.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.planning import ZmpPlanner
from pydrake.trajectories import PiecewisePolynomial

from drake_director.control.commands import FootstepCommand
from drake_director.control.plans import PlanRefused
from drake_director.control.whole_body_qp import FootTarget
from drake_director.config.robot_config import StepLimits
from drake_director.robot.sole_frames import MAX_NORMAL_TILT, sole_rotation, yaw_and_normal


REFERENCE_SAMPLE = 0.01
"""Spacing [s] of the samples that the CoM and heading references are
interpolated through (cubic Hermite, value and rate: errors of nanometres),
so that a control tick evaluates one polynomial, not ZmpPlanner's
exponentials and four separate trajectories."""


CLIMB_HEIGHT = 0.05
"""A swing that rises (drops) more than this [m] climbs (StepLimits.max_climb_travel, drop_travel)."""
CLIMB_SHARE = 0.2
"""With the feet at two heights the CoM rides this share of the way from the
lower one toward the higher above its usual height (measured: at the lower
foot's height a 0.23 m stair folded the climbing leg until its shin struck
the next nosing)."""
TILTED_SURFACE = np.radians(5.0)
"""A foothold tilted more than this is on a tilted surface (StepLimits.max_tilted_travel)."""
TRAIL_RISE = 0.10
"""Stepping up, how far [m] above its usual height over the lifting foot
(still down) the CoM rises before that foot lifts; the rest it rises
during the swing. (Measured: risen fully over the higher stance foot
first, a 0.22 m stair's trailing leg straightened to its knee limit and
the robot lurched into the landing's riser.)"""
CLIMB_LEAN = 0.25
"""Forward pitch [rad] of the pelvis and torso on a plan that steps up: the
CoM goes over the higher foot with the hips kept back, so the climbing
leg's knee (and shin) stays behind the next stair's nosing."""
SWING_LIFT = 0.15
"""The share of a step's length a swinging foot travels while it rises to
its clearance height (and, mirrored, while it comes down to its hover)."""
TOE_OFF_PITCH = 0.35
"""How far [rad] a foot rolling onto its toes (Phase.toe_off) lifts its heel
over its weight transfer: a 0.23 m step down puts the trailing ankle past
its 1.0 rad limit with the foot flat (measured: the CoM held 6 cm behind
its plan, and the robot fell back once that foot lifted)."""
TOE_OFF_DROP = 0.17
"""The least drop [m] from the trailing foot's level foothold to the other
foot's for which it rolls onto its toes (a terrain block's 0.15 m is
stepped off flat; a running board's 0.18-0.24 m needs it)."""
PELVIC_DROP = 0.15
"""How far [rad] the pelvis rolls down toward a foot that steps down more
than PELVIC_DROP_DEPTH off a tilted top (Phase.pelvic_drop), its hip lower
by about 3 cm: a top rising toward its edge bends the stance ankle by its
tilt, so the stance leg cannot lower the body as far (measured: off a
block tilted 12 degrees toes-up, the stance ankle at its limit, the landing
leg straight and its foot 2-4 cm short of the ground; the robot toppled)."""
PELVIC_DROP_DEPTH = 0.10
TOE_OFF_TILTED_DROP = 0.12
"""As TOE_OFF_DROP, off a tilted top: one rising toward its edge has bent
the trailing ankle by its tilt already (measured: a 0.15 m drop off a
block tilted 12 degrees held that ankle at its limit through the weight
transfer)."""
DESCENT_SHARE = 0.5
"""Stepping down more than PELVIC_DROP_DEPTH off a top that rises toward
the stance foot's toe, the share of the descent the CoM makes during the
swing; the rest it makes in the weight transfer after, on both feet. The
rising top has bent the stance ankle by its tilt already, and lowered the
whole way on that one leg the ankle reaches its limit and the foot rocks
(measured on the valley fields' last row, tops 12-15 degrees toes-up:
with the whole descent in the swing 2 of 8 trials crossed, the stance
ankle at -0.99 of its -1.0 rad and the knee at 76 degrees; with half,
5 of 8)."""
TOUCHDOWN_HOVER = 0.03
"""How far [m] above its foothold (along the surface's normal) a swinging
foot arrives before it comes straight down: it lands where planned, not
dragged in late behind its trajectory, and misses the edge it stepped over."""


@dataclass
class Footstep:
    side: str
    X_WS: RigidTransform
    """Where the foot's sole frame lands: its heading, tilted to the
    surface's normal (sole_rotation)."""
    swing_height: float
    step_duration: float
    transfer_duration: float


@dataclass
class Phase:
    start: float
    end: float
    swing: str | None
    """The foot in the air, or None in double support."""
    swing_position: PiecewisePolynomial | None = None
    R_start: np.ndarray = field(default_factory=lambda: np.eye(3))
    """The swinging sole's orientation at lift-off and at touchdown (world)."""
    R_end: np.ndarray = field(default_factory=lambda: np.eye(3))
    step: int | None = None
    """The index of the footstep this swing takes (None: a put-down after a stop)."""
    leans: bool = False
    """Part of a step that climbs (its transfer or swing): the body leans
    forward (WalkingPlan.lean), easing in over the first such phase and out
    over the first one after."""
    toe_off: str | None = None
    """A weight transfer's foot that may roll onto its toes (the trailing
    foot on a ledge stepping down: flat, its ankle would reach its limit
    before the body is over the lower foot; BalanceReferences.toe_off)."""
    pelvic_drop: float = 0.0
    """A swing's roll [rad] of the pelvis about its heading, its hip lowered
    (PELVIC_DROP): eased in over the swing's first half, out over the
    weight transfer after it."""


@dataclass
class WalkingPlan:
    plan_id: int
    phases: list[Phase]
    com_xy: PiecewisePolynomial
    com_xy_dot: PiecewisePolynomial
    com_xy_ddot: PiecewisePolynomial
    com_z: PiecewisePolynomial
    yaw: PiecewisePolynomial
    """Heading of the pelvis: the mean of the feet's yaws."""
    X_FS: dict[str, RigidTransform]
    """Sole frame in the foot link frame, per side."""
    steps: list[Footstep]
    lean: float = 0.0
    """Forward pitch [rad] of the pelvis and torso over the phases that climb
    (Phase.leans; CLIMB_LEAN): not on the level strides before or after
    them, where a pitched pelvis leaves a long stride's legs straight
    (measured: knees at their limit, the robot fell ahead of its CoM plan)."""
    body: PiecewisePolynomial = field(init=False, repr=False)
    """CoM x, y, z and heading, interpolated (see REFERENCE_SAMPLE)."""
    _X_SF: dict = field(init=False, repr=False)
    """Foot link in sole frame, per side, as (R, p) arrays for swing_target."""

    def __post_init__(self):
        t0, t1 = self.phases[0].start, self.duration
        ts = np.linspace(t0, t1, max(2, int(np.ceil((t1 - t0) / REFERENCE_SAMPLE)) + 1))
        values = np.vstack([self.com_xy.vector_values(ts), self.com_z.vector_values(ts),
                            self.yaw.vector_values(ts)])
        rates = np.vstack([self.com_xy_dot.vector_values(ts), self.com_z.MakeDerivative(1).vector_values(ts),
                           self.yaw.MakeDerivative(1).vector_values(ts)])
        self.body = PiecewisePolynomial.CubicHermite(ts, values, rates)
        self._X_SF = {side: (X.inverse().rotation().matrix(), X.inverse().translation())
                      for side, X in self.X_FS.items()}

    def body_references(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """[CoM; heading] at t (held outside the plan), its rate and acceleration."""
        t = min(max(t, self.phases[0].start), self.duration)
        body = self.body
        return body.value(t).ravel(), body.EvalDerivative(t, 1).ravel(), body.EvalDerivative(t, 2).ravel()

    @property
    def duration(self) -> float:
        return self.phases[-1].end

    def lean_at(self, t: float) -> float:
        """The forward lean at t."""
        if self.lean == 0.0:
            return 0.0
        k = next((i for i, phase in enumerate(self.phases) if t < phase.end), len(self.phases) - 1)
        phase = self.phases[k]
        before = k > 0 and self.phases[k - 1].leans
        if phase.leans == before:
            return self.lean if before else 0.0
        u = min(max((t - phase.start) / (phase.end - phase.start), 0.0), 1.0)
        u = u * u * (3 - 2 * u)
        return self.lean * (u if phase.leans else 1.0 - u)

    def pelvis_roll_at(self, t: float) -> float:
        """The pelvis's roll about its heading at t (Phase.pelvic_drop)."""
        k = next((i for i, phase in enumerate(self.phases) if t < phase.end), len(self.phases) - 1)
        phase = self.phases[k]
        if phase.pelvic_drop != 0.0:
            u, roll, rising = (t - phase.start) / (0.5 * (phase.end - phase.start)), phase.pelvic_drop, True
        elif k > 0 and self.phases[k - 1].pelvic_drop != 0.0:
            u, roll, rising = (t - phase.start) / (phase.end - phase.start), self.phases[k - 1].pelvic_drop, False
        else:
            return 0.0
        u = min(max(u, 0.0), 1.0)
        u = u * u * (3 - 2 * u)
        return roll * (u if rising else 1.0 - u)

    def toe_pitch_at(self, phase: Phase, t: float) -> float:
        """The heel lift of phase's toe_off foot at t (eased in over the phase)."""
        if phase.toe_off is None:
            return 0.0
        u = min(max((t - phase.start) / (phase.end - phase.start), 0.0), 1.0)
        return TOE_OFF_PITCH * u * u * (3 - 2 * u)

    def phase_at(self, t: float) -> Phase:
        for phase in self.phases:
            if t < phase.end:
                return phase
        return self.phases[-1]

    def swing_target(self, phase: Phase, t: float) -> FootTarget:
        """Desired pose and motion of the swinging foot's link frame."""
        s = min(max(t, phase.start), phase.end)
        p = phase.swing_position.value(s).ravel()
        pd = phase.swing_position.EvalDerivative(s, 1).ravel()
        pdd = phase.swing_position.EvalDerivative(s, 2).ravel()
        T = phase.end - phase.start
        u = (s - phase.start) / T
        blend = u * u * (3 - 2 * u)
        blend_d = 6 * u * (1 - u) / T
        blend_dd = (6 - 12 * u) / (T * T)
        # The sole turns from its lift-off to its touchdown orientation about
        # one world axis (a slerp), eased in and out.
        axis, angle = phase_turn(phase)
        R_WS = (RotationMatrix(AngleAxis(blend * angle, axis)).matrix() @ phase.R_start) if angle > 0 else (
            phase.R_start)
        R_SF, p_SF = self._X_SF[phase.swing]
        # The foot origin is offset from the sole frame; its velocity follows
        # from the turn rate (small) and is neglected, the position gain fixes it.
        V = np.concatenate([blend_d * angle * axis, pd])
        A = np.concatenate([blend_dd * angle * axis, pdd])
        return FootTarget(R_WS @ R_SF, p + R_WS @ p_SF, V, A)


def swing_path(p0: np.ndarray, p1: np.ndarray, normal: np.ndarray, t: float, duration: float,
               swing_height: float) -> PiecewisePolynomial:
    """A swing from p0 to p1 (sole origins): up to clear the higher of the two
    by swing_height (straight up when it climbs), across, to TOUCHDOWN_HOVER over the foothold along its
    normal, then straight down, pressing lightly onto it."""
    top = max(p0[2], p1[2]) + swing_height
    T = duration
    # Climbing, the foot rises straight up first: its toe is a centimetre
    # from the next riser (a stair's tread is about a sole deep).
    lift = 0.0 if p1[2] - p0[2] > CLIMB_HEIGHT else SWING_LIFT
    knots = np.column_stack([
        p0,
        [*(p0[:2] + lift * (p1[:2] - p0[:2])), top],
        [*(p0[:2] + (1.0 - SWING_LIFT) * (p1[:2] - p0[:2])), top],
        p1 + TOUCHDOWN_HOVER * normal,  # over the foothold, then straight down onto it
        p1 - 0.003 * normal,  # press lightly onto the surface at touchdown
    ])
    times = [t, t + 0.3 * T, t + 0.65 * T, t + 0.87 * T, t + T]
    return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(times, knots, np.zeros(3), np.zeros(3))


def restart_swing(walk: WalkingPlan, phase: Phase, X_WS: RigidTransform) -> None:
    """A swing about to start from where its sole is (X_WS), not where the
    plan put it down: after a toe-off the heel is up and the foot pitched."""
    step = walk.steps[phase.step]
    phase.swing_position = swing_path(X_WS.translation(), step.X_WS.translation(), step.X_WS.rotation().col(2),
                                      phase.start, phase.end - phase.start, step.swing_height)
    phase.R_start = X_WS.rotation().matrix()


def phase_turn(phase: Phase) -> tuple[np.ndarray, float]:
    """The world axis and angle that take a swing's lift-off orientation to its touchdown one."""
    aa = RotationMatrix(phase.R_end @ phase.R_start.T).ToAngleAxis()
    return np.asarray(aa.axis()), float(aa.angle())


def _wrap(angle: float) -> float:
    return (angle + np.pi) % (2 * np.pi) - np.pi


def _yaw(R: RotationMatrix) -> float:
    """The heading of a (possibly tilted) sole frame."""
    return yaw_and_normal(R)[0]


def _rises_to_toe(R: RotationMatrix) -> bool:
    """Whether a sole on a tilted surface has its toe higher than its heel."""
    return float(R.col(0)[2]) > np.sin(TILTED_SURFACE)


def _tilt(R: RotationMatrix) -> float:
    """How far [rad] a sole is tilted from level."""
    return float(np.arccos(np.clip(R.matrix()[2, 2], -1.0, 1.0)))


def footsteps_from(command: FootstepCommand, sides: list[str]) -> list[Footstep]:
    """The footsteps of a command, refusing malformed ones."""
    if len(command.sides) < 1:
        raise PlanRefused(f"footstep plan {command.plan_id}: has no steps")
    values = np.concatenate([np.ravel(command.positions), command.yaws, command.swing_heights,
                             command.step_durations, command.transfer_durations])
    if not np.all(np.isfinite(values)):
        raise PlanRefused(f"footstep plan {command.plan_id}: contains NaN or infinite values")
    normals = np.asarray(command.normals, dtype=float).reshape(-1, 3)
    if not np.all(np.isfinite(normals)):
        raise PlanRefused(f"footstep plan {command.plan_id}: contains NaN or infinite values")
    steps = []
    for k, side in enumerate(command.sides):
        if side not in sides:
            raise PlanRefused(f"footstep plan {command.plan_id}: step {k} names foot '{side}'; "
                              f"feet are {', '.join(sides)}")
        n = normals[k]
        if abs(np.linalg.norm(n) - 1.0) > 1e-3:
            raise PlanRefused(f"footstep plan {command.plan_id}: step {k}'s surface normal {np.round(n, 3).tolist()} "
                              "is not a unit vector (level ground is [0, 0, 1])")
        tilt = float(np.arccos(np.clip(n[2] / np.linalg.norm(n), -1.0, 1.0)))
        if tilt > MAX_NORMAL_TILT:
            raise PlanRefused(f"footstep plan {command.plan_id}: step {k} lands on a surface tilted "
                              f"{np.degrees(tilt):.0f} deg, more than the {np.degrees(MAX_NORMAL_TILT):.0f} deg "
                              "a foot can stand on; find another foothold")
        X = RigidTransform(sole_rotation(command.yaws[k], n), command.positions[k])
        steps.append(Footstep(side, X, command.swing_heights[k], command.step_durations[k],
                              command.transfer_durations[k]))
    return steps


def check_steps(plan_id: int, steps: list[Footstep], soles: dict[str, RigidTransform],
                limits: StepLimits) -> None:
    """Refuses steps the robot cannot take from where its feet are."""
    where = dict(soles)
    if set(soles) != {"left", "right"}:
        raise PlanRefused(f"footstep plan {plan_id}: walking needs a robot with a left and a right foot")
    left, right = "left", "right"

    previous = None
    for k, step in enumerate(steps):
        name = f"footstep plan {plan_id}: step {k} ({step.side})"
        if step.side == previous:
            raise PlanRefused(f"{name}: steps must alternate feet")
        previous = step.side
        if step.step_duration < limits.min_step_duration:
            raise PlanRefused(f"{name}: step duration {step.step_duration:g} s is below "
                              f"{limits.min_step_duration:g} s")
        if step.transfer_duration < limits.min_transfer_duration:
            raise PlanRefused(f"{name}: transfer duration {step.transfer_duration:g} s is below "
                              f"{limits.min_transfer_duration:g} s")
        if not limits.min_swing_height <= step.swing_height <= limits.max_swing_height:
            raise PlanRefused(f"{name}: swing height {step.swing_height:g} m is outside "
                              f"[{limits.min_swing_height:g}, {limits.max_swing_height:g}]")
        stance = right if step.side == left else left
        # Measured in the stance foot's level heading frame (a tilted sole's
        # own x and z would mix length and height on a tilted block).
        X_stance = where[stance]
        X_level = RigidTransform(RotationMatrix.MakeZRotation(_yaw(X_stance.rotation())), X_stance.translation())
        p = X_level.inverse() @ step.X_WS.translation()
        lateral = p[1] if step.side == left else -p[1]
        if not -limits.max_backward <= p[0] <= limits.max_forward:
            raise PlanRefused(f"{name}: {p[0]:+.2f} m forward of the stance foot is outside "
                              f"[-{limits.max_backward:g}, {limits.max_forward:g}]")
        if not limits.min_width <= lateral <= limits.max_width:
            raise PlanRefused(f"{name}: {lateral:.2f} m beside the stance foot is outside "
                              f"[{limits.min_width:g}, {limits.max_width:g}] (feet would cross or "
                              "split)")
        travel = float(np.linalg.norm(step.X_WS.translation()[:2] - where[step.side].translation()[:2]))
        rise = step.X_WS.translation()[2] - where[step.side].translation()[2]
        longest, how = ((limits.max_climb_travel, " while it climbs") if rise > CLIMB_HEIGHT else
                        (float(limits.drop_travel(-rise)), f" while it drops {-rise:.2f} m") if rise < -CLIMB_HEIGHT
                        else (limits.max_swing_travel, ""))
        tilts = max(_tilt(step.X_WS.rotation()), _tilt(where[step.side].rotation()))
        if tilts > TILTED_SURFACE and limits.max_tilted_travel < longest:
            longest, how = limits.max_tilted_travel, f" from or onto a surface tilted {np.degrees(tilts):.0f} deg"
        if travel > longest:
            raise PlanRefused(f"{name}: the foot swings {travel:.2f} m, more than {longest:g} m{how}; take "
                              "shorter steps")
        if abs(p[2]) > limits.max_height_change:
            raise PlanRefused(f"{name}: a {p[2]:+.2f} m height change exceeds "
                              f"{limits.max_height_change:g} m")
        dyaw = _wrap(_yaw(step.X_WS.rotation()) - _yaw(X_stance.rotation()))
        if abs(dyaw) > limits.max_yaw:
            raise PlanRefused(f"{name}: turns {dyaw:+.2f} rad from the stance foot, more than "
                              f"{limits.max_yaw:g}")
        where[step.side] = step.X_WS


def plan_walking(
    plan_id: int,
    steps: list[Footstep],
    soles: dict[str, RigidTransform],
    X_FS: dict[str, RigidTransform],
    com: np.ndarray,
    com_velocity: np.ndarray,
    t0: float,
    settle: float,
    zmp_height: float | None = None,
) -> WalkingPlan:
    """The walking timeline for ``steps``, starting at time t0 from the
    current sole poses and CoM."""
    where = {side: X for side, X in soles.items()}
    sides = list(soles)

    # The CoM rides at `height` above the lower foot: stepping up it rises
    # while the lower foot swings up, stepping down it lowers while the
    # swinging foot reaches down, so neither leg has to over-extend.
    def floor(after: Footstep | None = None) -> float:
        z = [X.translation()[2] for side, X in where.items() if after is None or side != after.side]
        if after is not None:
            z.append(after.X_WS.translation()[2])
        return min(z) + CLIMB_SHARE * (max(z) - min(z))

    t = t0
    zmp_t = [t]
    zmp_p = [com[:2].copy()]
    floor0 = floor()
    height = com[2] - floor0 if zmp_height is None else zmp_height
    floor_t = [t]
    floor_z = [floor0]
    yaw_t = [t]
    yaw_v = [np.mean([_yaw(X.rotation()) for X in where.values()])]
    phases = []
    for index, step in enumerate(steps):
        stance = next(s for s in sides if s != step.side)
        stance_xy = where[stance].translation()[:2]
        # Weight transfer onto the stance foot (the other rolling onto its
        # toes when it steps down off a high ledge).
        drop = where[step.side].translation()[2] - where[stance].translation()[2]
        tilted = _tilt(where[step.side].rotation()) > TILTED_SURFACE
        drops = drop > (TOE_OFF_TILTED_DROP if tilted else TOE_OFF_DROP)
        climbs = step.X_WS.translation()[2] - where[step.side].translation()[2] > CLIMB_HEIGHT
        phases.append(Phase(t, t + step.transfer_duration, None, leans=climbs, toe_off=step.side if drops else None))
        t += step.transfer_duration
        zmp_t.append(t)
        zmp_p.append(stance_xy.copy())
        floor_t.append(t)
        # Stepping up, the CoM rises before the foot lifts, so the leg that
        # climbs is not folded under the body; stepping down it lowers during
        # the swing (lowered before, the stance leg folds: measured, a 0.24 m
        # board's step-off crouched the robot until it fell).
        # Not above what the lifting foot, still down, reaches (TRAIL_RISE).
        up = step.X_WS.translation()[2] > where[step.side].translation()[2]
        floor_z.append(min(floor(after=step), where[step.side].translation()[2] + TRAIL_RISE) if up else floor())
        # Swing.
        T = step.step_duration
        swing = swing_path(where[step.side].translation(), step.X_WS.translation(), step.X_WS.rotation().col(2),
                           t, T, step.swing_height)
        # Down off a tilted top: the pelvis rolls the landing leg's hip down.
        stance_X = where[stance]
        deep = stance_X.translation()[2] - step.X_WS.translation()[2] > PELVIC_DROP_DEPTH
        heading = _yaw(stance_X.rotation())
        leftward = (step.X_WS.translation()[:2] - stance_xy) @ np.array([-np.sin(heading), np.cos(heading)])
        # Rolled about its forward axis by +angle the pelvis's right hip goes down.
        roll = float(-np.sign(leftward) * PELVIC_DROP) if deep and _tilt(stance_X.rotation()) > TILTED_SURFACE else 0.0
        phases.append(Phase(t, t + T, step.side, swing, where[step.side].rotation().matrix(),
                            step.X_WS.rotation().matrix(), index, leans=climbs, pelvic_drop=roll))
        t += T
        zmp_t.append(t)
        zmp_p.append(stance_xy.copy())
        before = floor()
        where[step.side] = step.X_WS
        floor_t.append(t)
        after = floor()
        if deep and _rises_to_toe(stance_X.rotation()) and after < before:
            after = before - DESCENT_SHARE * (before - after)  # the rest in the next weight transfer
        floor_z.append(after)
        yaw_t.append(t)
        yaw_v.append(yaw_v[-1] + _wrap(np.mean([_yaw(X.rotation()) for X in where.values()]) - yaw_v[-1]))
    # Back to double support, centred between the feet.
    middle = np.mean([X.translation()[:2] for X in where.values()], axis=0)
    t_mid = t + steps[-1].transfer_duration
    phases.append(Phase(t, t_mid + settle, None))
    zmp_t += [t_mid, t_mid + settle]
    zmp_p += [middle, middle]
    zmp = PiecewisePolynomial.FirstOrderHold(zmp_t, np.array(zmp_p).T)
    planner = ZmpPlanner()
    planner.Plan(zmp, np.concatenate([com[:2], com_velocity[:2]]), height)
    floor_t.append(t_mid + settle)
    floor_z.append(floor())
    yaw_t.append(t_mid + settle)
    yaw_v.append(yaw_v[-1])
    com_z = PiecewisePolynomial.CubicShapePreserving(
        floor_t, (np.array(floor_z) + height)[None, :], True)
    yaw = PiecewisePolynomial.CubicShapePreserving(yaw_t, np.array(yaw_v)[None, :], True)
    climbs = any(phase.leans for phase in phases)
    return WalkingPlan(plan_id, phases, planner.get_nominal_com(), planner.get_nominal_comd(),
                       planner.get_nominal_comdd(), com_z, yaw, X_FS, steps, CLIMB_LEAN if climbs else 0.0)


def plan_put_down(
    walk: WalkingPlan,
    t: float,
    soles: dict[str, RigidTransform],
    com: np.ndarray,
    com_velocity: np.ndarray,
    settle: float,
    duration: float = 0.6,
) -> WalkingPlan | None:
    """After a stop in mid-swing: lower the swinging foot straight down to the
    height it lifted from, then settle between the feet. None when no foot
    is in the air."""
    phase = walk.phase_at(t)
    if phase.swing is None or t >= walk.duration:
        return None
    side = phase.swing
    stance = next(s for s in soles if s != side)
    p_now = soles[side].translation()
    ground = phase.swing_position.value(phase.start).ravel()[2]
    target = np.array([p_now[0], p_now[1], ground - 0.003])
    down = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
        [t, t + duration], np.column_stack([p_now, target]), np.zeros(3), np.zeros(3))
    t1 = t + duration
    stance_xy = soles[stance].translation()[:2]
    middle = (stance_xy + target[:2]) / 2
    zmp = PiecewisePolynomial.FirstOrderHold(
        [t, t1, t1 + 0.4, t1 + 0.4 + settle], np.column_stack([stance_xy, stance_xy, middle, middle]))
    height = com[2] - min(soles[stance].translation()[2], ground)
    planner = ZmpPlanner()
    planner.Plan(zmp, np.concatenate([com[:2], com_velocity[:2]]), height)
    end = t1 + 0.4 + settle
    com_z = PiecewisePolynomial.ZeroOrderHold([t, end], np.array([[com[2], com[2]]]))
    yaw = PiecewisePolynomial.ZeroOrderHold([t, end], np.array([[walk.yaw.value(t)[0, 0]] * 2]))
    R_now = soles[side].rotation().matrix()
    phases = [Phase(t, t1, side, down, R_now, R_now), Phase(t1, end, None)]
    return WalkingPlan(walk.plan_id, phases, planner.get_nominal_com(), planner.get_nominal_comd(),
                       planner.get_nominal_comdd(), com_z, yaw, walk.X_FS, [])
