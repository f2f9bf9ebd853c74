"""Sensed scenes for the fits' tests and benchmarks: objects given as
affordances (their geometry is what the sim's models are generated from),
the ground, and the head's LIDAR and camera placed to look at a target.
The ground-truth affordances travel with the scene.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import open3d as o3d
from pydrake.geometry import Box
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_director.core.affordances import Affordance
from drake_director.perception.camera_model import CameraModel
from drake_director.perception.lidar import SpinningLidar
from drake_director.perception.raycast_world import RaycastWorld, shape_mesh, transformed
from drake_director.config.sensor_settings import CameraSettings, LidarSettings

HEAD_HEIGHT = 1.65
"""Height [m] of the head's sensors above the robot's feet."""
CAMERA_OFFSET = np.array([0.0, 0.035, 0.0])
"""The left camera in the head frame."""
# Optical frame (z forward, x right, y down) in a body frame (x forward, z up).
R_BODY_OPTICAL = RotationMatrix(np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]))


def head_looking_at(head: np.ndarray, target: np.ndarray, camera: CameraSettings = CameraSettings()
                    ) -> tuple[RigidTransform, CameraModel]:
    """The LIDAR frame (x: spindle axis, forward) and the camera model of a
    head at ``head`` pitched and turned to look at ``target``."""
    look = np.asarray(target, dtype=float) - head
    pitch = -math.atan2(look[2], math.hypot(look[0], look[1]))
    R_WH = RotationMatrix(RollPitchYaw(0.0, pitch, math.atan2(look[1], look[0])))
    X_WS = RigidTransform(R_WH, head)
    X_WC = RigidTransform(R_WH @ R_BODY_OPTICAL, head + R_WH @ CAMERA_OFFSET)
    return X_WS, CameraModel.from_settings(camera, X_WC)


def affordance_mesh(affordance: Affordance) -> o3d.geometry.TriangleMesh:
    """An affordance's geometry as one mesh in the world."""
    mesh = o3d.geometry.TriangleMesh()
    X_WB = affordance.pose()
    for X_BG, shape in affordance.geometries():
        mesh += transformed(shape_mesh(shape), X_WB @ X_BG)
    return mesh


def ground_mesh(size: float = 20.0) -> o3d.geometry.TriangleMesh:
    return transformed(shape_mesh(Box(size, size, 0.1)), RigidTransform([0.0, 0.0, -0.05]))


@dataclass
class SensedScene:
    objects: list[Affordance]
    """Ground truth."""
    X_WS: RigidTransform
    camera: CameraModel
    ground: bool = True
    world: RaycastWorld = field(init=False)

    def __post_init__(self):
        meshes = {f"object{k}": affordance_mesh(a) for k, a in enumerate(self.objects)}
        if self.ground:
            meshes["ground"] = ground_mesh()
        self.world = RaycastWorld(meshes)

    def sweep(self, settings: LidarSettings) -> np.ndarray:
        return SpinningLidar(settings, self.world).sweep(self.X_WS, {})

    def click_on(self, point: np.ndarray, rng: np.random.Generator, jitter: float = 4.0
                 ) -> tuple[float, float]:
        """Where an operator clicks to point at ``point`` (a few pixels off)."""
        (uv,), (depth,) = self.camera.project(np.asarray(point)[None, :])
        if depth <= 0:
            raise ValueError("the point is behind the camera")
        u, v = uv + rng.uniform(-jitter, jitter, 2)
        return (float(np.clip(u, 0, self.camera.width - 1)), float(np.clip(v, 0, self.camera.height - 1)))


def random_platform_scene(rng: np.random.Generator, vehicle: bool = False
                          ) -> tuple[SensedScene, RigidTransform]:
    """A robot on a vehicle's running board facing its edge: the scene and
    the stance frame (between the feet, on the platform). ``vehicle`` adds
    the body and roll cage behind the board (the same draws either way)."""
    from drake_director.core.affordances import make_affordance

    height = rng.uniform(0.15, 0.25)
    yaw = rng.uniform(-math.pi, math.pi)
    size = (rng.uniform(0.5, 0.9), rng.uniform(1.0, 1.6), height)
    X_WP = RigidTransform(RollPitchYaw(0.0, 0.0, yaw), [rng.uniform(-1, 1), rng.uniform(-1, 1), height])
    platform = make_affordance("platform", "running board", X_WP, size=size)
    # The stance: behind the edge (platform x), facing it within 30 degrees.
    back, lateral = rng.uniform(0.15, 0.35), rng.uniform(-0.15, 0.15)
    facing = yaw + math.pi + math.radians(rng.uniform(-30, 30))
    X_WF = X_WP @ RigidTransform([back, lateral, 0.0])
    X_WF = RigidTransform(RollPitchYaw(0.0, 0.0, facing), X_WF.translation())
    head = X_WF.translation() + [0.0, 0.0, HEAD_HEIGHT]
    target = X_WF @ np.array([0.8, 0.0, -height])
    X_WS, camera = head_looking_at(head, target)
    objects = [platform, *(_vehicle(X_WP, size) if vehicle else [])]
    return SensedScene(objects, X_WS, camera), X_WF


