"""The courses' ground truth, read from a sim's plant, and whether a run
reached its goal (the success the issue's experiment counts).

``course_truth`` gives the support surfaces' true tops (what the fits and
the footstep planner are checked against); ``terrain_field`` and
``egress_truth`` the rest of a course a goal is measured on; and
``course_outcome`` says, from the robot's true state and the plant's
contacts, whether the robot stands at the course's goal and if not, why
not. The plant context must be the sim's (a diagram's, with its scene
graph): the tops' sizes are their geometry's and the contacts the plant's.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from pydrake.geometry import Box
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex

from drake_director.config.robot_config import RobotConfig, load_robot_config
from drake_director.config.scenario import make_package_map
from drake_director.experiments.courses import COURSES, CourseName

ROBOT_FILE = "package://drake_director_models/atlas/robot.yaml"


@dataclass(frozen=True)
class SurfaceTop:
    """A support surface's true top face."""

    name: str
    """The model instance it is (``terrain_cell_2_3``, ``stair_step_1``, ``stair_landing``, ``platform``)."""
    X_WT: RigidTransform
    """The top face's centre; z its normal, x and y along its sides."""
    size: tuple[float, float]
    """The face's extent along x and y [m]."""

    def corners(self) -> np.ndarray:
        """The face's four corners in the world, counter-clockwise about z."""
        hx, hy = np.asarray(self.size) / 2
        return np.array([self.X_WT @ np.array([x, y, 0.0]) for x, y in ((hx, hy), (-hx, hy), (-hx, -hy),
                                                                         (hx, -hy))])

    def holds(self, points_W: np.ndarray, *, margin: float = 0.0, height_tolerance: float = 0.02) -> bool:
        """Whether every point lies on the face: within ``height_tolerance`` of
        its plane and at least ``margin`` inside its outline (a negative
        margin allows that much overhang)."""
        p_T = self.X_WT.inverse().multiply(np.atleast_2d(points_W).T).T
        inside = np.all(np.abs(p_T[:, :2]) <= np.asarray(self.size) / 2 - margin, axis=1)
        return bool(np.all(inside & (np.abs(p_T[:, 2]) <= height_tolerance)))


@dataclass(frozen=True)
class TerrainField:
    """The terrain field's frame and extent: what "past the field" is measured from."""

    X_WF: RigidTransform
    """terrain::origin: on the ground at the middle of the near edge, x across the field."""
    far_edge: float
    """The far edge's distance along x from the frame (the cells' farthest corner) [m]."""
    tops: tuple[SurfaceTop, ...]


@dataclass(frozen=True)
class EgressTruth:
    X_WE: RigidTransform
    """The running board's top edge (platform::platform): its middle, x into the board, z up."""
    height: float
    """The board's top above the ground [m]."""
    footprint: np.ndarray
    """The vehicle's footprint on the ground, the board included: its corners (x, y), counter-clockwise."""

    def distance_outside(self, p_W: np.ndarray) -> float:
        """How far a point lies outside the footprint (negative: inside) [m], in the ground plane."""
        return _outside(self.footprint, np.asarray(p_W)[:2])


def _outside(polygon: np.ndarray, p: np.ndarray) -> float:
    """Signed distance from a convex counter-clockwise polygon (positive outside)."""
    edges = np.roll(polygon, -1, axis=0) - polygon
    normals = np.column_stack([edges[:, 1], -edges[:, 0]]) / np.linalg.norm(edges, axis=1)[:, None]
    offsets = np.einsum("ij,ij->i", p[None, :] - polygon, normals)
    if np.all(offsets <= 0.0):
        return float(np.max(offsets))
    t = np.clip(np.einsum("ij,ij->i", p[None, :] - polygon, edges) / np.einsum("ij,ij->i", edges, edges), 0, 1)
    return float(np.min(np.linalg.norm(p[None, :] - (polygon + t[:, None] * edges), axis=1)))


def _check_task(task: str) -> None:
    if task not in COURSES:
        raise ValueError(f"no course named '{task}'; valid choices are {', '.join(COURSES)}")


def _instances(plant: MultibodyPlant, prefix: str) -> list[str]:
    """The names of the plant's model instances that start with ``prefix``, sorted."""
    names = (plant.GetModelInstanceName(ModelInstanceIndex(k)) for k in range(plant.num_model_instances()))
    return sorted(n for n in names if n.startswith(prefix))


def _box_of(plant: MultibodyPlant, context, instance_name: str, body_name: str):
    """(the body, its one collision box): a support surface's model."""
    if not plant.HasModelInstanceNamed(instance_name):
        raise ValueError(f"the plant has no model '{instance_name}': is this the course's scenario?")
    body = plant.GetBodyByName(body_name, plant.GetModelInstanceByName(instance_name))
    inspector = plant.get_geometry_query_input_port().Eval(context).inspector()
    boxes = [shape for shape in (inspector.GetShape(g) for g in plant.GetCollisionGeometriesForBody(body))
             if isinstance(shape, Box)]
    if len(boxes) != 1:
        raise ValueError(f"'{instance_name}' has {len(boxes)} boxes; a support surface's model has one")
    return body, boxes[0]


