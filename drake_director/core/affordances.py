"""Affordances: objects the robot acts on, as posed shapes with named frames.

An affordance is an object-model item whose properties are its pose and
dimensions. Its frames (grasp, pregrasp, stance...) are child items posed
relative to it, so they move with it; the ones a type derives from its
dimensions are recomputed when the dimensions change, and an operator can add
more. Every type converts to and from plain data (``to_data``/``from_data``)
so that the scene file and the LCM sync share one representation.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np
from pydrake.geometry import Box, Capsule, Convex, Cylinder, Mesh, Shape, Sphere
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_director.core.object_model import Item, ObjectModelError
from drake_director.core.properties import PropertyError

Pose = RigidTransform


def _pose(position, rpy_deg) -> RigidTransform:
    return RigidTransform(RollPitchYaw(np.radians(rpy_deg)), np.asarray(position, float))


def _pose_values(X: RigidTransform) -> tuple[tuple[float, ...], tuple[float, ...]]:
    rpy = np.degrees(RollPitchYaw(X.rotation()).vector())
    return tuple(map(float, X.translation())), tuple(map(float, rpy))


def _add_pose(item: Item, position, rpy) -> None:
    item.properties.add("position", tuple(position), kind="vector", step=0.01, decimals=3, unit="m")
    item.properties.add("rpy", tuple(rpy), kind="vector", minimum=-180.0, maximum=180.0, step=1.0,
                        decimals=2, unit="deg", doc="roll, pitch, yaw (fixed axes x, y, z)")


class FrameItem(Item):
    """A named frame. Under an affordance its pose is relative to the
    affordance's body and it moves with it; elsewhere it is in the world."""

    item_type = "frame"

    def __init__(self, name: str, X: RigidTransform | None = None, *, derived: bool = False,
                 item_id: str | None = None):
        super().__init__(name, item_id=item_id)
        position, rpy = _pose_values(X if X is not None else RigidTransform())
        _add_pose(self, position, rpy)
        self.properties.add("derived", derived, read_only=True,
                            doc="computed from the affordance's dimensions")

    @property
    def derived(self) -> bool:
        return self.properties.get("derived")

    def local_pose(self) -> RigidTransform:
        return _pose(self.properties.get("position"), self.properties.get("rpy"))

    def set_local_pose(self, X: RigidTransform, *, force: bool = False) -> None:
        position, rpy = _pose_values(X)
        self.properties.update({"position": position, "rpy": rpy}, force=force)

    def world_pose(self) -> RigidTransform:
        if isinstance(self.parent, Affordance):
            return self.parent.pose() @ self.local_pose()
        return self.local_pose()


class Affordance(Item):
    """Base of every affordance type: pose, colour, dimensions, frames.

    Subclasses declare ``dimensions`` as (name, default, attributes) and
    implement ``shape`` (for drawing and collision) and, optionally,
    ``derived_frames`` (name -> pose in the body frame).
    """

    item_type = "affordance"
    type_name: ClassVar[str] = ""
    dimensions: ClassVar[tuple[tuple[str, Any, dict], ...]] = ()
    default_color: ClassVar[tuple[float, float, float]] = (0.9, 0.7, 0.2)

    def __init__(self, name: str, X_WB: RigidTransform | None = None, *, item_id: str | None = None,
                 **dims: Any):
        super().__init__(name, item_id=item_id)
        props = self.properties
        props.add("type", self.type_name, read_only=True)
        props.add("color", self.default_color, kind="color")
        props.add("alpha", 0.6, minimum=0.0, maximum=1.0, step=0.05, decimals=2)
        position, rpy = _pose_values(X_WB if X_WB is not None else RigidTransform())
        _add_pose(self, position, rpy)
        unknown = set(dims) - {d[0] for d in self.dimensions}
        if unknown:
            raise PropertyError(f"'{name}': a {self.type_name} has no dimension "
                                f"{', '.join(sorted(unknown))}; it has: "
                                f"{', '.join(d[0] for d in self.dimensions)}")
        for dim_name, default, attributes in self.dimensions:
            props.add(dim_name, dims.get(dim_name, default), **attributes)
        self._refresh_derived_frames()

    # -- pose --------------------------------------------------------------------
    def pose(self) -> RigidTransform:
        """X_WB: the body frame in the world."""
        return _pose(self.properties.get("position"), self.properties.get("rpy"))

    def set_pose(self, X_WB: RigidTransform) -> None:
        position, rpy = _pose_values(X_WB)
        self.properties.update({"position": position, "rpy": rpy})

    def dim(self, name: str) -> Any:
        return self.properties.get(name)

    # -- frames ------------------------------------------------------------------
    def frames(self) -> dict[str, FrameItem]:
        return {c.name: c for c in self.children if isinstance(c, FrameItem)}

    def frame(self, name: str) -> FrameItem:
        frames = self.frames()
        if name not in frames:
            raise ObjectModelError(f"affordance '{self.name}' has no frame '{name}'; it has: "
                                   f"{', '.join(frames) or 'none'}")
        return frames[name]

    def frame_pose(self, name: str) -> RigidTransform:
        """The named frame in the world."""
        return self.frame(name).world_pose()

    def add_frame(self, name: str, X_BF: RigidTransform) -> FrameItem:
        """An operator's frame, posed in the body frame."""
        if name in self.frames():
            raise ObjectModelError(f"affordance '{self.name}' already has a frame '{name}'")
        return self._attach(FrameItem(name, X_BF))

    def _attach(self, frame: FrameItem) -> FrameItem:
        if self.model is not None:
            self.model.add(frame, self)
        else:
            frame.parent = self
            self.children.append(frame)
        return frame

    def derived_frames(self) -> dict[str, RigidTransform]:
        return {}

    def _refresh_derived_frames(self) -> None:
        existing = self.frames()
        for name, X_BF in self.derived_frames().items():
            if name in existing:
                existing[name].set_local_pose(X_BF, force=True)
            else:
                self._attach(FrameItem(name, X_BF, derived=True, item_id=f"{self.id}/{name}"))

    def on_property_changed(self, name: str, old: Any, new: Any) -> None:
        if name in {d[0] for d in self.dimensions}:
            self._refresh_derived_frames()

    # -- geometry ----------------------------------------------------------------
    def shape(self) -> Shape:
        raise NotImplementedError

    def geometries(self) -> list[tuple[RigidTransform, Shape]]:
        """(pose in the body frame, shape) pairs that draw the affordance."""
        return [(RigidTransform(), self.shape())]

    def bounding_box(self) -> tuple[RigidTransform, np.ndarray]:
        """(X_WB, size): an oriented box around the affordance in the world,
        which collision-aware planning keeps away from."""
        corners = []
        for X_BG, shape in self.geometries():
            half = _half_extents(shape)
            for signs in np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).T.reshape(-1, 3):
                corners.append(X_BG @ (signs * half))
        corners = np.array(corners)
        low, high = corners.min(axis=0), corners.max(axis=0)
        return self.pose() @ RigidTransform((low + high) / 2), high - low


