"""A walk through a narrow opening (a door's frame) with the body clear of it.

Atlas's shoulders with its arms in are 0.85 m across and its frame 0.77 m
deep (the backpack), so a 0.9 m door frame leaves 2 cm a side walking
straight through and more turned sideways: the path is chosen, not given.
The robot's outline in the posture it walks in (every collision geometry
but the feet, seen from above: its convex hull, which errs on the wide
side) is scored against the obstacles (the frame's jambs, the open door's
leaf: upright boxes, seen from above) along straight crossings of the
opening, one per body yaw relative to the crossing and offset across it;
the crossing whose least clearance is largest wins (the smaller turn on a
tie within a centimetre). Its path (walk to a point before the opening,
turning to that yaw; step across; walk on to the goal, turning back) is
then checked in 3D, every few centimetres, with Drake's signed distances
between the robot's collision geometry and the boxes: the clearance the
plan reports. Footsteps follow the path leg by leg (the flat planner).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.geometry import Box, Capsule, CollisionFilterDeclaration, Cylinder, GeometrySet, Role, Sphere
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, CoulombFriction
from pydrake.systems.framework import DiagramBuilder
from scipy.spatial import ConvexHull

from drake_director.config.robot_config import RobotConfig, StepLimits
from drake_director.control.walking import Footstep
from drake_director.planning.collision import BoxObstacle
from drake_director.planning.footsteps import plan_footsteps
from drake_director.robot.plant import add_robot

YAWS_DEG = (0.0, 15.0, -15.0, 30.0, -30.0, 45.0, -45.0, 60.0, -60.0, 75.0, -75.0, 90.0, -90.0)
"""Body yaws tried, relative to the crossing's heading (smaller turns first: they win ties)."""
OFFSET_STEP = 0.01
"""m, between the offsets tried across the opening."""
PATH_STEP = 0.03
"""m, between the poses checked along a path."""
EDGE_SAMPLE = 0.015
"""m, between the points sampled along the outline's edges (thinner than any obstacle: a box crossing an
edge between two samples would go unseen)."""
TIE = 0.01
"""m: crossings this close in clearance count as equal; the smaller turn wins."""


class PassageBlocked(ValueError):
    """No crossing keeps the clearance; the message says how close the best came."""


@dataclass(frozen=True)
class Opening:
    """The opening to cross: ``X_WP`` at its bottom middle on the face the
    robot starts before, x out of that face (toward the robot), y across the
    opening, z up; the robot turns ``before`` m in front of that face and
    stands on after the crossing ``beyond`` m past it."""

    X_WP: RigidTransform
    half_width: float
    before: float = 0.75
    beyond: float = 1.1


@dataclass
class PassagePlan:
    steps: list[Footstep]
    yaw: float
    """rad, the body's yaw relative to the crossing's heading while it crosses."""
    offset: float
    """m, the crossing's line across the opening (P's y)."""
    clearance: float
    """m, the least 3D distance between the robot and the obstacles along the path."""
    path: list[RigidTransform]
    """The stance frames (mid-soles, heading) checked along the path."""

    def summary(self) -> str:
        turn = f"turned {math.degrees(self.yaw):+.0f} deg" if abs(self.yaw) > 1e-6 else "facing ahead"
        return (f"{len(self.steps)} footsteps through the opening, {turn}, {100 * self.offset:+.0f} cm off its middle; "
                f"clearance {100 * self.clearance:.1f} cm")


def _outline_points(shape, X: RigidTransform) -> np.ndarray:
    """Points bounding a collision shape at pose X (world), for its outline from above."""
    circle = np.array([[math.cos(a), math.sin(a), 0.0] for a in np.linspace(0, 2 * math.pi, 12, endpoint=False)])
    if isinstance(shape, Box):
        half = np.array([shape.width(), shape.depth(), shape.height()]) / 2
        corners = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)]) * half
        return (X.rotation().matrix() @ corners.T).T + X.translation()
    if isinstance(shape, Sphere):
        return X.translation() + shape.radius() * circle
    if isinstance(shape, (Capsule, Cylinder)):
        ends = [X @ np.array([0.0, 0.0, z]) for z in (-shape.length() / 2, shape.length() / 2)]
        return np.vstack([end + shape.radius() * circle for end in ends])
    raise ValueError(f"no outline for a {type(shape).__name__} collision shape")


