"""Randomized trials of every fit against ground truth: the tests assert on
them, the benchmark reports them. Each trial draws a scene, sweeps it with
noise and dropouts drawn too, gives the fit the hint an operator would
(clicks a few pixels off, a stance frame), times the fit and scores it.

Tolerances, and why:
- valve: 1 cm, 2 degrees (the issue's figure; the grasp closes on a 3 cm rim);
- platform edge: 1 cm across the edge, 2 degrees (the paper's overhanging
  footstep is placed from it);
- door: the handle's pivot within 2 cm and the face within 2 degrees, the
  hinge side right (a 2 cm error still lands the palm on a 12 cm lever);
- drill: 1.5 cm on the table, 5 degrees of heading (the grip is 5 cm across;
  the head's direction decides the side of the grasp);
- support surfaces: every block or step found once, nothing else; the top's
  height within 1 cm (a foot's step height), its centre within 3 cm and
  heading within 5 degrees (a 26 cm foot on a 20-60 cm top);
- socket: its mouth within 3 mm across and up, 5 mm along its axis, 2
  degrees (a plug 7 mm off the axis meets the rim, not the chamfer; the
  grasp and the arm take the rest);
- object hulls: one hull per object, each hull inside its object's box
  grown by 3 cm (planning keeps clear of the hull).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from drake_director.perception.clouds import FitError
from drake_director.config.sensor_settings import LidarSettings


@dataclass
class Trial:
    ok: bool
    fit_ms: float
    sweep_ms: float
    errors: dict[str, float] = field(default_factory=dict)
    message: str = ""


def _noise(rng: np.random.Generator, trial: int) -> LidarSettings:
    return LidarSettings(range_noise=rng.uniform(0.002, 0.01), dropout=rng.uniform(0.0, 0.05), seed=trial)


def _timed(fn: Callable, *args):
    t = time.perf_counter()
    return fn(*args), 1e3 * (time.perf_counter() - t)


def _yaw(R) -> float:
    x = R.col(0)
    return math.atan2(x[1], x[0])


def _wrap(angle: float, period: float = 2 * math.pi) -> float:
    return (angle + period / 2) % period - period / 2


def valve_trial(rng: np.random.Generator, trial: int) -> Trial:
    from drake_director.perception.fit_valve import fit_valve
    from drake_director.experiments.valve_scene import random_valve_scene, sweep

    scene = random_valve_scene(rng)
    points, sweep_ms = _timed(sweep, scene, _noise(rng, trial))
    a, b = scene.clicks(rng)
    fit, ms = _timed(fit_valve, points, scene.camera, a, b)
    position = float(np.linalg.norm(fit.X_WV.translation() - scene.centre))
    angle = math.degrees(math.acos(np.clip(fit.X_WV.rotation().col(2) @ scene.axis, -1.0, 1.0)))
    return Trial(position <= 0.01 and angle <= 2.0, ms, sweep_ms, {"error_mm": 1e3 * position, "angle_deg": angle})


def platform_trial(rng: np.random.Generator, trial: int) -> Trial:
    from drake_director.perception.fit_platform import fit_platform
    from drake_director.perception.scene_kit import random_platform_scene

    scene, X_WF = random_platform_scene(rng)
    points, sweep_ms = _timed(scene.sweep, _noise(rng, trial))
    fit, ms = _timed(fit_platform, points, X_WF)
    truth = scene.objects[0].pose()
    e = fit.X_WP.translation() - truth.translation()
    across = abs(float(e @ truth.rotation().col(0)))
    height = abs(float(e @ truth.rotation().col(2)))
    angle = math.degrees(math.acos(min(1.0, abs(fit.X_WP.rotation().col(1) @ truth.rotation().col(1)))))
    into = fit.X_WP.rotation().col(0) @ truth.rotation().col(0) > 0.9
    ok = across <= 0.01 and height <= 0.01 and angle <= 2.0 and into
    return Trial(ok, ms, sweep_ms, {"error_mm": 1e3 * across, "height_mm": 1e3 * height, "angle_deg": angle})


def door_trial(rng: np.random.Generator, trial: int) -> Trial:
    from drake_director.perception.fit_door import fit_door
    from drake_director.perception.scene_kit import random_door_scene

    scene = random_door_scene(rng)
    door = scene.objects[0]
    points, sweep_ms = _timed(scene.sweep, _noise(rng, trial))
    click = scene.click_on(door.pose() @ np.array([0.0, 0.0, 1.4]), rng)  # on the door, above the handle
    fit, ms = _timed(fit_door, points, scene.camera, click)
    handle = float(np.linalg.norm(fit.handle - door.frame_pose("handle").translation()))
    angle = math.degrees(math.acos(min(1.0, fit.X_WD.rotation().col(0) @ door.pose().rotation().col(0))))
    ok = handle <= 0.02 and angle <= 2.0 and fit.hinge == door.dim("hinge")
    return Trial(ok, ms, sweep_ms, {"error_mm": 1e3 * handle, "angle_deg": angle})


def socket_trial(rng: np.random.Generator, trial: int) -> Trial:
    from drake_director.core.affordances import make_affordance
    from drake_director.perception.fit_plug import fit_socket
    from drake_director.perception.scene_kit import random_socket_scene

    scene = random_socket_scene(rng)
    socket, plug = scene.objects[0], make_affordance("plug", "plug")
    points, sweep_ms = _timed(scene.sweep, _noise(rng, trial))
    rim = socket.pose() @ np.array([0.0, 0.0, socket.dim("bore") / 2 + socket.dim("wall") / 2])
    sizes = dict(socket_length=socket.dim("depth") + socket.dim("wall"), socket_depth=socket.dim("depth"),
                 socket_size=socket.dim("bore") + 2 * socket.dim("wall"), grip_size=plug.dim("grip_size"),
                 prong_length=plug.dim("prong_length"))
    fit, ms = _timed(lambda *a: fit_socket(*a, **sizes), points, scene.camera, scene.click_on(rim, rng))
    along, across, up = socket.pose().rotation().inverse() @ (fit.X_WS.translation() - socket.pose().translation())
    angle = math.degrees(math.acos(min(1.0, fit.X_WS.rotation().col(0) @ socket.pose().rotation().col(0))))
    ok = abs(across) <= 0.003 and abs(up) <= 0.003 and abs(along) <= 0.005 and angle <= 2.0 and fit.X_WP is None
    return Trial(bool(ok), ms, sweep_ms, {"grip_points": float(fit.grip_points), "across_mm": 1e3 * across, "up_mm": 1e3 * up, "along_mm": 1e3 * along,
                                          "angle_deg": angle})


def drill_trial(rng: np.random.Generator, trial: int) -> Trial:
    from drake_director.perception.fit_drill import fit_drill
    from drake_director.perception.scene_kit import random_drill_scene

    scene = random_drill_scene(rng)
    drill = scene.objects[1]
    points, sweep_ms = _timed(scene.sweep, _noise(rng, trial))
    click = scene.click_on(drill.frame_pose("grasp").translation(), rng)
    fit, ms = _timed(fit_drill, points, scene.camera, click)
    e = fit.X_WD.translation() - drill.pose().translation()
    yaw = abs(math.degrees(_wrap(_yaw(fit.X_WD.rotation()) - _yaw(drill.pose().rotation()))))
    position = float(np.linalg.norm(e))
    return Trial(position <= 0.015 and yaw <= 5.0, ms, sweep_ms, {"error_mm": 1e3 * position, "angle_deg": yaw})


def surfaces_trial(rng: np.random.Generator, trial: int) -> Trial:
    from drake_director.perception.fit_surfaces import fit_support_surfaces
    from drake_director.perception.scene_kit import random_terrain_scene

    scene = random_terrain_scene(rng, stairs=trial % 2 == 1)
    points, sweep_ms = _timed(scene.sweep, _noise(rng, trial))
    found, ms = _timed(fit_support_surfaces, points)
    worst = {"error_mm": 0.0, "height_mm": 0.0, "angle_deg": 0.0}
    ok = len(found) == len(scene.objects)
    used = set()
    for box in scene.objects:
        X, size = box.pose(), box.dim("size")
        top = X.translation() + [0.0, 0.0, size[2] / 2]
        k = min(range(len(found)), key=lambda i: np.linalg.norm(found[i].X_WB.translation()[:2] - top[:2]))
        used.add(k)
        s = found[k]
        centre = float(np.linalg.norm(s.X_WB.translation()[:2] - top[:2]))
        height = abs(s.X_WB.translation()[2] + s.size[2] / 2 - top[2])
        angle = abs(math.degrees(_wrap(_yaw(s.X_WB.rotation()) - _yaw(X.rotation()), math.pi / 2)))
        worst = {"error_mm": max(worst["error_mm"], 1e3 * centre), "height_mm": max(worst["height_mm"], 1e3 * height),
                 "angle_deg": max(worst["angle_deg"], angle)}
        ok &= centre <= 0.03 and height <= 0.01 and angle <= 5.0
    ok &= len(used) == len(scene.objects)
    return Trial(bool(ok), ms, sweep_ms, worst)


def objects_trial(rng: np.random.Generator, trial: int) -> Trial:
    from drake_director.perception.fit_objects import fit_object_hulls
    from drake_director.perception.scene_kit import random_objects_scene

    scene = random_objects_scene(rng)
    points, sweep_ms = _timed(scene.sweep, _noise(rng, trial))
    hulls, ms = _timed(fit_object_hulls, points)
    ok = len(hulls) == len(scene.objects)
    for obj in scene.objects:
        X, size = obj.bounding_box()
        inside = [np.all(np.abs((X.inverse() @ (h.X_WB.translation() + h.vertices).T).T) <= size / 2 + 0.03)
                  for h in hulls]
        ok &= sum(inside) == 1
    return Trial(bool(ok), ms, sweep_ms, {"hulls": float(len(hulls)), "objects": float(len(scene.objects))})


TRIALS: dict[str, Callable[[np.random.Generator, int], Trial]] = {
    "valve": valve_trial, "platform": platform_trial, "door": door_trial, "drill": drill_trial, "socket": socket_trial,
    "surfaces": surfaces_trial, "objects": objects_trial,
}


def run_trials(name: str, count: int, seed: int = 2026) -> list[Trial]:
    """``count`` trials of one fit; a fit that refuses counts as a failed trial."""
    rng = np.random.default_rng(seed)
    out = []
    for trial in range(count):
        try:
            out.append(TRIALS[name](rng, trial))
        except FitError as e:
            out.append(Trial(False, float("nan"), float("nan"), message=str(e)))
    return out