def _half_extents(shape: Shape) -> np.ndarray:
    if isinstance(shape, Box):
        return np.array([shape.width(), shape.depth(), shape.height()]) / 2
    if isinstance(shape, Sphere):
        return np.full(3, shape.radius())
    if isinstance(shape, Cylinder):
        return np.array([shape.radius(), shape.radius(), shape.length() / 2])
    if isinstance(shape, Capsule):
        return np.array([shape.radius(), shape.radius(), shape.length() / 2 + shape.radius()])
    if isinstance(shape, (Convex, Mesh)):
        hull = shape.GetConvexHull()
        v = np.array([hull.vertex(i) for i in range(hull.num_vertices())])
        return np.abs(v).max(axis=0)
    raise TypeError(f"no extents for {type(shape).__name__}")


_LENGTH = dict(minimum=0.001, maximum=20.0, step=0.01, decimals=3, unit="m")
_OFFSET = dict(minimum=-5.0, maximum=5.0, step=0.01, decimals=3, unit="m")


class BoxAffordance(Affordance):
    type_name = "box"
    dimensions = (("size", (0.3, 0.3, 0.3), dict(kind="vector", **_LENGTH)),)

    def shape(self) -> Shape:
        return Box(*self.dim("size"))


class SphereAffordance(Affordance):
    type_name = "sphere"
    dimensions = (("radius", 0.1, _LENGTH),)

    def shape(self) -> Shape:
        return Sphere(self.dim("radius"))


class CylinderAffordance(Affordance):
    """Axis along body z, centred on the origin."""

    type_name = "cylinder"
    dimensions = (("radius", 0.05, _LENGTH), ("length", 0.3, _LENGTH))

    def shape(self) -> Shape:
        return Cylinder(self.dim("radius"), self.dim("length"))


class CapsuleAffordance(Affordance):
    type_name = "capsule"
    dimensions = (("radius", 0.05, _LENGTH), ("length", 0.3, _LENGTH))

    def shape(self) -> Shape:
        return Capsule(self.dim("radius"), self.dim("length"))


def _grasp_on_ring(radius: float, angle: float) -> RigidTransform:
    """A grasp on the rim at ``angle`` from body +x: palm toward the ring
    (approach, the grasp frame's +y, along body -z), fingers across the rim."""
    radial = np.array([math.cos(angle), math.sin(angle), 0.0])
    approach = np.array([0.0, 0.0, -1.0])
    R = RotationMatrix(np.column_stack([radial, approach, np.cross(radial, approach)]))
    return RigidTransform(R, radius * radial)