def _vehicle(X_WP: RigidTransform, board: tuple[float, float, float]) -> list[Affordance]:
    """A vehicle's body behind the running board (platform +x) and its roll
    cage: posts at the board's ends, bars across the top."""
    from drake_director.core.affordances import make_affordance

    depth, width, height = board
    post, cage = 0.05, 1.9
    parts = [make_affordance("box", "vehicle body", X_WP @ RigidTransform([depth + 0.75, 0.0, 0.45 - height]),
                             size=(1.5, width + 0.2, 0.9))]
    for side in (-1, 1):
        parts.append(make_affordance("box", f"cage post {side:+d}", X_WP @ RigidTransform(
            [depth - post / 2, side * (width / 2 - post / 2), cage / 2 - height]), size=(post, post, cage)))
    parts.append(make_affordance("box", "cage bar", X_WP @ RigidTransform([depth - post / 2, 0.0, cage - height]),
                                 size=(post, width, post)))
    return parts


def random_terrain_scene(rng: np.random.Generator, stairs: bool = False) -> SensedScene:
    """Blocks scattered 1-3 m ahead of the robot (or a flight of stairs),
    each a box affordance standing on the ground."""
    from drake_director.core.affordances import make_affordance

    objects = []
    if stairs:
        rise, run, width = rng.uniform(0.12, 0.2), rng.uniform(0.25, 0.35), rng.uniform(0.9, 1.4)
        yaw = math.radians(rng.uniform(-20, 20))
        start = np.array([rng.uniform(1.2, 1.8), rng.uniform(-0.3, 0.3)])
        for k in range(4):
            height = rise * (k + 1)
            along = start + (k + 0.5) * run * np.array([math.cos(yaw), math.sin(yaw)])
            objects.append(make_affordance("box", f"step {k + 1}", RigidTransform(
                RollPitchYaw(0, 0, yaw), [along[0], along[1], height / 2]), size=(run, width, height)))
    else:
        taken: list[np.ndarray] = []
        while len(objects) < 4:
            xy = np.array([rng.uniform(1.0, 3.0), rng.uniform(-1.2, 1.2)])
            if any(np.linalg.norm(xy - t) < 0.75 for t in taken):
                continue
            taken.append(xy)
            size = (rng.uniform(0.3, 0.6), rng.uniform(0.2, 0.45), rng.uniform(0.1, 0.25))
            objects.append(make_affordance("box", f"block {len(objects)}", RigidTransform(
                RollPitchYaw(0, 0, rng.uniform(-math.pi, math.pi)), [xy[0], xy[1], size[2] / 2]), size=size))
    X_WS, camera = head_looking_at(np.array([0.0, 0.0, HEAD_HEIGHT]), np.array([2.0, 0.0, 0.0]))
    return SensedScene(objects, X_WS, camera)


def random_objects_scene(rng: np.random.Generator) -> SensedScene:
    """Three to five objects of several kinds on the floor ahead, apart."""
    from drake_director.core.affordances import make_affordance

    kinds = [("box", lambda: dict(size=tuple(rng.uniform(0.15, 0.5, 3)))),
             ("cylinder", lambda: dict(radius=rng.uniform(0.05, 0.2), length=rng.uniform(0.2, 0.8))),
             ("sphere", lambda: dict(radius=rng.uniform(0.08, 0.25))),
             ("drill", lambda: {})]
    objects, taken = [], []
    count = int(rng.integers(3, 6))
    while len(objects) < count:
        xy = np.array([rng.uniform(1.2, 3.2), rng.uniform(-1.3, 1.3)])
        if any(np.linalg.norm(xy - t) < 0.8 for t in taken):
            continue
        taken.append(xy)
        kind, dims = kinds[int(rng.integers(len(kinds)))]
        a = make_affordance(kind, f"{kind} {len(objects)}", **dims())
        # Stand it on the floor: lift by the lowest point of its bounding box.
        X_BC, size = a.bounding_box()
        lift = size[2] / 2 - X_BC.translation()[2]
        a.set_pose(RigidTransform(RollPitchYaw(0, 0, rng.uniform(-math.pi, math.pi)), [xy[0], xy[1], lift]))
        objects.append(a)
    X_WS, camera = head_looking_at(np.array([0.0, 0.0, HEAD_HEIGHT]), np.array([2.2, 0.0, 0.0]))
    return SensedScene(objects, X_WS, camera)


