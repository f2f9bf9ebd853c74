"""A footstep planner on fitted support surfaces: every foot lands fully on a
top (a block, a tread, a landing) or on the ground clear of them all.

Method: a weighted A* search over candidate footholds. Each top offers a grid
of sole positions (``spacing`` apart) times a few headings (the goal's, the
start's, the direction of travel, each +-0.3 rad, and the top's own axis
nearest the goal heading), kept where every sole corner is inside the top
with the margin and the sole clears every higher top's footprint; the
ground, when allowed, offers a coarser grid clear of every top's footprint.
A search state is the foot that just landed and the other foot; its
successors are the candidates the other foot can reach within the step
limits the controller enforces (control.walking.check_steps: measured in the
stance foot's level heading frame, checked here with a small safety margin)
and whose height differs from where that foot lifts by at most
max_height_change (so the swing can clear both). A step costs 1 plus small
penalties (width away from the nominal stance, height change, tilt, heel or
toe overhang); the heuristic is the two feet's distance to their goal
footholds over the reach of a step, weighted (6) for speed. The goal is
both feet squared up at the goal (``stance_width`` apart, on whatever
surface is there); the last two steps land there. Before searching, a
surface-to-surface reachability check refuses at once a goal no chain of
steps can reach and names the gap; the result is run through check_steps
before it is returned.

Measured (tools/bench_planner.py: 10 random courses each, from the standing
stance; tests/surface_courses.py): across a DRC terrain field (4 x 3 cells
of 0.4 m at ~0.15 m, tilts 8-15 degrees, ground to ground; 8-9 steps) the
search took 0.044 s median (0.051 s max over 30 fields) before swings were
bounded (StepLimits.max_swing_travel: no more one foot a row, 0.8 m, over
the other); with them a field takes 15-16 steps, and at the weight 2.5 the
search's median rose to 2.0 s (0.1 to 4.6 s), at 6 it is about 0.2 s
(up to 1.1 s, with a benchmark running beside it); up a 4-rise stair
flight (0.20-0.23 m rises, 0.28 m treads, a landing; 10 steps) 0.045 s
median. Harder layouts (the field turned 0.5 rad from the robot, a start 2 m
back and 1 m aside, stairs turned 0.7 rad, descending) take 0.1-0.26 s.

Why not a mixed-integer program (Deits and Tedrake 2014): this Drake has no
Gurobi and Mosek is not licensed (MosekSolver().enabled() is False); the one
MILP solver at hand is HiGHS (scipy.optimize.milp). A prototype of the
paper's program, simplified to stay linear (yaw fixed at 0, the step limits
in world axes, a fixed 10 or 11 steps, one binary per step and region, big-M
region and plane constraints, the ground as 4 strips around the one field,
both lead feet tried), solved the same courses in 0.093 s median (0.21 s
max) on the terrain and 0.02 s on the stairs: fast enough, but everything it
left out is what the search does for free: free headings (the paper's
piecewise sin/cos needs more binaries), limits in the stance foot's frame
(bilinear in the MILP), ground that is not convex around arbitrary tops, no
step count to guess, and a refusal that says which gap is too far or high
(an infeasible MILP says nothing).

Stair treads: the Atlas sole is 0.26 m long and a tread 0.28 m deep, so with
the margin the sole does not fit along it. A top shorter than the sole plus
two margins along the foot's heading is taken as a tread: there the heel or
toe may overhang the edge by up to ``overhang`` (0.06 m), never into a higher
top (the next riser), which the margin keeps clear; overhang costs a little
so feet centre on treads when they can. On stairs the swing limit (no more
than max_height_change between lift-off and landing) makes the plan
step-to: both feet on each tread.
"""

from __future__ import annotations

import heapq
import itertools
import math
from dataclasses import dataclass, replace

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RotationMatrix
from scipy.spatial import cKDTree

from drake_director.config.robot_config import StepLimits
from drake_director.control.plans import PlanRefused
from drake_director.control.walking import CLIMB_HEIGHT, TILTED_SURFACE, Footstep, check_steps
from drake_director.robot.sole_frames import MAX_NORMAL_TILT, sole_rotation, yaw_and_normal

MAX_TOE_IN = 0.2
"""The most [rad] a stepping foot is turned in toward the stance foot: each
hip yaws 10 degrees inward at most, the pelvis heads between the feet, and
the stance hip needs some range left to balance with (measured: a left foot 17 degrees in from the right one put both hips
at their limits, the stance leg could not hold the body over a tilted
block, and the robot fell sideways off it). A turn toward the stepping
foot's side (toe out) is bounded by the controller's max_yaw alone."""
TURN_COST = 1.0
"""A step's cost per radian it turns from the stance foot: headings stay
alike where nothing calls for a turn."""
SAFETY = (0.01, 0.03)
"""Distance [m] and turn [rad] kept inside each step limit, so the plan
passes the controller's check with room for rounding."""
GROUND = -1
START = -2