class RingAffordance(Affordance):
    """A valve wheel. Body origin at the wheel's centre, z along the valve
    axis toward the robot, x "up" (the fitted ring's reference direction).

    Frames: ``grasp``/``pregrasp`` on the rim at ``grasp_angle``;
    ``stance_left``/``stance_right``: where the robot stands on the floor
    (x toward the valve, z up) to reach the grasp with that hand.
    """

    type_name = "ring"
    default_color = (0.85, 0.15, 0.1)
    dimensions = (
        ("radius", 0.18, _LENGTH),
        ("tube_radius", 0.015, _LENGTH),
        ("grasp_angle", 0.0, dict(minimum=-180.0, maximum=180.0, step=5.0, decimals=1, unit="deg")),
        ("pregrasp_distance", 0.12, _LENGTH),
        ("stance_distance", 0.85, _LENGTH),
        ("stance_offset", 0.3, _OFFSET),
        ("stance_height", 0.9, _OFFSET),
    )

    def shape(self) -> Shape:
        r, t = self.dim("radius"), self.dim("tube_radius")
        return Cylinder(r + t, 2 * t)

    def geometries(self) -> list[tuple[RigidTransform, Shape]]:
        r, t = self.dim("radius"), self.dim("tube_radius")
        count = 16
        segment = 2 * r * math.sin(math.pi / count)
        parts = []
        for k in range(count):
            a = 2 * math.pi * (k + 0.5) / count
            R = RotationMatrix.MakeZRotation(a) @ RotationMatrix.MakeXRotation(math.pi / 2)
            parts.append((RigidTransform(R, [r * math.cos(a), r * math.sin(a), 0.0]), Capsule(t, segment)))
        return parts

    def derived_frames(self) -> dict[str, RigidTransform]:
        grasp = _grasp_on_ring(self.dim("radius"), math.radians(self.dim("grasp_angle")))
        back = grasp.rotation().col(1) * -self.dim("pregrasp_distance")
        frames = {"grasp": grasp, "pregrasp": RigidTransform(grasp.rotation(), grasp.translation() + back)}
        # Stance axes in the body: x toward the valve (-z), y = body y, z up (body x).
        R_BS = RotationMatrix(np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]))
        for side, sign in (("left", -1.0), ("right", 1.0)):
            p = [-self.dim("stance_height"), sign * self.dim("stance_offset"), self.dim("stance_distance")]
            frames[f"stance_{side}"] = RigidTransform(R_BS, p)
        return frames


def _lever_frames(pivot: np.ndarray, toward: float, length: float, grasp_at: float,
                  pregrasp_distance: float) -> dict[str, RigidTransform]:
    """A lever on a face (x out of it), pivoted at ``pivot``, its arm along
    ``toward`` y (+1 or -1) at rest: ``handle_axis`` with z along its turning
    axis (a positive turn presses the arm down), and ``grasp``/``pregrasp``
    ``grasp_at`` of the way along the arm, palm toward the face, the fingers
    closing across the arm (a door's handle, a wall panel's lever)."""
    R = RotationMatrix(np.column_stack([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]))
    on_arm = pivot + [0.0, toward * grasp_at * length, 0.0]
    return {"handle_axis": RigidTransform(RotationMatrix.MakeYRotation(-toward * math.pi / 2), pivot),
            "grasp": RigidTransform(R, on_arm),
            "pregrasp": RigidTransform(R, on_arm + [pregrasp_distance, 0.0, 0.0])}


PUSH_APPROACH = 0.06
"""m: a push starts with the palm this far off the face (clear of it however
the fit errs, and close: the arm's reach is what the push has)."""


HANDLE_GRASP_AT = 0.7
"""How far along a door's lever its grasp is, from the pivot. The palm is 20 cm
across: pressed down, it reaches 11 cm to either side of the grasp, and from
the lever's middle (0.5) its side struck the jamb's edge as the door swung
(measured: 240-330 N with the left hand, and the right hand held back at
3 degrees). At 0.7, the fingers still on the lever, and swung 8 degrees, the
left hand stays clear; the right, whose press ends nearer 67 degrees, still
brushes the jamb's edge (50-80 N at 5-7 degrees, measured) and the swing goes on."""