def random_drill_scene(rng: np.random.Generator) -> SensedScene:
    """A drill standing on a table 1-1.6 m ahead; objects[1] is the drill."""
    from drake_director.core.affordances import make_affordance

    height = rng.uniform(0.7, 0.85)
    table_xy = np.array([rng.uniform(1.1, 1.5), rng.uniform(-0.3, 0.3)])
    table_yaw = rng.uniform(-0.4, 0.4)
    table = make_affordance("box", "table", RigidTransform(
        RollPitchYaw(0, 0, table_yaw), [table_xy[0], table_xy[1], height / 2]), size=(0.6, 1.0, height))
    local = np.array([rng.uniform(-0.2, 0.1), rng.uniform(-0.35, 0.35)])
    c, s = math.cos(table_yaw), math.sin(table_yaw)
    xy = table_xy + np.array([c * local[0] - s * local[1], s * local[0] + c * local[1]])
    drill = make_affordance("drill", "drill", RigidTransform(
        RollPitchYaw(0, 0, rng.uniform(-math.pi, math.pi)), [xy[0], xy[1], height]))
    X_WS, camera = head_looking_at(np.array([0.0, 0.0, HEAD_HEIGHT]), drill.frame_pose("grasp").translation())
    return SensedScene([table, drill], X_WS, camera)


DOOR_RECESS = 0.06
"""How far [m] the door's face sits behind the wall's face (the jamb)."""


def random_door_scene(rng: np.random.Generator) -> SensedScene:
    """A door in a wall 1.2-2 m ahead, recessed in its frame; objects[0] is the door."""
    from drake_director.core.affordances import make_affordance

    distance, yaw = rng.uniform(1.2, 2.0), math.radians(rng.uniform(-20, 20))
    width, hinge = rng.uniform(0.8, 1.0), ("left", "right")[int(rng.integers(2))]
    offset = rng.uniform(-0.4, 0.4)   # of the door along the wall
    R = RotationMatrix(RollPitchYaw(0, 0, math.pi + yaw))  # x out of the wall, toward the robot
    X_WWall = RigidTransform(R, [distance, 0.0, 0.0])      # wall face, floor level
    door = make_affordance("door", "door", X_WWall @ RigidTransform([-DOOR_RECESS, offset, 0.0]),
                           width=width, height=2.0, hinge=hinge)
    wall_parts = []
    depth = 0.15
    for name, centre_y, span in (("wall left", offset + width / 2 + 1.0, 2.0),
                                 ("wall right", offset - width / 2 - 1.0, 2.0)):
        wall_parts.append(make_affordance("box", name, X_WWall @ RigidTransform([-depth / 2, centre_y, 1.25]),
                                          size=(depth, span, 2.5)))
    wall_parts.append(make_affordance("box", "lintel", X_WWall @ RigidTransform([-depth / 2, offset, 2.25]),
                                      size=(depth, width, 0.5)))
    X_WS, camera = head_looking_at(np.array([0.0, 0.0, HEAD_HEIGHT]), door.frame_pose("handle").translation())
    return SensedScene([door, *wall_parts], X_WS, camera)