@dataclass(frozen=True)
class SupportTop:
    """A support surface's top face: a rectangle the sole may stand on."""

    X_WT: RigidTransform
    """Centre of the face; z its upward normal, x and y along its sides."""
    size: tuple[float, float]
    """Side lengths along x and y [m]."""

    @property
    def normal(self) -> np.ndarray:
        return self.X_WT.rotation().col(2)

    @property
    def tilt(self) -> float:
        """Angle [rad] of the face from level."""
        return float(math.acos(min(1.0, max(-1.0, self.normal[2]))))

    def corners(self) -> np.ndarray:
        """The face's corners in the world, (4, 3), in order around it."""
        hx, hy = self.size[0] / 2, self.size[1] / 2
        local = np.array([[hx, hy, 0.0], [-hx, hy, 0.0], [-hx, -hy, 0.0], [hx, -hy, 0.0]])
        return (self.X_WT.rotation().matrix() @ local.T).T + self.X_WT.translation()

    def to_rows(self) -> tuple[list[float], list[float]]:
        """As planner_request_t's surface_pose and surface_size rows."""
        p, q = self.X_WT.translation(), self.X_WT.rotation().ToQuaternion().wxyz()
        return [*map(float, p), *map(float, q)], [float(self.size[0]), float(self.size[1])]

    @classmethod
    def from_rows(cls, pose, size) -> "SupportTop":
        """From a request's rows; ValueError saying what is wrong with them."""
        pose, size = np.asarray(pose, dtype=float), np.asarray(size, dtype=float)
        if pose.shape != (7,) or size.shape != (2,):
            raise ValueError(f"a surface is x y z qw qx qy qz and its size x y, got {list(pose)} and {list(size)}")
        if not (np.all(np.isfinite(pose)) and np.all(np.isfinite(size))):
            raise ValueError("a surface's pose or size is not finite")
        if abs(np.linalg.norm(pose[3:]) - 1.0) > 1e-3:
            raise ValueError(f"a surface's quaternion {list(pose[3:])} is not a unit quaternion (w x y z; "
                             "1 0 0 0 for a level top)")
        if not np.all(size > 0.0):
            raise ValueError(f"a surface's size {list(size)} must be positive along both sides")
        q = pose[3:] / np.linalg.norm(pose[3:])
        return cls(RigidTransform(Quaternion(q), pose[:3]), (float(size[0]), float(size[1])))


def box_top(X_WB: RigidTransform, size) -> SupportTop:
    """The upper face of a fitted box (centre X_WB, body-axis size): of its
    six faces the one whose outward normal points most nearly up, as a
    SupportTop (z out of the face; x, y along its sides)."""
    size = np.asarray(size, dtype=float)
    R = X_WB.rotation().matrix()
    axis = int(np.argmax(np.abs(R[2])))  # the body axis nearest world z
    sign = 1.0 if R[2, axis] > 0 else -1.0
    z = sign * R[:, axis]
    a, b = [i for i in range(3) if i != axis]
    x = R[:, a]
    y = np.cross(z, x)
    centre = X_WB.translation() + z * size[axis] / 2
    return SupportTop(RigidTransform(RotationMatrix(np.column_stack([x, y, z])), centre), (float(size[a]), float(size[b])))


def sole_rectangle(points) -> np.ndarray:
    """The sole's outline in the sole frame, (4, 2), symmetric about its
    axes so one outline serves both feet: the bounding rectangle of the
    given sole corners (sole frame, x forward)."""
    p = np.asarray(points, dtype=float)[:, :2]
    hx, hy = np.abs(p[:, 0]).max(), np.abs(p[:, 1]).max()
    return np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])


def sole_points_in_sole_frames(plant, context, feet: dict) -> np.ndarray:
    """Every foot's sole corners (the robot file's, in the foot link frame)
    in that foot's sole frame, (n, 3): what plan_on_surfaces's
    ``sole_polygon`` takes."""
    points = []
    for foot in feet.values():
        X_FS = plant.GetFrameByName(foot.sole_frame).CalcPose(context, plant.GetBodyByName(foot.link).body_frame())
        points += [X_FS.inverse() @ np.asarray(p, dtype=float) for p in foot.sole_points]
    return np.array(points)