class DoorAffordance(Affordance):
    """A door with a lever handle. Body origin at the middle of the door's
    bottom edge on the handle side's face; x out of that face, y along the
    width toward the hinge when ``hinge`` is left (seen from the handle
    side), z up.

    Frames: ``handle`` the lever's pivot; ``handle_axis`` the pivot with z
    along the lever's axis, a positive turn about it pressing the lever
    down; ``grasp``/``pregrasp`` on the lever's middle; ``stance`` where the
    robot stands facing the door, in front of the handle, and
    ``stance_left``/``stance_right`` with that hand's shoulder before it;
    ``hinge_axis`` the hinge's line, z so that a positive turn opens the
    door; ``push`` where the second hand's palm pushes the door open,
    ``push_approach`` where that push starts (PUSH_APPROACH before it)."""

    type_name = "door"
    default_color = (0.6, 0.45, 0.3)
    dimensions = (
        ("width", 0.9, _LENGTH), ("height", 2.0, _LENGTH), ("thickness", 0.04, _LENGTH),
        ("hinge", "left", dict(choices=("left", "right"))),
        ("handle_height", 1.0, _LENGTH), ("handle_inset", 0.08, _LENGTH),
        ("handle_length", 0.12, _LENGTH), ("handle_standoff", 0.06, _LENGTH),
        ("pregrasp_distance", 0.12, _LENGTH), ("stance_distance", 0.6, _LENGTH),
        ("stance_offset", 0.2, _OFFSET),
    )

    def _handle_point(self) -> np.ndarray:
        side = 1.0 if self.dim("hinge") == "left" else -1.0
        y = -side * (self.dim("width") / 2 - self.dim("handle_inset"))
        return np.array([self.dim("handle_standoff"), y, self.dim("handle_height")])

    def geometries(self) -> list[tuple[RigidTransform, Shape]]:
        w, h, t = self.dim("width"), self.dim("height"), self.dim("thickness")
        handle = self._handle_point()
        side = 1.0 if self.dim("hinge") == "left" else -1.0
        lever = RigidTransform(handle + [0.0, side * self.dim("handle_length") / 2, 0.0])
        return [(RigidTransform([-t / 2, 0.0, h / 2]), Box(t, w, h)),
                (lever, Box(0.02, self.dim("handle_length"), 0.02))]

    def shape(self) -> Shape:
        return Box(self.dim("thickness"), self.dim("width"), self.dim("height"))

    def derived_frames(self) -> dict[str, RigidTransform]:
        handle = self._handle_point()
        side = 1.0 if self.dim("hinge") == "left" else -1.0
        # Out along the lever (HANDLE_GRASP_AT), where the hand has a lever arm to turn it and its
        # palm stays clear of the jamb as the door swings.
        frames = _lever_frames(handle, side, self.dim("handle_length"), HANDLE_GRASP_AT,
                               self.dim("pregrasp_distance"))
        facing = RotationMatrix.MakeZRotation(math.pi)  # x toward the door, z up
        stance = RigidTransform(facing, [self.dim("stance_distance"), handle[1], 0.0])
        # stance_<hand>: that hand's shoulder before the handle's grasp (the
        # robot's left is the door's -y: it faces the door).
        grasp_y = float(frames["grasp"].translation()[1])
        for hand, sign in (("left", -1.0), ("right", 1.0)):
            frames[f"stance_{hand}"] = RigidTransform(
                facing, [self.dim("stance_distance"), grasp_y - sign * self.dim("stance_offset"), 0.0])
        # The hinge's line, on the back face at the hinge's edge; z so that a
        # positive turn about it opens the door (away from its front face).
        frames["hinge_axis"] = RigidTransform(RotationMatrix.MakeXRotation(math.pi if side > 0 else 0.0),
                                              [-self.dim("thickness"), side * self.dim("width") / 2, 0.0])
        # The second hand's push: palm on the face at the door's middle, a
        # little above the handle: before the pushing hand's shoulder whichever
        # hand holds the handle (the robot stands at the handle), and half the
        # door's width from the hinge, where a short push swings it far.
        push = RigidTransform(frames["grasp"].rotation(), [0.0, 0.0, self.dim("handle_height") + 0.15])
        # Where a push starts: the palm PUSH_APPROACH before it, along its approach (+y).
        push_approach = RigidTransform(push.rotation(), push.translation() - PUSH_APPROACH * push.rotation().col(1))
        return {"handle": RigidTransform(handle), **frames, "stance": stance, "push": push,
                "push_approach": push_approach}


