"""The fits as App fitters: ``app.fitters[name](app, hints) -> FitResult``,
the form FitAffordance tasks call (off the task loop's thread). The
geometry itself goes through ``app.compute`` (inline, or in a worker
process where a UI must not feel open3d holding the GIL).

Each takes the latest LIDAR sweep and camera frame from ``app.sensors`` and
the operator's hints, and answers with an affordance the scene can hold, or
with the fit's own message when it refuses. Hints:

- ``valve``: ``clicks`` [[u, v], [u, v]] bracketing the valve on the camera image;
- ``valve_auto``: nothing (it finds the valve in the camera's view itself);
- ``door``, ``drill``: ``click`` [u, v] on it;
- ``lever``: ``click`` [u, v] on the lever near its pivot;
- ``plug``: ``click`` [u, v] on the plug's grip, standing in a socket; ``socket``: on an empty socket;
- ``doorway``: ``door`` (the door's affordance, fitted shut; default "door");
- ``door_swing``: ``door`` and ``doorway`` (their affordances; defaults by those names);
- ``platform``: nothing (the robot's stance is read from its state), or
  ``stance`` (a RigidTransform);
- ``support_surfaces``, ``objects``: ``region`` [[x, y, z], [x, y, z]] (optional)
  world corners to search in. They return every surface (object) found, the
  first as the affordance, the others in ``others``.

Every hint may add ``camera`` (an image_t: the frame the clicks were made
on; default the latest) and ``newer_than`` (a sweep utime to wait past).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from drake_director.core.affordances import make_affordance
from drake_director.core.fitting import FitError, FitResult
from drake_director.core.sensor_link import SensorUnavailable
from drake_director.perception.camera_model import CameraModel


def _cloud(app, hints) -> np.ndarray:
    return app.sensors.sweep(newer_than=int(hints.get("newer_than", -1))).points


def _camera(app, hints) -> CameraModel:
    msg = hints.get("camera")
    if msg is None:
        _, msg = app.sensors.camera_frame()
    return CameraModel.from_message(msg)


def _pair(value, what: str) -> tuple[float, float]:
    try:
        u, v = (float(x) for x in value)
    except (TypeError, ValueError):
        raise FitError(f"{what} must be a pixel [u, v], not {value!r}") from None
    return u, v


def valve(app, hints: dict[str, Any]) -> FitResult:
    from drake_director.perception.fit_valve import MIN_COVERAGE, fit_valve

    clicks = hints.get("clicks")
    if not clicks or len(clicks) != 2:
        raise FitError("click twice on the camera image, on either side of the valve")
    fit = app.compute(fit_valve, _cloud(app, hints), _camera(app, hints), _pair(clicks[0], "a click"),
                      _pair(clicks[1], "a click"))
    ring = make_affordance("ring", "valve", fit.X_WV, radius=fit.radius)
    return FitResult(ring, fit.coverage, MIN_COVERAGE,
                     f"rim radius {fit.radius:.3f} m, {fit.coverage:.0%} of it seen, RMS {fit.rms * 1e3:.1f} mm",
                     {"fit": fit})


def valve_auto(app, hints: dict[str, Any]) -> FitResult:
    """The valve without clicks: valve_clicks finds where they would go."""
    from drake_director.perception.fit_valve import MIN_COVERAGE, fit_valve_automatically

    fit, clicks = app.compute(fit_valve_automatically, _cloud(app, hints), _camera(app, hints))
    ring = make_affordance("ring", "valve", fit.X_WV, radius=fit.radius)
    return FitResult(ring, fit.coverage, MIN_COVERAGE,
                     f"found in view; rim radius {fit.radius:.3f} m, {fit.coverage:.0%} of it seen, "
                     f"RMS {fit.rms * 1e3:.1f} mm", {"fit": fit, "clicks": clicks})


def platform(app, hints: dict[str, Any]) -> FitResult:
    from drake_director.perception.fit_platform import MIN_INLIERS, fit_platform

    stance = hints.get("stance")
    if stance is None:
        state = app.robot_link.state()
        if state is None:
            raise FitError("no robot state yet: the platform fit needs where the robot stands")
        ik = app.kinematics
        stance = ik.stance_frame(ik.q_from_state(state))
    fit = app.compute(fit_platform, _cloud(app, hints), stance)
    board = make_affordance("platform", "platform", fit.X_WP)
    if fit.height is not None and fit.height > 0.02:  # the ground was seen: the board's height is measured
        sx, sy, _ = board.dim("size")
        board = make_affordance("platform", "platform", fit.X_WP, size=(sx, sy, fit.height))
    return FitResult(board, float(fit.inliers), float(MIN_INLIERS),
                     f"edge {fit.edge_length:.2f} m seen, {fit.inliers} of {fit.candidates} edge points on it, "
                     f"RMS {fit.rms * 1e3:.1f} mm", {"fit": fit})


def door(app, hints: dict[str, Any]) -> FitResult:
    from drake_director.perception.fit_door import fit_door

    fit = app.compute(fit_door, _cloud(app, hints), _camera(app, hints), _pair(hints.get("click"), "click"))
    affordance = make_affordance("door", "door", fit.X_WD, width=fit.width, height=fit.height, hinge=fit.hinge,
                                 handle_height=fit.handle_height, handle_inset=max(fit.handle_inset, 0.0),
                                 handle_standoff=fit.handle_standoff)
    return FitResult(affordance, float(fit.handle_points), 8.0,
                     f"{fit.width:.2f} x {fit.height:.2f} m, hinge {fit.hinge}, handle at "
                     f"{fit.handle_height:.2f} m", {"fit": fit})


def _affordance(app, hints, key: str, type_name: str):
    from drake_director.core.object_model import ObjectModelError

    name = hints.get(key, key)
    try:
        found = app.affordances.get(name)
    except ObjectModelError:
        raise FitError(f"no {type_name} '{name}' to fit from; fit the {type_name} first") from None
    if found.type_name != type_name:
        raise FitError(f"'{name}' is a {found.type_name}, not a {type_name}")
    return found


def doorway(app, hints: dict[str, Any]) -> FitResult:
    """The frame around the door (hint ``door``: its affordance, fitted shut)."""
    from drake_director.perception.fit_doorway import MIN_WALL_POINTS, fit_doorway

    door = _affordance(app, hints, "door", "door")
    fit = app.compute(fit_doorway, _cloud(app, hints), door.pose().GetAsMatrix4(), float(door.dim("width")))
    from pydrake.math import RigidTransform

    made = make_affordance("doorway", "doorway", RigidTransform(fit.X_WP), width=fit.width,
                           height=float(door.dim("height")), recess=fit.recess, door_offset=fit.door_offset)
    return FitResult(made, float(fit.wall_points), float(MIN_WALL_POINTS),
                     f"opening {fit.width:.2f} m, the door {100 * fit.recess:.1f} cm behind the wall's face",
                     {"fit": fit})


def door_swing(app, hints: dict[str, Any]) -> FitResult:
    """How far the door stands open (hints ``door``, ``doorway``: the door
    and its frame, fitted shut): the door affordance turned about its hinge
    to where its leaf is seen."""
    from pydrake.common.eigen_geometry import AngleAxis
    from pydrake.math import RigidTransform, RotationMatrix

    from drake_director.perception.fit_doorway import MIN_LEAF_POINTS, fit_door_swing

    door, frame = _affordance(app, hints, "door", "door"), _affordance(app, hints, "doorway", "doorway")
    X_shut = frame.door_shut()
    X_WH = X_shut @ door.derived_frames()["hinge_axis"]
    fit = app.compute(fit_door_swing, _cloud(app, hints), X_WH.GetAsMatrix4(), float(door.dim("width")),
                      float(door.dim("thickness")))
    axis, centre = X_WH.rotation().col(2), X_WH.translation()
    R = RotationMatrix(AngleAxis(fit.angle, axis))
    X_open = RigidTransform(R @ X_shut.rotation(), centre + R.matrix() @ (X_shut.translation() - centre))
    dims = {d[0]: door.dim(d[0]) for d in door.dimensions}
    return FitResult(make_affordance("door", door.name, X_open, **dims), float(fit.leaf_points),
                     float(MIN_LEAF_POINTS), f"open {math.degrees(fit.angle):.0f} deg ({fit.leaf_points} points on "
                     "the leaf)", {"fit": fit})


def lever(app, hints: dict[str, Any]) -> FitResult:
    from drake_director.perception.fit_lever import MIN_ARM_POINTS, fit_lever

    fit = app.compute(fit_lever, _cloud(app, hints), _camera(app, hints), _pair(hints.get("click"), "click"))
    affordance = make_affordance("lever", "lever", fit.X_WL, arm_length=fit.arm_length,
                                 arm_standoff=fit.arm_standoff, points=fit.points, pivot_height=fit.pivot_height)
    return FitResult(affordance, float(fit.arm_points), float(MIN_ARM_POINTS),
                     f"{fit.arm_length:.2f} m arm pointing {fit.points}, {fit.pulled_deg:.0f} deg down, pivot "
                     f"{fit.pivot_height:.2f} m up", {"fit": fit})


def _socket_fit(app, hints):
    from drake_director.perception.fit_plug import fit_socket

    plug, socket = make_affordance("plug", "plug"), make_affordance("socket", "socket")
    return app.compute(fit_socket, _cloud(app, hints), _camera(app, hints), _pair(hints.get("click"), "click"),
                       socket_length=socket.dim("depth") + socket.dim("wall"),
                       socket_depth=socket.dim("depth"), socket_size=socket.dim("bore") + 2 * socket.dim("wall"),
                       grip_size=plug.dim("grip_size"), prong_length=plug.dim("prong_length"))


def plug(app, hints: dict[str, Any]) -> FitResult:
    """The plug standing in a socket (a click on its grip)."""
    from drake_director.perception.fit_plug import MIN_GRIP_POINTS

    fit = _socket_fit(app, hints)
    if fit.X_WP is None:
        raise FitError("no plug stands in the socket at the click: click on the plug's grip")
    height = fit.mouth_height + (fit.X_WP.translation()[2] - fit.X_WS.translation()[2])
    return FitResult(make_affordance("plug", "plug", fit.X_WP, height=height), float(fit.grip_points),
                     float(MIN_GRIP_POINTS), f"in a socket {fit.mouth_height:.2f} m up, its tip "
                     f"{100 * (fit.X_WS.inverse() @ fit.X_WP).translation()[0]:+.1f} cm from the mouth", {"fit": fit})


def socket(app, hints: dict[str, Any]) -> FitResult:
    """An empty socket (a click on it)."""
    from drake_director.perception.fit_plug import MIN_SOCKET_POINTS

    fit = _socket_fit(app, hints)
    if fit.X_WP is not None:
        raise FitError("the socket at the click holds the plug: click on the empty socket")
    return FitResult(make_affordance("socket", "socket", fit.X_WS, mouth_height=fit.mouth_height),
                     float(fit.socket_points), float(MIN_SOCKET_POINTS),
                     f"mouth {fit.mouth_height:.2f} m up ({fit.socket_points} points)", {"fit": fit})


def drill(app, hints: dict[str, Any]) -> FitResult:
    from drake_director.perception.fit_drill import MIN_ON_MODEL, fit_drill

    fit = app.compute(fit_drill, _cloud(app, hints), _camera(app, hints), _pair(hints.get("click"), "click"))
    return FitResult(make_affordance("drill", "drill", fit.X_WD), fit.on_model, MIN_ON_MODEL,
                     f"{fit.on_model:.0%} of {fit.points} points on the model", {"fit": fit})


def _region(hints):
    region = hints.get("region")
    return None if region is None else (np.asarray(region[0], dtype=float), np.asarray(region[1], dtype=float))


def support_surfaces(app, hints: dict[str, Any]) -> FitResult:
    from drake_director.perception.fit_surfaces import fit_support_surfaces

    found = app.compute(fit_support_surfaces, _cloud(app, hints), region=_region(hints),
                        cell=float(hints.get("cell", 0.0)))
    boxes = [make_affordance("box", f"surface {k + 1}", s.X_WB, size=s.size) for k, s in enumerate(found)]
    return FitResult(boxes[0], float(len(found)), 1.0, f"{len(found)} support surface(s), highest "
                     f"{found[0].top_height:.2f} m", {"surfaces": found}, others=boxes[1:])


def objects(app, hints: dict[str, Any]) -> FitResult:
    from drake_director.perception.fit_objects import fit_object_hulls

    hulls = app.compute(fit_object_hulls, _cloud(app, hints), region=_region(hints))
    made = [make_affordance("convex_hull", f"object {k + 1}", h.X_WB,
                            points=tuple(tuple(map(float, v)) for v in h.vertices)) for k, h in enumerate(hulls)]
    return FitResult(made[0], float(len(hulls)), 1.0, f"{len(hulls)} object(s)", {"hulls": hulls}, others=made[1:])


CLICKED = ("valve", "door", "lever", "plug", "socket", "drill")
"""The fits that take the operator's clicks on the camera image as hints."""

FIT_MODULES = tuple(f"drake_director.perception.{m}" for m in
                    ("fit_valve", "fit_platform", "fit_door", "fit_doorway", "fit_lever", "fit_plug", "fit_drill",
                     "fit_surfaces", "fit_objects"))
"""The modules holding the fits' geometry: what a compute worker preloads."""


def _refusals_as_results(fitter):
    """A fit's refusal is a result the task shows, never an exception."""

    def run(app, hints: dict[str, Any]) -> FitResult:
        try:
            return fitter(app, hints)
        except (FitError, SensorUnavailable) as e:
            return FitResult(None, 0.0, 1.0, str(e))

    run.__name__ = fitter.__name__
    run.__doc__ = fitter.__doc__
    run.uses_sensors = True  # FitAffordance waits for a sweep and a frame first
    run.takes_clicks = fitter.__name__ in CLICKED  # the UI hands it the camera view's clicks
    return run


FITTERS = {f.__name__: _refusals_as_results(f) for f in (valve, valve_auto, platform, door, doorway, door_swing, lever,
                                                          plug, socket, drill, support_surfaces, objects)}


__all__ = ["CLICKED", "FITTERS", "FIT_MODULES"]