@dataclass
class _Candidates:
    """Footholds as arrays: sole positions, rotations, headings, supports."""

    P: np.ndarray
    R: np.ndarray
    yaw: np.ndarray
    """The heading, as yaw_and_normal gives it (sole_rotation's yaw)."""
    support: np.ndarray
    penalty: np.ndarray

    @staticmethod
    def empty() -> "_Candidates":
        return _Candidates(np.zeros((0, 3)), np.zeros((0, 3, 3)), np.zeros(0), np.zeros(0, int), np.zeros(0))

    @staticmethod
    def concat(parts: list["_Candidates"]) -> "_Candidates":
        parts = [c for c in parts if len(c.P)] or [_Candidates.empty()]
        return _Candidates(*(np.concatenate([getattr(c, f) for c in parts])
                             for f in ("P", "R", "yaw", "support", "penalty")))


def _wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def _edge_normals(poly: np.ndarray) -> np.ndarray:
    """Unit normals of a convex polygon's edges, (..., k, 2)."""
    e = np.roll(poly, -1, axis=-2) - poly
    n = np.stack([-e[..., 1], e[..., 0]], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def _inside(poly: np.ndarray, xy) -> bool:
    """Whether a point is inside a convex polygon (either winding)."""
    e = np.roll(poly, -1, axis=0) - poly
    r = np.asarray(xy, float) - poly
    cross = e[:, 0] * r[:, 1] - e[:, 1] * r[:, 0]
    return bool(np.all(cross >= 0) or np.all(cross <= 0))


def _distance(a: np.ndarray, b: np.ndarray) -> float:
    """Horizontal distance between two point sets' outlines (vertices to
    edges; 0 when a vertex of one is inside the other)."""
    def to_edges(pts, poly):
        if len(poly) < 3:
            return float(np.min(np.linalg.norm(pts[:, None] - poly[None], axis=2)))
        if any(_inside(poly, p) for p in pts):
            return 0.0
        best = math.inf
        for s0, s1 in zip(poly, np.roll(poly, -1, axis=0)):
            d = s1 - s0
            t = np.clip((pts - s0) @ d / (d @ d), 0.0, 1.0)
            best = min(best, float(np.linalg.norm(pts - (s0 + t[:, None] * d), axis=1).min()))
        return best

    return min(to_edges(a, b), to_edges(b, a))


def _clearance(soles: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """A lower bound on the horizontal distance between each sole outline
    (N, k, 2) and a convex polygon (m, 2): the widest separating-axis gap
    (negative when they overlap)."""
    a = _edge_normals(poly)  # (m, 2)
    # einsum, not matmul: BLAS threads cost more than these small products on a busy machine.
    s, p = np.einsum("nkd,md->nkm", soles, a), np.einsum("pd,md->pm", poly, a)  # (N, k, m), (m_pts, m)
    gap = np.maximum(s.min(1) - p.max(0), p.min(0) - s.max(1)).max(1)
    b = _edge_normals(soles)  # (N, k, 2)
    s2 = np.einsum("nkd,nad->nka", soles, b)
    p2 = np.einsum("pd,nad->npa", poly, b)
    gap2 = np.maximum(s2.min(1) - p2.max(1), p2.min(1) - s2.max(1)).max(1)
    return np.maximum(gap, gap2)


TREAD_SLACK = 0.005
"""How far [m] a sole on a tread (a top about as deep as the sole) must
clear the next riser. On a tread the sole is centred, not anywhere within
a slack: a 0.28 m tread leaves a 0.26 m sole 1 cm each side, and measured,
a sole 5 mm from the riser (the edge of a 1 cm slack) slid onto it when the
other foot landed and caught the toe as it lifted; a heel 1 cm over a
nosing pitched the foot back off its foothold."""


class _Terrain:
    """The surfaces as the search sees them: where a sole may stand."""

    def __init__(self, tops: list[SupportTop], ground_z: float | None, sole: np.ndarray, margin: float,
                 overhang: float):
        self.tops, self.ground_z, self.sole, self.margin, self.overhang = tops, ground_z, sole, margin, overhang
        self.corners = [t.corners() for t in tops]
        self.footprints = [c[:, :2] for c in self.corners]
        self.top_z = np.array([c[:, 2].max() for c in self.corners])
        self.centres = np.array([f.mean(0) for f in self.footprints]).reshape(-1, 2)
        self.radii = np.array([np.linalg.norm(f - f.mean(0), axis=1).max() for f in self.footprints])
        self.sole_radius = float(np.linalg.norm(sole, axis=1).max())
        self.length = float(sole[:, 0].max() - sole[:, 0].min())

    def _outlines(self, P: np.ndarray, R: np.ndarray) -> np.ndarray:
        """Sole outlines projected to the ground plane, (N, k, 2)."""
        pts = np.concatenate([self.sole, np.zeros((len(self.sole), 1))], axis=1)
        return (np.einsum("nij,kj->nki", R, pts) + P[:, None, :])[..., :2]

    def clear_of_higher_tops(self, P: np.ndarray, R: np.ndarray, on: int) -> np.ndarray:
        """Whether each sole clears, by the margin, the footprint of every top
        above it (other than the one it stands on)."""
        ok = np.ones(len(P), bool)
        if not len(P):
            return ok
        # On a top its own margin keeps the sole in from its edges: the riser
        # of the next tread need only be missed (a tread is about a sole deep).
        clearance = self.margin if on == GROUND else min(self.margin, TREAD_SLACK)
        outlines = self._outlines(P, R)
        for j, poly in enumerate(self.footprints):
            if j == on:
                continue
            # A tilted block's sides are square to its top: below it they lean
            # out past its top's outline by the drop times the tilt's tangent.
            lean = np.maximum(self.top_z[j] - P[:, 2], 0.0) * math.tan(self.tops[j].tilt)
            near = (np.linalg.norm(P[:, :2] - self.centres[j], axis=1)
                    < self.radii[j] + self.sole_radius + self.margin + lean)
            above = near & (self.top_z[j] > P[:, 2] + 0.01)
            if above.any():
                ok[above] &= _clearance(outlines[above], poly) >= clearance + lean[above] - 1e-9
        return ok

    def on_top(self, k: int, yaw: float, spacing: float, at_xy: np.ndarray | None = None) -> _Candidates:
        """Footholds heading ``yaw`` on top k: a grid over where the sole fits,
        or (at_xy) the one nearest that point, if it fits there."""
        top = self.tops[k]
        R_WT = top.X_WT.rotation()
        R_WS = sole_rotation(yaw, top.normal)
        R_TS = (R_WT.inverse() @ R_WS).matrix()
        theta = math.atan2(R_TS[1, 0], R_TS[0, 0])
        c, s = math.cos(theta), math.sin(theta)
        corners = self.sole @ np.array([[c, s], [-s, c]])  # rotated by theta, in T
        half = np.array(top.size) / 2 - self.margin
        along = (abs(c), abs(s))  # how well the sole's length lines up with T's x and y
        treads = []
        for axis in (0, 1):
            if top.size[axis] < self.length + 2 * self.margin and along[axis] > math.cos(math.radians(20)):
                # A tread: the sole centred on it (see TREAD_SLACK),
                # overhanging both edges evenly when the tread is shorter.
                extent = float(corners[:, axis].max() - corners[:, axis].min())  # the turned sole's
                slack = top.size[axis] - extent
                if slack < -2 * self.overhang:
                    return _Candidates.empty()
                half[axis] = extent / 2 + max(slack / 2, 0.0)
                treads.append(axis)
        lo, hi = -half - corners.min(0), half - corners.max(0)
        if np.any(lo > hi + 1e-12):
            return _Candidates.empty()
        for axis in treads:
            lo[axis] = hi[axis] = (lo[axis] + hi[axis]) / 2
        X = top.X_WT
        if at_xy is not None:
            o, n = X.translation(), top.normal
            z = o[2] - (n[0] * (at_xy[0] - o[0]) + n[1] * (at_xy[1] - o[1])) / n[2]
            p_T = (X.inverse() @ np.array([at_xy[0], at_xy[1], z]))[:2]
            grid = np.clip(p_T, lo, hi)[None, :]
            if np.linalg.norm(grid[0] - p_T) > 0.1:
                return _Candidates.empty()
        else:
            axes = []
            for a in (0, 1):
                n = max(1, int(math.ceil((hi[a] - lo[a]) / spacing - 1e-9)) + 1)
                axes.append(np.linspace(lo[a], hi[a], n) if n > 1 else np.array([(lo[a] + hi[a]) / 2]))
            grid = np.array(np.meshgrid(*axes, indexing="ij")).reshape(2, -1).T
        p_T = np.concatenate([grid, np.zeros((len(grid), 1))], axis=1)
        P = np.einsum("ij,nj->ni", R_WT.matrix(), p_T) + X.translation()
        R = np.repeat(R_WS.matrix()[None], len(P), axis=0)
        # Overhang past the margin, per foothold: a small cost, so feet centre when they can.
        ext = np.maximum(0.0, np.abs(grid[:, None, :] + corners[None]) - (np.array(top.size) / 2 - self.margin))
        penalty = 2.0 * ext.max(axis=(1, 2)) + 0.5 * top.tilt
        ok = self.clear_of_higher_tops(P, R, k)
        return _Candidates(P[ok], R[ok], np.full(ok.sum(), _wrap(yaw)), np.full(ok.sum(), k), penalty[ok])

    def on_ground(self, xy: np.ndarray, yaw: float) -> _Candidates:
        """Ground footholds at these points heading yaw, where the sole clears every top."""
        if self.ground_z is None or not len(xy):
            return _Candidates.empty()
        P = np.concatenate([xy, np.full((len(xy), 1), self.ground_z)], axis=1)
        R = np.repeat(RotationMatrix.MakeZRotation(yaw).matrix()[None], len(xy), axis=0)
        ok = self.clear_of_higher_tops(P, R, GROUND)
        n = int(ok.sum())
        return _Candidates(P[ok], R[ok], np.full(n, _wrap(yaw)), np.full(n, GROUND), np.zeros(n))

    def edge_standoffs(self, yaw: float, spacing: float) -> np.ndarray:
        """Ground points just clear (by the margin) of each top's edges for a
        sole heading yaw, every ``spacing`` along them: the shortest step off
        an edge (a running board's drop) is no longer than the margins make
        it, whatever the ground grid's spacing."""
        c, s = math.cos(yaw), math.sin(yaw)
        sole = self.sole @ np.array([[c, s], [-s, c]])  # the sole's corners heading yaw (xy offsets)
        out = []
        for k, poly in enumerate(self.footprints):
            drop = max(self.top_z[k] - (self.ground_z if self.ground_z is not None else 0.0), 0.0)
            lean = drop * math.tan(self.tops[k].tilt)
            normals = _edge_normals(poly)
            e, r = np.roll(poly, -1, axis=0) - poly, poly.mean(0) - poly
            if np.sum(e[:, 0] * r[:, 1] - e[:, 1] * r[:, 0]) < 0:
                normals = -normals  # _edge_normals points in for a counter-clockwise outline
            for a, b, n in zip(poly, np.roll(poly, -1, axis=0), -normals):
                # The sole's nearest corner to the edge sits margin (+ lean) out from it.
                standoff = -float(np.min(sole @ n)) + self.margin + lean + 1e-3
                length = float(np.linalg.norm(b - a))
                u = np.linspace(0.0, 1.0, max(2, int(math.ceil(length / spacing)) + 1))
                out.append(a + u[:, None] * (b - a) + standoff * n)
        return np.vstack(out) if out else np.zeros((0, 2))

    def foothold_at(self, xy: np.ndarray, yaw: float) -> _Candidates:
        """The foothold for a foot placed at xy heading yaw: on the highest top
        under it that the sole fits (moved at most 0.1 m to fit), else the ground."""
        under = [k for k, poly in enumerate(self.footprints) if _inside(poly, xy)]
        for k in sorted(under, key=lambda k: -self.top_z[k]):
            c = self.on_top(k, yaw, 1.0, at_xy=np.asarray(xy, float))
            if len(c.P):
                return c
        return self.on_ground(np.asarray(xy, float)[None, :], yaw)

    def support_name(self, k: int) -> str:
        if k == GROUND:
            return "the ground"
        if k == START:
            return "the stance"
        p = self.tops[k].X_WT.translation()
        return f"surface {k} (at {p[0]:.2f}, {p[1]:.2f}, {p[2]:.2f})"


def plan_on_surfaces(
    soles: dict[str, RigidTransform],
    tops: list[SupportTop],
    goal_xy,
    goal_yaw: float,
    limits: StepLimits,
    sole_polygon,
    *,
    ground_z: float | None = None,
    margin: float = 0.02,
    overhang: float = 0.06,
    max_tilt: float = MAX_NORMAL_TILT,
    max_steps: int = 0,
    stance_width: float | None = None,
    step_length: float | None = None,
    spacing: float = 0.05,
    ground_spacing: float = 0.08,
    swing_height: float = 0.1,
    step_duration: float = 1.0,
    transfer_duration: float = 0.8,
    max_expansions: int = 20000,
) -> tuple[list[Footstep], int]:
    """Footsteps from the current soles to both feet squared up at goal_xy
    facing goal_yaw, every foot on a top (or on the ground at ground_z,
    when given), and how many steps remain past the first max_steps (0:
    all). ``sole_polygon``: the sole's corners in the sole frame;
    ``stance_width``: between the soles at the goal (default: as they stand
    now); ``step_length``: the longest step forward planned (default: the
    limit). Raises PlanRefused saying what to change."""
    if not tops and ground_z is None:
        raise PlanRefused("footsteps on surfaces: there are no surfaces and the ground is not allowed; fit the "
                          "support surfaces to step on, or allow the ground")
    if max_steps < 0:
        raise PlanRefused(f"footsteps on surfaces: max_steps must be >= 0 (0: all the way), got {max_steps}")
    for k, top in enumerate(tops):
        if top.tilt > max_tilt:
            raise PlanRefused(f"footsteps on surfaces: surface {k} tilts {math.degrees(top.tilt):.0f} degrees, "
                              f"more than the {math.degrees(max_tilt):.0f} a foot can stand on; refit it or "
                              "leave it out of the request")
    goal_xy = np.asarray(goal_xy, dtype=float)[:2]
    terrain = _Terrain(list(tops), ground_z, sole_rectangle(sole_polygon), margin, overhang)
    start = _start(soles)
    width = stance_width if stance_width is not None else start.width
    width = float(np.clip(width, limits.min_width + 0.03, limits.max_width - 0.03))
    goals = _goal_footholds(terrain, goal_xy, goal_yaw, width)
    cands = _candidates(terrain, start, goal_xy, goal_yaw, spacing, ground_spacing, goals)
    _check_connected(terrain, cands, start, goals, limits)
    reach = limits if step_length is None else replace(limits, max_forward=min(limits.max_forward, step_length))
    path = _search(cands, reach, width, max_expansions, terrain)
    steps = [Footstep(side, RigidTransform(RotationMatrix(cands.R[i]), cands.P[i]), swing_height, step_duration,
                      transfer_duration) for side, i in path]
    check_steps(0, steps, soles, limits)
    if max_steps and len(steps) > max_steps:
        return steps[:max_steps], len(steps) - max_steps
    return steps, 0


@dataclass
class _Start:
    """The stance planned from: each sole's pose and heading, their mean
    heading and the width between them."""

    P: dict[str, np.ndarray]
    R: dict[str, np.ndarray]
    yaw: float
    width: float
    yaw_left: float
    yaw_right: float


def _start(soles: dict[str, RigidTransform]) -> _Start:
    if set(soles) != {"left", "right"}:
        raise PlanRefused("footsteps on surfaces: walking needs a robot with a left and a right foot")
    P = {s: X.translation() for s, X in soles.items()}
    R = {s: X.rotation().matrix() for s, X in soles.items()}
    yl, yr = (yaw_and_normal(X.rotation())[0] for X in (soles["left"], soles["right"]))
    yaw = yl + _wrap(yr - yl) / 2
    width = float(abs((RotationMatrix.MakeZRotation(yaw).inverse() @ (P["left"] - P["right"]))[1]))
    return _Start(P, R, yaw, width, yl, yr)


def _goal_footholds(terrain: _Terrain, goal_xy: np.ndarray, goal_yaw: float, width: float) -> dict[str, _Candidates]:
    lateral = np.array([-math.sin(goal_yaw), math.cos(goal_yaw)])
    goals = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        xy = goal_xy + sign * width / 2 * lateral
        c = terrain.foothold_at(xy, goal_yaw)
        if not len(c.P):
            where = "on no surface" if terrain.ground_z is None else "on no surface, and too close to one for the ground"
            raise PlanRefused(f"footsteps on surfaces: at the goal the {side} foot ({xy[0]:.2f}, {xy[1]:.2f}) is "
                              f"{where} (the sole must fit with a {terrain.margin:g} m margin); move the goal onto "
                              "a surface")
        goals[side] = c
    return goals


def _candidates(terrain: _Terrain, start: _Start, goal_xy, goal_yaw, spacing, ground_spacing,
                goals) -> _Candidates:
    """Every foothold the search may use: the start soles, the goal footholds,
    then grids on the tops and the ground."""
    travel = goal_xy - np.mean([start.P["left"][:2], start.P["right"][:2]], axis=0)
    bases = [goal_yaw, start.yaw]
    if np.linalg.norm(travel) > 0.3:
        heading = math.atan2(travel[1], travel[0])
        if abs(_wrap(heading - goal_yaw)) < math.pi / 2:  # not when walking backward
            bases.append(heading)
    yaws: list[float] = []
    for y in (b + d for b in bases for d in (0.0, -0.3, 0.3)):
        if all(abs(_wrap(y - o)) > 0.1 for o in yaws):
            yaws.append(float(_wrap(y)))
    parts = [_Candidates(np.array([start.P["left"], start.P["right"]]), np.array([start.R["left"], start.R["right"]]),
                         np.array([start.yaw_left, start.yaw_right]),
                         np.array([START, START]), np.zeros(2)),
             goals["left"], goals["right"]]
    for k, top in enumerate(terrain.tops):
        x = top.X_WT.rotation().col(0)
        axis = math.atan2(x[1], x[0])
        aligned = min((axis + q * math.pi / 2 for q in range(4)), key=lambda a: abs(_wrap(a - goal_yaw)))
        top_yaws = list(yaws)
        if all(abs(_wrap(aligned - o)) > 0.1 for o in top_yaws) and abs(_wrap(aligned - goal_yaw)) < 0.5:
            top_yaws.append(float(_wrap(aligned)))
        parts += [terrain.on_top(k, y, spacing) for y in top_yaws]
    if terrain.ground_z is not None:
        pts = [start.P["left"][:2], start.P["right"][:2], goal_xy, *(f for f in terrain.footprints)]
        pts = np.vstack([np.atleast_2d(p) for p in pts])
        lo, hi = pts.min(0) - 0.6, pts.max(0) + 0.6
        gx = np.arange(lo[0], hi[0] + 1e-9, ground_spacing)
        gy = np.arange(lo[1], hi[1] + 1e-9, ground_spacing)
        xy = np.array(np.meshgrid(gx, gy, indexing="ij")).reshape(2, -1).T
        for y in yaws:
            parts.append(terrain.on_ground(np.vstack([xy, terrain.edge_standoffs(y, spacing)]), y))
    return _Candidates.concat(parts)


def _check_connected(terrain: _Terrain, cands: _Candidates, start: _Start, goals, limits: StepLimits) -> None:
    """Refuses at once when no chain of single steps joins the stance to the
    goal: surfaces joined where some foothold of one is within a step's reach
    (length and height) of a foothold of the other. Names the gap."""
    reach = math.hypot(limits.max_forward, limits.max_width)
    sup = cands.support.copy()
    sup[:2] = START
    names = sorted(set(sup.tolist()))
    groups = {s: np.flatnonzero(sup == s) for s in names}
    goal_sup = {int(goals["left"].support[0]), int(goals["right"].support[0])}

    trees = {g: cKDTree(cands.P[idx, :2]) for g, idx in groups.items()}
    z_range = {g: (cands.P[idx, 2].min(), cands.P[idx, 2].max()) for g, idx in groups.items()}

    def gap(a: int, b: int) -> tuple[float, float]:
        """The shortest reach between the surfaces' footholds and the least
        height change between them: (0, 0) when a step may join them."""
        d, j = trees[b].query(cands.P[groups[a], :2])
        i = int(np.argmin(d))
        (lo_a, hi_a), (lo_b, hi_b) = z_range[a], z_range[b]
        dz = max(0.0, lo_b - hi_a, lo_a - hi_b)
        if d[i] <= reach and dz <= limits.max_height_change:
            return 0.0, 0.0
        return float(d[i]), float(cands.P[groups[b][j[i]], 2] - cands.P[groups[a][i], 2])

    reached, frontier = {START}, [START]
    while frontier:
        a = frontier.pop()
        for b in names:
            if b not in reached and gap(a, b)[0] == 0.0:
                reached.add(b)
                frontier.append(b)
    if goal_sup <= reached:
        return
    goal_xy = np.mean([goals["left"].P[0, :2], goals["right"].P[0, :2]], axis=0)

    def to_goal(s: int) -> float:
        return float(np.min(np.linalg.norm(cands.P[groups[s], :2] - goal_xy, axis=1)))

    best = None
    for a in reached:
        for b in names:
            if b in reached or to_goal(b) >= to_goal(a):
                continue
            d, dz = gap(a, b)
            score = d + 2.0 * max(0.0, abs(dz) - limits.max_height_change)
            if best is None or score < best[0]:
                best = (score, a, b, d, dz)
    if best is None:
        goal_name = terrain.support_name(min(goal_sup - reached))
        raise PlanRefused(f"footsteps on surfaces: no step reaches the goal on {goal_name}; fit the surfaces "
                          "between, or choose a goal nearer")
    _, a, b, d, dz = best
    if GROUND in (a, b):
        edge = 0.0
    else:
        near = np.array([start.P["left"][:2], start.P["right"][:2]]) if a == START else terrain.footprints[a]
        edge = _distance(near, terrain.footprints[b])
    raise PlanRefused(f"footsteps on surfaces: no path to the goal: from {terrain.support_name(a)} the next surface "
                      f"toward the goal, {terrain.support_name(b)}, is {edge:.2f} m away and {dz:+.2f} m up (its "
                      f"nearest footholds {d:.2f} m away); a step reaches {reach:.2f} m and "
                      f"{limits.max_height_change:g} m up or down: fit a surface between them (or refit these), "
                      "or choose a goal short of the gap")


def _search(cands: _Candidates, limits: StepLimits, width: float, max_expansions: int,
            terrain: _Terrain) -> list[tuple[str, int]]:
    """Weighted A* over (foot that just landed, other foot) pairs of footholds.
    Returns the steps as (side, foothold index)."""
    e, ey = SAFETY
    P, yaw, penalty = cands.P, cands.yaw, cands.penalty
    goal_index = {"left": 2, "right": 3}  # _candidates puts the goal footholds after the start soles
    g_xy = {s: P[goal_index[s], :2] for s in ("left", "right")}
    g_yaw = {s: yaw[goal_index[s]] for s in ("left", "right")}
    dist = {s: np.linalg.norm(P[:, :2] - g_xy[s], axis=1) + 0.3 * np.abs(_wrap(yaw - g_yaw[s]))
            for s in ("left", "right")}
    cos_yaw, sin_yaw = np.cos(yaw), np.sin(yaw)
    tilted = cands.R[:, 2, 2] < math.cos(TILTED_SURFACE)  # check_steps' max_tilted_travel
    stride = limits.max_forward + limits.max_backward
    weight = 6.0
    other = {"left": "right", "right": "left"}

    def h(landed: str, a: int, b: int) -> float:
        return weight * (dist[landed][a] + dist[other[landed]][b]) / stride

    tie = itertools.count()
    heap: list = []
    best_g: dict = {}
    parent: dict = {}
    for landed, a, b in (("left", 0, 1), ("right", 1, 0)):
        key = (landed, a, b)
        best_g[key] = 0.0
        parent[key] = None
        heapq.heappush(heap, (h(landed, a, b), next(tie), 0.0, key))
    expansions = 0
    while heap:
        _, _, g, key = heapq.heappop(heap)
        if g > best_g[key]:
            continue
        landed, a, b = key
        if a == goal_index[landed] and b == goal_index[other[landed]]:
            return _path(parent, key)
        expansions += 1
        if expansions > max_expansions:
            break
        moving = other[landed]
        # In the stance foot's level heading frame, as check_steps measures.
        v = P - P[a]
        ca, sa = cos_yaw[a], sin_yaw[a]
        d = np.column_stack([ca * v[:, 0] + sa * v[:, 1], -sa * v[:, 0] + ca * v[:, 1], v[:, 2]])
        lateral = d[:, 1] if moving == "left" else -d[:, 1]
        turn = _wrap(yaw - yaw[a])
        toe_in = -turn if moving == "left" else turn
        ok = ((d[:, 0] >= -limits.max_backward + e) & (d[:, 0] <= limits.max_forward - e)
              & (lateral >= limits.min_width + e) & (lateral <= limits.max_width - e)
              & (np.abs(d[:, 2]) <= limits.max_height_change - e)
              & (np.abs(turn) <= limits.max_yaw - ey) & (toe_in <= MAX_TOE_IN)
              & (np.abs(P[:, 2] - P[b, 2]) <= limits.max_height_change - e))
        # How far the moving foot swings, from where it stands (check_steps' travel limits).
        travel = np.linalg.norm(P[:, :2] - P[b, :2], axis=1)
        rise = P[:, 2] - P[b, 2]
        longest = np.where(rise > CLIMB_HEIGHT, limits.max_climb_travel,
                           np.where(rise < -CLIMB_HEIGHT, limits.drop_travel(-rise), limits.max_swing_travel))
        tilted_pair = tilted | tilted[b]
        longest = np.where(tilted_pair, np.minimum(longest, limits.max_tilted_travel), longest)
        ok &= travel <= longest - e
        ok[:2] = False
        ok[goal_index[landed]] = False  # the moving foot does not go to the stance foot's goal
        nxt = np.flatnonzero(ok)
        if not len(nxt):
            continue
        cost = (1.0 + 0.5 * np.abs(lateral[nxt] - width) + 0.3 * np.abs(d[nxt, 2]) + penalty[nxt]
                + 0.2 * travel[nxt] + TURN_COST * np.abs(turn[nxt]))
        for c, step_cost in zip(nxt.tolist(), cost.tolist()):
            k2 = (moving, c, a)
            g2 = g + step_cost
            if g2 < best_g.get(k2, math.inf):
                best_g[k2] = g2
                parent[k2] = key
                heapq.heappush(heap, (g2 + h(moving, c, a), next(tie), g2, k2))
    reached = sorted({terrain.support_name(int(cands.support[k[1]])) for k in best_g if cands.support[k[1]] != START})
    why = "the search ran out of its budget" if expansions > max_expansions else "no sequence of steps gets there"
    raise PlanRefused(f"footsteps on surfaces: no path to the goal ({why}; the steps reached "
                      f"{', '.join(reached) or 'no surface'}); check that each surface toward the goal is within a "
                      "step of the last, or choose a nearer goal")


def _path(parent: dict, key) -> list[tuple[str, int]]:
    out = []
    while parent[key] is not None:
        out.append((key[0], key[1]))
        key = parent[key]
    return out[::-1]


__all__ = ["SupportTop", "box_top", "plan_on_surfaces", "sole_points_in_sole_frames", "sole_rectangle"]