class DoorwayAffordance(Affordance):
    """The opening a door closes: the frame in its wall. Body origin at the
    opening's bottom middle on the wall's face the robot sees, x out of that
    face, y across the opening, z up: the closed door's axes (door_shut:
    the door stands ``recess`` behind that face), so it stays where the door
    was fitted shut while the door affordance swings.

    Its geometry is what a walk through must keep clear of: the jambs
    (``jamb`` of wall beside each side, ``depth`` thick) and the header.
    Frames, standing on the opening's middle line facing through it:
    ``before``, ``before_distance`` in front of the face (room for the arms
    to come down clear of the wall), and ``beyond``, past the threshold,
    ``beyond_distance`` from the face."""

    type_name = "doorway"
    default_color = (0.55, 0.55, 0.6)
    dimensions = (
        ("width", 0.9, _LENGTH), ("height", 2.0, _LENGTH), ("depth", 0.15, _LENGTH), ("jamb", 0.5, _LENGTH),
        ("recess", 0.06, _OFFSET), ("door_offset", 0.0, _OFFSET), ("before_distance", 0.85, _LENGTH),
        ("beyond_distance", 1.3, _LENGTH),
    )

    def door_shut(self) -> RigidTransform:
        """Where the door affordance stands shut in this frame (world): ``recess``
        behind the face, its middle ``door_offset`` along y from the opening's."""
        return self.pose() @ RigidTransform([-self.dim("recess"), self.dim("door_offset"), 0.0])

    def geometries(self) -> list[tuple[RigidTransform, Shape]]:
        w, h, d, j = self.dim("width"), self.dim("height"), self.dim("depth"), self.dim("jamb")
        top = h + 0.5
        jambs = [(RigidTransform([-d / 2, sign * (w / 2 + j / 2), top / 2]), Box(d, j, top)) for sign in (1.0, -1.0)]
        return [*jambs, (RigidTransform([-d / 2, 0.0, h + 0.25]), Box(d, w, 0.5))]

    def shape(self) -> Shape:
        return Box(self.dim("depth"), self.dim("width") + 2 * self.dim("jamb"), self.dim("height") + 0.5)

    def derived_frames(self) -> dict[str, RigidTransform]:
        facing = RotationMatrix.MakeZRotation(math.pi)  # x through the opening, into the room
        return {"before": RigidTransform(facing, [self.dim("before_distance"), 0.0, 0.0]),
                "beyond": RigidTransform(facing, [-self.dim("beyond_distance"), 0.0, 0.0])}


class LeverAffordance(Affordance):
    """A lever on a wall panel (the DRC's day-1 surprise task), pulled down
    against a spring. Body origin at the pivot on the panel's face, x out of
    the face, z up; the arm stands off the face by ``arm_standoff`` and
    points along +y at rest when ``points`` is right (as the robot facing
    the panel sees it), else along -y.

    Frames: ``handle_axis`` (z along the turning axis: a positive turn pulls
    the arm down), ``grasp``/``pregrasp`` near the arm's end,
    ``stance_left``/``stance_right`` where the robot stands on the floor to
    pull it with that hand."""

    type_name = "lever"
    default_color = (0.8, 0.15, 0.15)
    dimensions = (
        ("arm_length", 0.3, _LENGTH), ("arm_standoff", 0.06, _LENGTH), ("arm_width", 0.025, _LENGTH),
        ("points", "right", dict(choices=("left", "right"))),
        ("panel_size", (0.04, 0.6, 0.5), dict(kind="vector", **_LENGTH)),
        ("pregrasp_distance", 0.12, _LENGTH), ("stance_distance", 0.7, _LENGTH),
        ("stance_offset", 0.2, _OFFSET), ("pivot_height", 1.1, _OFFSET),
    )

    def _toward(self) -> float:
        return 1.0 if self.dim("points") == "right" else -1.0

    def geometries(self) -> list[tuple[RigidTransform, Shape]]:
        px, py, pz = self.dim("panel_size")
        length, standoff, width = self.dim("arm_length"), self.dim("arm_standoff"), self.dim("arm_width")
        return [(RigidTransform([-px / 2, 0.0, 0.0]), Box(px, py, pz)),
                (RigidTransform([standoff, self._toward() * length / 2, 0.0]), Box(width, length, width)),
                (RigidTransform(RotationMatrix.MakeYRotation(math.pi / 2), [standoff / 2, 0.0, 0.0]),
                 Cylinder(0.015, standoff))]

    def shape(self) -> Shape:
        return Box(*self.dim("panel_size"))

    def derived_frames(self) -> dict[str, RigidTransform]:
        toward = self._toward()
        frames = _lever_frames(np.array([self.dim("arm_standoff"), 0.0, 0.0]), toward, self.dim("arm_length"),
                               0.8, self.dim("pregrasp_distance"))
        frames["handle_axis"] = RigidTransform(frames["handle_axis"].rotation(), [0.0, 0.0, 0.0])
        # Stance axes in the body: x toward the panel (-x), z up; the robot
        # stands off to the side of the arm's end so the hand is before it.
        R_BS = RotationMatrix.MakeZRotation(math.pi)
        grip_y = toward * 0.8 * self.dim("arm_length")
        for side, sign in (("left", -1.0), ("right", 1.0)):
            # seen by the robot facing the panel, its left is the body's -y
            frames[f"stance_{side}"] = RigidTransform(
                R_BS, [self.dim("stance_distance"), grip_y - sign * self.dim("stance_offset"),
                       -self.dim("pivot_height")])
        return frames