def _top(plant: MultibodyPlant, context, instance_name: str, body_name: str) -> SurfaceTop:
    """A slab's top (world_models._top_slab: its body frame is the top's centre), sized by its box."""
    body, box = _box_of(plant, context, instance_name, body_name)
    return SurfaceTop(instance_name, body.EvalPoseInWorld(context), (box.width(), box.depth()))


def course_truth(plant: MultibodyPlant, context, task: CourseName) -> list[SurfaceTop]:
    """The course's support surfaces' true tops: terrain, its cells by row
    (near first) and column (right first); stairs, the treads bottom up,
    then the landing; egress, the running board."""
    _check_task(task)
    if task == "terrain":
        return [_top(plant, context, n, "terrain_cell") for n in _instances(plant, "terrain_cell_")]
    if task == "stairs":
        return ([_top(plant, context, n, "stair_step") for n in _instances(plant, "stair_step_")]
                + [_top(plant, context, "stair_landing", "stair_landing")])
    # The board (the platform affordance): its frame on the top's front edge, its box running back along x.
    body, box = _box_of(plant, context, "platform", "platform")
    X_WT = body.EvalPoseInWorld(context) @ RigidTransform([box.width() / 2, 0.0, 0.0])
    return [SurfaceTop("platform", X_WT, (box.width(), box.depth()))]


def terrain_field(plant: MultibodyPlant, context) -> TerrainField:
    tops = tuple(course_truth(plant, context, "terrain"))
    X_WF = plant.GetBodyByName("origin", plant.GetModelInstanceByName("terrain")).EvalPoseInWorld(context)
    corners = np.vstack([t.corners() for t in tops])
    far = float(np.max((corners - X_WF.translation()) @ X_WF.rotation().col(0)))
    return TerrainField(X_WF, far, tops)


def egress_truth(plant: MultibodyPlant, context) -> EgressTruth:
    for name in ("platform", "vehicle"):
        if not plant.HasModelInstanceNamed(name):
            raise ValueError(f"the plant has no model '{name}': is this the egress scenario?")
    X_WE = plant.GetBodyByName("platform", plant.GetModelInstanceByName("platform")).EvalPoseInWorld(context)
    vehicle = plant.GetModelInstanceByName("vehicle")
    footprint = np.array([plant.GetFrameByName(f"footprint_{k}", vehicle).CalcPoseInWorld(context).translation()[:2]
                          for k in range(4)])
    if _signed_area(footprint) < 0:
        footprint = footprint[::-1]
    return EgressTruth(X_WE, float(X_WE.translation()[2]), footprint)


def _signed_area(polygon: np.ndarray) -> float:
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


# -- contacts and outcomes ------------------------------------------------------------------------
@dataclass(frozen=True)
class Contact:
    robot_body: str
    other: str
    """The course's body it touches, ``model::body``."""


def course_contacts(plant: MultibodyPlant, context, robot: RobotConfig) -> list[Contact]:
    """The robot's bodies in contact with anything not the robot (the course,
    the ground), from the plant's contact results."""
    robot_instance = plant.GetBodyByName(robot.base_link).model_instance()
    results = plant.get_contact_results_output_port().Eval(context)
    pairs = [(results.point_pair_contact_info(k).bodyA_index(), results.point_pair_contact_info(k).bodyB_index())
             for k in range(results.num_point_pair_contacts())]
    if results.num_hydroelastic_contacts():
        inspector = plant.get_geometry_query_input_port().Eval(context).inspector()
        for k in range(results.num_hydroelastic_contacts()):
            surface = results.hydroelastic_contact_info(k).contact_surface()
            pairs.append(tuple(plant.GetBodyFromFrameId(inspector.GetFrameId(g)).index()
                               for g in (surface.id_M(), surface.id_N())))
    found = set()
    for a, b in pairs:
        body_a, body_b = plant.get_body(a), plant.get_body(b)
        mine_a, mine_b = body_a.model_instance() == robot_instance, body_b.model_instance() == robot_instance
        if mine_a == mine_b:
            continue
        mine, other = (body_a, body_b) if mine_a else (body_b, body_a)
        found.add(Contact(mine.name(), f"{plant.GetModelInstanceName(other.model_instance())}::{other.name()}"))
    return sorted(found, key=lambda c: (c.robot_body, c.other))


@dataclass(frozen=True)
class GoalTolerances:
    """What counts as reaching a course's goal, and why."""

    on_surface: float = 0.02
    """A sole point within this of a surface's plane is on it [m] (a centimetre of sink and jitter, doubled)."""
    standing: float = 0.7
    """The pelvis at least this above the feet is standing [m] (Atlas stands at 0.85; a fall or a deep squat
    is below)."""
    clear_of_vehicle: float = 0.3
    """Egress: every sole point at least this outside the vehicle's footprint [m] (a step clear of the
    board, the arms' reach from its edge)."""