def random_socket_scene(rng: np.random.Generator) -> SensedScene:
    """An empty socket on a wall, seen from 0.55 to 1.6 m away and up to 50
    degrees to one side (from afar, as the robot comes, and from the stance
    beside it where the plug is put in); objects[0] is the socket."""
    from drake_director.core.affordances import make_affordance

    distance, side = rng.uniform(0.55, 1.6), math.radians(rng.uniform(-50.0, 50.0))
    yaw, height = math.radians(rng.uniform(-10.0, 10.0)), rng.uniform(0.95, 1.25)
    R = RotationMatrix(RollPitchYaw(0.0, 0.0, math.pi + yaw))  # the wall's x out of its face, toward the robot
    mouth = np.array([distance * math.cos(side), distance * math.sin(side), height])
    socket = make_affordance("socket", "socket", RigidTransform(R, mouth))
    standoff = socket.dim("depth") + socket.dim("wall")
    X_WWall = socket.pose() @ RigidTransform([-standoff, 0.0, -height])  # the face, at the floor
    wall = make_affordance("box", "wall", X_WWall @ RigidTransform([-0.05, 0.0, 1.25]), size=(0.1, 3.0, 2.5))
    X_WS, camera = head_looking_at(np.array([0.0, 0.0, HEAD_HEIGHT]), mouth)
    return SensedScene([socket, wall], X_WS, camera)


CELL = 0.4
"""Side [m] of a terrain cell's top (two cinder blocks side by side)."""
CELL_HEIGHT = 0.15
"""Height [m] of a cell top's centre above the ground (a block on its side)."""


@dataclass
class TopMatch:
    """A course's top against the fitted surface nearest it."""

    name: str
    surface: int | None
    """Index of that surface in the fit's list (None: nothing was fitted)."""
    position_m: float
    """Distance between the top centres."""
    tilt_deg: float
    """Angle between the normals."""
    size: tuple[float, float]
    """The fitted rectangle."""


@dataclass
class Course:
    """A DRC locomotion course as affordances: the boxes whose +z face is a
    support top (the truth the surface fit is scored against) and what else
    stands there (handrail, vehicle)."""

    tops: list[Affordance]
    """In walking order (terrain: row by row from the near edge)."""
    others: list[Affordance]
    X_WC: RigidTransform
    """Middle of the course's near edge on the ground; x along the walk, z up."""

    def top_frame(self, k: int) -> RigidTransform:
        """The centre of top ``k``, z its normal, x and y along its sides."""
        return self.tops[k].pose() @ RigidTransform([0.0, 0.0, self.tops[k].dim("size")[2] / 2])

    def visible_fraction(self, scene: SensedScene, k: int, grid: int = 7, inset: float = 0.02) -> float:
        """How much of top ``k`` the scene's LIDAR has a clear line of sight
        to: the fraction of a grid of points on it (``inset`` m in from its
        sides) that the first surface along the ray from the sensor is."""
        X_WT, size = self.top_frame(k), self.tops[k].dim("size")
        a, b = (np.linspace(-(s / 2 - inset), s / 2 - inset, grid) for s in size[:2])
        on = np.array([X_WT @ np.array([x, y, 0.0]) for x in a for y in b])
        origin = scene.X_WS.translation()
        ray = on - origin
        distance = np.linalg.norm(ray, axis=1)
        hit = scene.world.cast(np.broadcast_to(origin, on.shape), ray / distance[:, None], {})
        return float(np.mean(hit > distance - 0.005))

    def match(self, surfaces: list[Any]) -> list[TopMatch]:
        """Each top against the fitted surface whose top centre is nearest
        (``surfaces``: SupportSurface)."""
        matches = []
        for k, box in enumerate(self.tops):
            X_WT = self.top_frame(k)
            centres = [s.X_WT.translation() for s in surfaces]
            j = int(np.argmin([np.linalg.norm(c - X_WT.translation()) for c in centres])) if centres else None
            if j is None:
                matches.append(TopMatch(box.name, None, math.inf, math.inf, (0.0, 0.0)))
                continue
            s = surfaces[j]
            tilt = math.degrees(math.acos(min(1.0, abs(s.X_WT.rotation().col(2) @ X_WT.rotation().col(2)))))
            matches.append(TopMatch(box.name, j, float(np.linalg.norm(centres[j] - X_WT.translation())), tilt,
                                    (s.size[0], s.size[1])))
        return matches

    def scene(self, along: float, stand: float = 0.0, look: float = 1.2) -> SensedScene:
        """Seen by the head of a robot standing ``along`` m past the near edge
        (negative: before it) on the course's centre line, its feet ``stand`` m
        above the ground, facing along x and looking ``look`` m ahead at the ground."""
        head = self.X_WC @ np.array([along, 0.0, stand + HEAD_HEIGHT])
        X_WS, camera = head_looking_at(head, self.X_WC @ np.array([along + look, 0.0, 0.0]))
        return SensedScene([*self.tops, *self.others], X_WS, camera)