class SocketAffordance(Affordance):
    """A square socket standing out of a wall (the DRC's day-2 surprise task).
    Body origin at the middle of its mouth, x out of it (toward the robot),
    z up; the bore runs in along -x, ``depth`` deep, its mouth chamfered
    ``chamfer`` wider each side so that a plug a few millimetres off is
    guided in.

    Frames: ``mouth`` (the origin); ``seated``, where a fully inserted plug's
    frame is (its tip at the bore's bottom, its x into the socket);
    ``pre_insert``, the plug's frame ``insert_standoff`` out of the mouth on
    the bore's axis, where an insertion starts; ``stance_left``/
    ``stance_right``, where the robot stands to work it."""

    type_name = "socket"
    default_color = (0.2, 0.2, 0.22)
    dimensions = (
        ("bore", 0.030, _LENGTH), ("depth", 0.05, _LENGTH), ("wall", 0.012, _LENGTH),
        ("chamfer", 0.006, _LENGTH), ("insert_standoff", 0.03, _LENGTH), ("stance_distance", 0.74, _LENGTH),
        ("stance_offset", 0.2, _OFFSET), ("mouth_height", 1.1, _OFFSET),
    )

    def geometries(self) -> list[tuple[RigidTransform, Shape]]:
        b, d, w, c = self.dim("bore"), self.dim("depth"), self.dim("wall"), self.dim("chamfer")
        outer = b + 2 * w
        body = d - c  # the walls stop short of the mouth; the chamfer faces fill the rest
        parts = [(RigidTransform([-d - w / 2, 0.0, 0.0]), Box(w, outer, outer))]  # the back
        thin = 0.004
        for axis in (1, 2):  # y, then z
            for sign in (1.0, -1.0):
                centre = np.zeros(3)
                centre[0] = -c - body / 2
                centre[axis] = sign * (b / 2 + w / 2)
                size = [body, outer, w] if axis == 2 else [body, w, b]
                parts.append((RigidTransform(centre), Box(*size)))
                # The chamfer: a face at 45 degrees from the bore's edge at -c out to c wider at the mouth.
                lean = RotationMatrix.MakeYRotation(-sign * math.pi / 4) if axis == 2 else \
                    RotationMatrix.MakeZRotation(sign * math.pi / 4)
                offset = np.zeros(3)  # the face's middle, moved out of the bore by half the face's thickness
                offset[0] = -c / 2 - thin / math.sqrt(2) / 2
                offset[axis] = sign * (b / 2 + c / 2 + thin / math.sqrt(2) / 2)
                size = [c * math.sqrt(2), outer, thin] if axis == 2 else [c * math.sqrt(2), thin, b + 2 * c]
                parts.append((RigidTransform(lean, offset), Box(*size)))
        return parts

    def shape(self) -> Shape:
        outer = self.dim("bore") + 2 * self.dim("wall")
        return Box(self.dim("depth") + self.dim("wall"), outer, outer)

    def derived_frames(self) -> dict[str, RigidTransform]:
        R_BS = RotationMatrix.MakeZRotation(math.pi)
        frames = {"mouth": RigidTransform(),
                  "seated": RigidTransform(R_BS, [-self.dim("depth"), 0.0, 0.0]),
                  "pre_insert": RigidTransform(R_BS, [self.dim("insert_standoff"), 0.0, 0.0])}
        for side, sign in (("left", -1.0), ("right", 1.0)):
            # seen by the robot facing the socket, its left is the body's -y
            frames[f"stance_{side}"] = RigidTransform(
                R_BS, [self.dim("stance_distance"), -sign * self.dim("stance_offset"), -self.dim("mouth_height")])
        return frames


class PlugAffordance(Affordance):
    """A plug: a square prong and the grip behind it. Body origin at the
    prong's tip, x along the prong out of the tip (the way it goes in), z up.

    Frames: ``grasp``/``pregrasp`` on the grip (``grasp_back`` behind its
    middle), approaching along x, the fingers closing across it from above
    and below; ``tip`` the prong's tip
    (the origin); ``tail`` where the cable
    leaves the grip's back; ``stance_left``/``stance_right`` where the robot
    stands on the floor (``height`` below the plug) to grasp it with that hand."""

    type_name = "plug"
    default_color = (0.95, 0.6, 0.1)
    dimensions = (
        ("prong", 0.028, _LENGTH), ("prong_length", 0.054, _LENGTH),
        ("grip_size", (0.07, 0.045, 0.04), dict(kind="vector", **_LENGTH)),
        ("grasp_back", 0.009, _OFFSET), ("pregrasp_distance", 0.12, _LENGTH),
        ("stance_distance", 0.74, _LENGTH), ("stance_offset", 0.2, _OFFSET), ("height", 1.1, _OFFSET),
    )

    def geometries(self) -> list[tuple[RigidTransform, Shape]]:
        pl, (gx, gy, gz) = self.dim("prong_length"), self.dim("grip_size")
        return [(RigidTransform([-pl / 2, 0.0, 0.0]), Box(pl, self.dim("prong"), self.dim("prong"))),
                (RigidTransform([-pl - gx / 2, 0.0, 0.0]), Box(gx, gy, gz))]

    def shape(self) -> Shape:
        pl, (gx, gy, gz) = self.dim("prong_length"), self.dim("grip_size")
        return Box(pl + gx, gy, gz)

    def derived_frames(self) -> dict[str, RigidTransform]:
        pl, (gx, _, _) = self.dim("prong_length"), self.dim("grip_size")
        R = RotationMatrix(np.column_stack([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]))
        # Behind the grip's middle: the fingers reach further ahead of the grasp than half the grip, and
        # there they met the socket's face with the prong 4.9 mm short of the bottom (measured).
        grasp = np.array([-pl - gx / 2 - self.dim("grasp_back"), 0.0, 0.0])
        frames = {"grasp": RigidTransform(R, grasp),
                  "pregrasp": RigidTransform(R, grasp - [self.dim("pregrasp_distance"), 0.0, 0.0]),
                  "tail": RigidTransform([-pl - gx, 0.0, 0.0]), "tip": RigidTransform()}
        # Stance axes in the body: x toward the wall (the plug's x), z up; that hand's shoulder before the grip.
        for side, sign in (("left", -1.0), ("right", 1.0)):
            # the body's y is the robot's left (x into the wall, z up)
            frames[f"stance_{side}"] = RigidTransform(
                [-self.dim("stance_distance"), sign * self.dim("stance_offset"), -self.dim("height")])
        return frames