def _densified(hull: np.ndarray, step: float) -> np.ndarray:
    """A closed polygon's vertices and points along its edges every ``step``."""
    out = []
    for a, b in zip(hull, np.roll(hull, -1, axis=0)):
        n = max(1, int(math.ceil(np.linalg.norm(b - a) / step)))
        out.extend(a + (b - a) * (k / n) for k in range(n))
    return np.array(out)


def _rect_distance(points: np.ndarray, centre: np.ndarray, R: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Signed distance of 2D points (..., 2) to an oriented rectangle (negative inside)."""
    local = (points - centre) @ R  # R's columns: the rectangle's axes
    outside = np.abs(local) - half
    return np.linalg.norm(np.maximum(outside, 0.0), axis=-1) + np.minimum(np.max(outside, axis=-1), 0.0)


def _polygon_distance(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Signed distance of 2D points (..., 2) to a convex CCW polygon (negative inside)."""
    a, b = polygon, np.roll(polygon, -1, axis=0)
    edge = b - a
    rel = points[..., None, :] - a
    t = np.clip(np.sum(rel * edge, axis=-1) / np.sum(edge * edge, axis=-1), 0.0, 1.0)
    nearest = np.linalg.norm(rel - t[..., None] * edge, axis=-1).min(axis=-1)
    cross = edge[:, 0] * rel[..., 1] - edge[:, 1] * rel[..., 0]
    inside = np.all(cross >= 0.0, axis=-1)
    return np.where(inside, -nearest, nearest)


class PassagePlanner:
    """The robot's collision geometry and the obstacles in one scene (built
    per request: the obstacles are the request's)."""

    def __init__(self, robot: RobotConfig, obstacles: list[BoxObstacle]):
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
        self.robot = robot
        self.instance = add_robot(plant, robot)
        self.obstacles = obstacles
        for ob in obstacles:
            plant.RegisterCollisionGeometry(plant.world_body(), ob.X_WB, Box(*ob.size), ob.name,
                                            CoulombFriction(1.0, 1.0))
        plant.Finalize()
        self.plant, self.scene_graph = plant, scene_graph
        self.diagram = builder.Build()
        self.context = self.diagram.CreateDefaultContext()
        self.plant_context = plant.GetMyMutableContextFromRoot(self.context)
        self.sg_context = scene_graph.GetMyContextFromRoot(self.context)
        inspector = scene_graph.model_inspector()
        feet = {plant.GetBodyByName(f.link).index() for f in robot.feet.values()}
        self.body_geometries = []
        for body in (plant.get_body(b) for b in plant.GetBodyIndices(self.instance)):
            if body.index() in feet:
                continue
            self.body_geometries += plant.GetCollisionGeometriesForBody(body)
        # Only the body against the obstacles: not itself, not the feet.
        manager = scene_graph.collision_filter_manager(self.sg_context)
        everything = GeometrySet(list(inspector.GetAllGeometryIds(Role.kProximity)))
        manager.Apply(CollisionFilterDeclaration().ExcludeWithin(GeometrySet(self.body_geometries)))
        foot_set = GeometrySet([g for b in feet for g in plant.GetCollisionGeometriesForBody(plant.get_body(b))])
        manager.Apply(CollisionFilterDeclaration().ExcludeBetween(foot_set, everything))
        self._inspector = inspector

    def set_posture(self, q: np.ndarray) -> None:
        self.plant.SetPositions(self.plant_context, q)

    def stance_frame(self) -> RigidTransform:
        """Mid-soles, heading between the feet's (as the footstep planner moves it), z on the ground."""
        soles = self.soles()
        p = (soles["left"].translation() + soles["right"].translation()) / 2
        yaws = [math.atan2(X.rotation().matrix()[1, 0], X.rotation().matrix()[0, 0]) for X in soles.values()]
        yaw = yaws[0] + math.remainder(yaws[1] - yaws[0], 2 * math.pi) / 2
        return RigidTransform(RotationMatrix.MakeZRotation(yaw), p)

    def soles(self) -> dict[str, RigidTransform]:
        return {side: self.plant.GetFrameByName(f.sole_frame).CalcPoseInWorld(self.plant_context)
                for side, f in self.robot.feet.items()}

    def outline(self) -> tuple[np.ndarray, np.ndarray, tuple[float, float]]:
        """The body's outline from above in the stance frame: its convex
        hull (CCW) with points along its edges every EDGE_SAMPLE, the hull,
        and the heights [m above the soles] the body spans."""
        query = self.scene_graph.get_query_output_port().Eval(self.sg_context)
        X_SW = self.stance_frame().inverse()
        points = []
        for gid in self.body_geometries:
            points.append(_outline_points(self._inspector.GetShape(gid), X_SW @ query.GetPoseInWorld(gid)))
        points = np.vstack(points)
        xy = points[:, :2]
        hull = xy[ConvexHull(xy).vertices]
        return _densified(hull, EDGE_SAMPLE), hull, (float(points[:, 2].min()), float(points[:, 2].max()))

    def clearance_3d(self, X_WS: RigidTransform) -> float:
        """The least distance [m] between the body (posture as set) standing
        with its stance frame at X_WS and the obstacles (negative: into them)."""
        base = self.plant.GetBodyByName(self.robot.base_link)
        X_now = self.stance_frame()
        X_WB = base.EvalPoseInWorld(self.plant_context)
        q_saved = self.plant.GetPositions(self.plant_context).copy()
        self.plant.SetFreeBodyPose(self.plant_context, base, X_WS @ X_now.inverse() @ X_WB)
        query = self.scene_graph.get_query_output_port().Eval(self.sg_context)
        pairs = query.ComputeSignedDistancePairwiseClosestPoints(max_distance=0.5)
        self.plant.SetPositions(self.plant_context, q_saved)
        return min((p.distance for p in pairs), default=0.5)


def _obstacle_rects(obstacles: list[BoxObstacle], X_PW: RigidTransform, floor: float, top: float):
    """The obstacles from above, in the opening's frame P: (centre, axes, half sizes) of those
    that reach into the body's heights [floor, top] (world z)."""
    rects = []
    for ob in obstacles:
        X = X_PW @ ob.X_WB
        half = np.asarray(ob.size, dtype=float) / 2
        corners = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)]) * half
        z = (ob.X_WB.rotation().matrix() @ corners.T)[2] + ob.X_WB.translation()[2]
        if z.max() < floor or z.min() > top:
            continue  # a header above the head, a sill under the knees: not the outline's concern
        R = X.rotation().matrix()
        yaw = math.atan2(R[1, 0], R[0, 0])
        axes = RotationMatrix.MakeZRotation(yaw).matrix()[:2, :2]
        # An upright box turned about z: its outline is its x-y rectangle.
        rects.append((X.translation()[:2], axes, half[:2]))
    return rects