@dataclass(frozen=True)
class CourseOutcome:
    task: str
    success: bool
    reasons: tuple[str, ...]
    """Why not, one line per unmet condition, each saying where the robot is; empty on success."""
    at_goal: bool
    standing: bool
    touching: tuple[Contact, ...]
    """The robot's bodies other than its feet touching the course or the ground (now or earlier)."""


def course_outcome(task: CourseName, plant: MultibodyPlant, context, *, robot: RobotConfig | None = None,
                   touched: Iterable[Contact] = (), tolerances: GoalTolerances = GoalTolerances()) -> CourseOutcome:
    """Whether the robot stands at the course's goal, from the sim's ground truth.

    terrain: the pelvis past the field's far edge, both feet on the ground
    beyond it; stairs: both feet on the landing; egress: both feet on the
    ground clear of the vehicle's footprint. In every case standing (the
    pelvis ``standing`` above the feet) and no body but the feet touching the
    course or the ground: now (the plant's contacts) or in ``touched``, what
    a caller polling ``course_contacts`` during the run saw."""
    _check_task(task)
    robot = robot or load_robot_config(make_package_map().ResolveUrl(ROBOT_FILE))
    soles = {side: _sole_points(plant, context, robot, side) for side in robot.feet}
    pelvis = plant.GetBodyByName(robot.base_link).EvalPoseInWorld(context).translation()
    reasons: list[str] = []
    if task == "terrain":
        field = terrain_field(plant, context)
        x_F = field.X_WF.rotation().col(0)
        past = (pelvis - field.X_WF.translation()) @ x_F - field.far_edge
        if past <= 0.0:
            reasons.append(f"the pelvis is {-past:.2f} m short of the terrain's far edge")
        for side, p in soles.items():
            short = field.far_edge - float(np.min((p - field.X_WF.translation()) @ x_F))
            if short >= 0.0:
                reasons.append(f"the {side} foot is {short:.2f} m short of the ground beyond the terrain")
            elif np.max(np.abs(p[:, 2])) > tolerances.on_surface:
                reasons.append(f"the {side} foot is beyond the terrain but {np.max(np.abs(p[:, 2])):.2f} m off "
                               f"the ground")
    elif task == "stairs":
        landing = course_truth(plant, context, "stairs")[-1]
        for side, p in soles.items():
            if not landing.holds(p, height_tolerance=tolerances.on_surface):
                reasons.append(f"the {side} foot is not on the landing ({_where(landing, p)})")
    else:
        vehicle = egress_truth(plant, context)
        for side, p in soles.items():
            clear = min(vehicle.distance_outside(q) for q in p)
            if np.max(np.abs(p[:, 2])) > tolerances.on_surface:
                reasons.append(f"the {side} foot is not on the ground ({np.min(p[:, 2]):.2f} m above it)")
            if clear < tolerances.clear_of_vehicle:
                where = "inside" if clear < 0 else f"{clear:.2f} m from"
                reasons.append(f"the {side} foot is {where} the vehicle's footprint (needs "
                               f"{tolerances.clear_of_vehicle:.2f} m clear)")
    at_goal = not reasons
    feet_height = float(np.mean([p[:, 2].mean() for p in soles.values()]))
    standing = pelvis[2] - feet_height >= tolerances.standing
    if not standing:
        reasons.append(f"not standing: the pelvis is {pelvis[2] - feet_height:.2f} m above the feet "
                       f"(standing is {tolerances.standing:.2f} m or more)")
    feet = {foot.link for foot in robot.feet.values()}
    touching = tuple(sorted({c for c in (*touched, *course_contacts(plant, context, robot))
                             if c.robot_body not in feet}, key=lambda c: (c.robot_body, c.other)))
    if touching:
        reasons.append("touching the course with more than the feet: "
                       + ", ".join(f"{c.robot_body} on {c.other}" for c in touching))
    return CourseOutcome(task, not reasons, tuple(reasons), at_goal, bool(standing), touching)


def _sole_points(plant: MultibodyPlant, context, robot: RobotConfig, side: str) -> np.ndarray:
    foot = robot.feet[side]
    X_WF = plant.GetBodyByName(foot.link).EvalPoseInWorld(context)
    return np.array([X_WF @ np.asarray(p, dtype=float) for p in foot.sole_points])


def _where(top: SurfaceTop, p_W: np.ndarray) -> str:
    p_T = top.X_WT.inverse().multiply(np.atleast_2d(p_W).T).T
    below = -float(np.mean(p_T[:, 2]))
    out = float(np.max(np.abs(p_T[:, :2]) - np.asarray(top.size) / 2))
    parts = []
    if abs(below) > 0.0:
        parts.append(f"{abs(below):.2f} m {'below' if below > 0 else 'above'} it")
    if out > 0.0:
        parts.append(f"{out:.2f} m outside its edge")
    return ", ".join(parts) or "on it"


__all__ = ["Contact", "CourseOutcome", "EgressTruth", "GoalTolerances", "SurfaceTop", "TerrainField",
           "course_contacts", "course_outcome", "course_truth", "egress_truth", "terrain_field"]