class DrillAffordance(Affordance):
    """A hand drill standing on its base: body origin at the bottom centre,
    z up along the grip."""

    type_name = "drill"
    default_color = (0.9, 0.8, 0.1)
    dimensions = (
        ("grip_radius", 0.025, _LENGTH), ("grip_length", 0.16, _LENGTH),
        ("head_length", 0.2, _LENGTH), ("head_radius", 0.035, _LENGTH),
        ("pregrasp_distance", 0.12, _LENGTH), ("stance_distance", 0.55, _LENGTH),
    )

    def geometries(self) -> list[tuple[RigidTransform, Shape]]:
        gl = self.dim("grip_length")
        head = RigidTransform(RotationMatrix.MakeYRotation(math.pi / 2),
                              [self.dim("head_length") / 2 - self.dim("grip_radius"), 0.0,
                               gl + self.dim("head_radius")])
        return [(RigidTransform([0.0, 0.0, gl / 2]), Cylinder(self.dim("grip_radius"), gl)),
                (head, Cylinder(self.dim("head_radius"), self.dim("head_length")))]

    def shape(self) -> Shape:
        return Cylinder(self.dim("grip_radius"), self.dim("grip_length"))

    def derived_frames(self) -> dict[str, RigidTransform]:
        # Side grasp from body -x, fingers closing across the grip.
        R = RotationMatrix(np.column_stack([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]))
        p = np.array([0.0, 0.0, self.dim("grip_length") / 2])
        return {"grasp": RigidTransform(R, p),
                "pregrasp": RigidTransform(R, p - [self.dim("pregrasp_distance"), 0.0, 0.0]),
                "stance": RigidTransform([-self.dim("stance_distance"), 0.0, 0.0])}


class PlatformAffordance(Affordance):
    """A platform or step. Body origin at the middle of its top front edge,
    x into the platform, z up. Frames: ``edge``; ``stance`` on the floor in
    front of the edge; ``step_on`` on top behind the edge."""

    type_name = "platform"
    default_color = (0.5, 0.5, 0.55)
    dimensions = (
        ("size", (1.0, 1.2, 0.2), dict(kind="vector", **_LENGTH)),
        ("stance_distance", 0.25, _LENGTH), ("step_in", 0.2, _LENGTH),
    )

    def shape(self) -> Shape:
        return Box(*self.dim("size"))

    def geometries(self) -> list[tuple[RigidTransform, Shape]]:
        sx, _, sz = self.dim("size")
        return [(RigidTransform([sx / 2, 0.0, -sz / 2]), self.shape())]

    def derived_frames(self) -> dict[str, RigidTransform]:
        height = self.dim("size")[2]
        return {"edge": RigidTransform(),
                "stance": RigidTransform([-self.dim("stance_distance"), 0.0, -height]),
                "step_on": RigidTransform([self.dim("step_in"), 0.0, 0.0])}


class ConvexHullAffordance(Affordance):
    """The convex hull of points given in the body frame (a fitted object)."""

    type_name = "convex_hull"
    dimensions = (("points", ((0.1, 0.1, 0.1), (-0.1, 0.1, 0.1), (0.1, -0.1, 0.1), (0.1, 0.1, -0.1)),
                   dict(kind="points", doc="vertices in the body frame [m]")),)

    def shape(self) -> Shape:
        points = np.array(self.dim("points"))
        if len(points) < 4:
            raise PropertyError(f"'{self.name}': a convex hull needs at least 4 points")
        return Convex(_obj_source(points))

    def bounding_box(self) -> tuple[RigidTransform, np.ndarray]:
        points = np.array(self.dim("points"))
        low, high = points.min(axis=0), points.max(axis=0)
        return self.pose() @ RigidTransform((low + high) / 2), high - low