def _crossing_clearances(outline: np.ndarray, hull: np.ndarray, rects, opening: Opening, yaw: float,
                         offsets: np.ndarray) -> np.ndarray:
    """Per offset, the least 2D clearance of the outline (stance frame) crossing the opening along P's -x
    on that offset, turned ``yaw`` from the crossing's heading."""
    heading = math.pi + yaw  # P's -x, turned
    R = RotationMatrix.MakeZRotation(heading).matrix()[:2, :2]
    body, body_hull = outline @ R.T, hull @ R.T
    xs = np.arange(opening.before, -opening.beyond - 1e-9, -PATH_STEP)
    centres = np.stack(np.meshgrid(offsets, xs, indexing="ij"), axis=-1)[..., ::-1]  # (offsets, xs, [x, y])
    least = np.full(len(offsets), np.inf)
    for centre, axes, half in rects:
        points = centres[:, :, None, :] + body  # (offsets, xs, points, 2)
        d_body = _rect_distance(points, centre, axes, half).min(axis=(1, 2))
        corners = centre + (np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * half) @ axes.T
        rel = corners[None, None, :, :] - centres[:, :, None, :]
        d_corners = _polygon_distance(rel, body_hull).min(axis=(1, 2))
        least = np.minimum(least, np.minimum(d_body, d_corners))
    return least