def drc_terrain_course(rng: np.random.Generator, rows: int = 4, columns: int = 3) -> Course:
    """The DRC's field of cinder-block cells, its near edge 0.65-0.75 m ahead
    of the robot (at the origin, facing +x), turned up to 10 degrees.

    Ridges and valleys: cells with (row + column) even are pitched, the sign
    alternating by row; the others rolled, the sign alternating by column, or
    flat. No two abutting cells share a plane (coplanar abutting tops would
    be one surface to any sensor). Tilts 8-15 degrees (15 in half the cells
    that tilt), top heights 0.15 +- 0.01 m, gaps 0-2 cm between cells."""
    from drake_director.core.affordances import make_affordance

    gap = rng.uniform(0.0, 0.02)
    X_WC = RigidTransform(RollPitchYaw(0.0, 0.0, math.radians(rng.uniform(-10, 10))),
                          [rng.uniform(0.65, 0.75), rng.uniform(-0.1, 0.1), 0.0])
    pitch = CELL + gap
    tops = []
    for r in range(rows):
        for c in range(columns):
            tilt = math.radians(15.0 if rng.random() < 0.5 else rng.uniform(8.0, 15.0))
            if (r + c) % 2 == 0:
                rpy = RollPitchYaw(0.0, (-1) ** r * tilt, 0.0)
            else:
                rpy = RollPitchYaw((-1) ** c * tilt if rng.random() < 0.7 else 0.0, 0.0, 0.0)
            centre = [gap / 2 + (r + 0.5) * pitch, (c - (columns - 1) / 2) * pitch,
                      CELL_HEIGHT + rng.uniform(-0.01, 0.01)]
            depth = 2 * CELL_HEIGHT  # the body reaches below the ground whatever the tilt
            X_WB = X_WC @ RigidTransform(centre) @ RigidTransform(rpy, [0.0, 0.0, 0.0]) \
                @ RigidTransform([0.0, 0.0, -depth / 2])
            tops.append(make_affordance("box", f"cell {r + 1}.{c + 1}", X_WB, size=(CELL, CELL, depth)))
    return Course(tops, [], X_WC)


def drc_stairs_course(rng: np.random.Generator, steps: int = 4) -> Course:
    """A flight of ``steps`` rises of 0.20-0.23 m (``steps`` - 1 treads of
    0.28 m, then the landing, 1.0-1.3 m deep), 1.0-1.2 m wide, a handrail on
    one side; its first riser 0.6-0.8 m ahead of the robot, turned up to 10
    degrees. Each level is a box from the ground to its top."""
    from drake_director.core.affordances import make_affordance

    rise, run, width = rng.uniform(0.20, 0.23), 0.28, rng.uniform(1.0, 1.2)
    landing = rng.uniform(1.0, 1.3)
    X_WC = RigidTransform(RollPitchYaw(0.0, 0.0, math.radians(rng.uniform(-10, 10))),
                          [rng.uniform(0.6, 0.8), rng.uniform(-0.1, 0.1), 0.0])
    tops = []
    for k in range(steps):
        depth = run if k < steps - 1 else landing
        height = rise * (k + 1)
        name = f"step {k + 1}" if k < steps - 1 else "landing"
        tops.append(make_affordance("box", name, X_WC @ RigidTransform([k * run + depth / 2, 0.0, height / 2]),
                                    size=(depth, width, height)))
    side = 1 if rng.random() < 0.5 else -1
    y, post, rail_height = side * (width / 2 + 0.05), 0.05, 0.9
    slope = math.atan2(rise, run)
    length = math.hypot((steps - 1) * run, (steps - 1) * rise)
    rail_start = np.array([0.0, y, rise + rail_height])
    others = [make_affordance("box", "rail post low", X_WC @ RigidTransform([0.0, y, (rise + rail_height) / 2]),
                              size=(post, post, rise + rail_height)),
              make_affordance("box", "rail post high", X_WC @ RigidTransform(
                  [(steps - 1) * run, y, (steps * rise + rail_height) / 2]), size=(post, post, steps * rise + rail_height)),
              make_affordance("box", "rail", X_WC @ RigidTransform(RollPitchYaw(0.0, -slope, 0.0), rail_start + [
                  (steps - 1) * run / 2, 0.0, (steps - 1) * rise / 2]), size=(length, post, post)),
              make_affordance("box", "landing rail", X_WC @ RigidTransform(
                  [(steps - 1) * run + landing / 2, y, steps * rise + rail_height]), size=(landing, post, post))]
    return Course(tops, others, X_WC)