def _obj_source(points: np.ndarray):
    """An in-memory OBJ of the points' convex hull, for Drake's Convex."""
    from pydrake.common import MemoryFile
    from pydrake.geometry import InMemoryMesh, MeshSource
    from scipy.spatial import ConvexHull

    hull = ConvexHull(points)
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in points]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in hull.simplices]
    mesh = InMemoryMesh(mesh_file=MemoryFile("\n".join(lines) + "\n", ".obj", "hull.obj"))
    return MeshSource(mesh)


class MeshAffordance(Affordance):
    """A mesh file (OBJ/glTF/VTK), scaled; collision uses its convex hull."""

    type_name = "mesh"
    dimensions = (("filename", "", dict(kind="str", doc="path or package:// URL")),
                  ("scale", 1.0, dict(minimum=1e-4, maximum=1e3, step=0.1, decimals=4)))

    def shape(self) -> Shape:
        if not self.dim("filename"):
            raise PropertyError(f"'{self.name}': set the mesh's filename first")
        return Mesh(self.dim("filename"), self.dim("scale"))


AFFORDANCE_TYPES: dict[str, type[Affordance]] = {
    cls.type_name: cls for cls in (BoxAffordance, SphereAffordance, CylinderAffordance, CapsuleAffordance,
                                   RingAffordance, DoorAffordance, DoorwayAffordance, LeverAffordance, SocketAffordance,
                                   PlugAffordance, DrillAffordance, PlatformAffordance,
                                   ConvexHullAffordance, MeshAffordance)
}


def make_affordance(type_name: str, name: str, X_WB: RigidTransform | None = None, *,
                    item_id: str | None = None, **dims: Any) -> Affordance:
    try:
        cls = AFFORDANCE_TYPES[type_name]
    except KeyError:
        raise PropertyError(f"unknown affordance type '{type_name}'; choose one of "
                            f"{', '.join(AFFORDANCE_TYPES)}") from None
    return cls(name, X_WB, item_id=item_id, **dims)


# -- plain data (scene files and LCM sync share it) ------------------------------------
def to_data(item: Item) -> dict[str, Any]:
    """An affordance or frame as plain data: id, type, properties, frames."""
    data: dict[str, Any] = {"id": item.id, "item_type": item.item_type,
                            "properties": _plain(item.properties.values())}
    if isinstance(item, Affordance):
        data["frames"] = [to_data(f) for f in item.frames().values()]
    return data


def _plain(values: dict[str, Any]) -> dict[str, Any]:
    def convert(v: Any) -> Any:
        if isinstance(v, tuple):
            return [convert(x) for x in v]
        return v
    return {k: convert(v) for k, v in values.items()}


def from_data(data: dict[str, Any]) -> Item:
    """Builds the item ``to_data`` described (not yet in a model)."""
    try:
        props = dict(data["properties"])
        item_id = data["id"]
        if data["item_type"] == "frame":
            frame = FrameItem(props["name"], item_id=item_id, derived=bool(props.get("derived", False)))
            apply_data(frame, data)
            return frame
        type_name = props["type"]
    except (KeyError, TypeError) as error:
        raise PropertyError(f"malformed item data (missing {error}); expected id, item_type and "
                            f"properties with name and type") from None
    dims = {d[0]: props[d[0]] for d in AFFORDANCE_TYPES.get(type_name, Affordance).dimensions
            if d[0] in props}
    aff = make_affordance(type_name, props["name"], item_id=item_id, **dims)
    apply_data(aff, data)
    return aff


def apply_data(item: Item, data: dict[str, Any]) -> None:
    """Makes ``item`` equal to ``data`` (validated first: bad data changes nothing)."""
    props = {k: v for k, v in data["properties"].items() if k not in ("type", "derived")}
    unknown = [k for k in props if k not in item.properties]
    if unknown:
        raise PropertyError(f"'{item.name}' has no property {', '.join(unknown)}")
    item.properties.update(props, force=True)
    if isinstance(item, Affordance):
        frames = item.frames()
        wanted = {f["properties"]["name"]: f for f in data.get("frames", [])}
        for name, frame in frames.items():
            if name not in wanted and not frame.derived:
                if item.model is not None:
                    item.model.remove(frame)
                else:
                    item.children.remove(frame)
        for name, fdata in wanted.items():
            frame = item.frames().get(name)
            if frame is None:
                frame = item._attach(FrameItem(name, item_id=fdata["id"]))
            apply_data(frame, fdata)


__all__ = ["AFFORDANCE_TYPES", "Affordance", "BoxAffordance", "CapsuleAffordance", "ConvexHullAffordance",
           "CylinderAffordance", "DoorAffordance", "DoorwayAffordance", "DrillAffordance", "LeverAffordance", "PlugAffordance", "SocketAffordance", "FrameItem", "MeshAffordance",
           "PlatformAffordance", "RingAffordance", "SphereAffordance", "apply_data", "from_data",
           "make_affordance", "to_data"]