def _path(start: RigidTransform, legs: list[tuple[np.ndarray, float]]) -> list[RigidTransform]:
    """Stance frames every PATH_STEP along straight legs (position and yaw
    interpolated together, as the footstep planner moves the mid-soles)."""
    out, p, yaw = [start], start.translation()[:2], math.atan2(start.rotation().matrix()[1, 0],
                                                               start.rotation().matrix()[0, 0])
    z = start.translation()[2]
    for goal, goal_yaw in legs:
        turn = math.remainder(goal_yaw - yaw, 2 * math.pi)
        n = max(1, int(math.ceil(max(np.linalg.norm(goal - p) / PATH_STEP, abs(turn) / 0.1))))
        for k in range(1, n + 1):
            s = k / n
            out.append(RigidTransform(RotationMatrix.MakeZRotation(yaw + s * turn), [*(p + s * (goal - p)), z]))
        p, yaw = np.asarray(goal, dtype=float), yaw + turn
    return out


def plan_passage(planner: PassagePlanner, q: np.ndarray, opening: Opening, goal_xy: np.ndarray, goal_yaw: float,
                 limits: StepLimits, min_distance: float) -> PassagePlan:
    """Footsteps from the robot's stance (posture ``q``, kept while it
    walks) through ``opening`` to the goal, every pose along the path at
    least ``min_distance`` from the obstacles (PassageBlocked says how
    close the best crossing came otherwise)."""
    planner.set_posture(q)
    start = planner.stance_frame()
    outline, hull, (low, high) = planner.outline()
    X_WP, X_PW = opening.X_WP, opening.X_WP.inverse()
    ground = start.translation()[2]
    rects = _obstacle_rects(planner.obstacles, X_PW, ground + low, ground + high + min_distance)
    spread = max(0.0, opening.half_width - 0.2)
    offsets = np.arange(-spread, spread + 1e-9, OFFSET_STEP) if spread > 0 else np.zeros(1)
    best = None
    for yaw_deg in YAWS_DEG:
        yaw = math.radians(yaw_deg)
        least = _crossing_clearances(outline, hull, rects, opening, yaw, offsets)
        k = int(np.argmax(least))
        if best is None or least[k] > best[0] + TIE:
            best = (float(least[k]), yaw, float(offsets[k]))
    clear2d, yaw, offset = best
    if clear2d < min_distance:
        raise PassageBlocked(f"no way through the opening keeps {100 * min_distance:.0f} cm clear: the best, "
                             f"turned {math.degrees(yaw):+.0f} deg, comes within {100 * clear2d:.1f} cm of it. Open "
                             "the door wider, fold the arms in, or refit the door and its frame")
    heading = math.atan2(X_WP.rotation().matrix()[1, 0], X_WP.rotation().matrix()[0, 0]) + math.pi
    before = (X_WP @ np.array([opening.before, offset, 0.0]))[:2]
    # Past the opening the body turns back toward the goal where it clears
    # what it passed (an open door's leaf reaches into the room): the
    # nearest of these that does.
    tried = []
    for beyond_m in (opening.beyond, opening.beyond + 0.2, opening.beyond + 0.4):
        beyond = (X_WP @ np.array([-beyond_m, offset, 0.0]))[:2]
        legs = [(before, heading + yaw), (beyond, heading + yaw), (np.asarray(goal_xy, dtype=float), goal_yaw)]
        path = _path(start, legs)
        distances = [planner.clearance_3d(X) for X in path]
        clearance = min(distances)
        if clearance >= min_distance:
            break
        worst = path[int(np.argmin(distances))].translation()
        tried.append(f"{100 * clearance:.1f} cm at {np.round(X_PW @ worst, 2)[:2].tolist()} (opening frame)")
    else:
        raise PassageBlocked(f"the way through the opening turned {math.degrees(yaw):+.0f} deg comes within "
                             f"{'; '.join(tried)} of it (the path must keep {100 * min_distance:.0f} cm). Open the "
                             "door wider, fold the arms in, or start from nearer the opening's middle")
    steps: list[Footstep] = []
    soles = planner.soles()
    for goal, leg_yaw in legs:
        leg = plan_footsteps(soles, goal, leg_yaw, limits)
        steps += leg
        soles = {**soles, **{s.side: s.X_WS for s in leg[-2:]}}
    return PassagePlan(steps, yaw, offset, clearance, path)


__all__ = ["Opening", "PassageBlocked", "PassagePlan", "PassagePlanner", "plan_passage"]
