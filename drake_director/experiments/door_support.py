"""What a headless run of the door task needs of the simulated world
(app/headless_run.RunSupport): where the operator model clicks on the door
(on its face, a little above the handle, as seen in the head camera) and the
gauges a run is scored by: how far the door is open and its handle pressed
(the plant's joints) and how far the pelvis is past the threshold (the
touches are the task experiment's ManipulationWatch's). The door sequence
gives it (task_sequences/door.py: make_run_support).
"""

from __future__ import annotations

import numpy as np

from drake_director.app.headless_run import Gauge, HeadlessRun, RunSupport
from drake_director.experiments.door_scenarios import door_truth
from drake_director.perception.camera_model import CameraModel

CLICK_HEIGHTS = (1.4, 1.3, 1.2, 0.8, 0.7, 0.6)
"""The operator clicks on the door's face at its middle, clear of the handle (1 m up): as high of these
[m] as the camera shows with a margin, as a person clicks on what they see."""
MARGIN = 20
"""Pixels from the image's edge."""


def _has_door(run: HeadlessRun) -> bool:
    return run.system.sim.plant.HasModelInstanceNamed("door")


def click_on_door(run: HeadlessRun, camera: CameraModel) -> list[tuple[float, float]]:
    """One click on the door's face, at its middle (the closed door's truth)."""
    if not _has_door(run):
        raise ValueError(f"the operator model cannot click on the door: scenario '{run.system.scenario.name}' "
                         "has none")
    truth = door_truth(run.system.sim.plant, run.plant_context())
    points = np.array([truth.X_WF @ np.array([0.0, 0.0, z]) for z in CLICK_HEIGHTS])
    uvs, depths = camera.project(points)
    for (u, v), depth in zip(uvs, depths):
        if depth > 0 and MARGIN <= u < camera.width - MARGIN and MARGIN <= v < camera.height - MARGIN:
            return [(float(u), float(v))]
    raise ValueError("the door is not in the head camera's view: turn the head toward it first")


def door_opened_deg(run: HeadlessRun) -> float | None:
    return door_truth(run.system.sim.plant, run.plant_context()).opened_deg if _has_door(run) else None


def handle_deg(run: HeadlessRun) -> float | None:
    return door_truth(run.system.sim.plant, run.plant_context()).handle_deg if _has_door(run) else None


def pelvis_beyond(run: HeadlessRun) -> float | None:
    """m: the pelvis past the door's threshold, into the room (negative: in front of it)."""
    if not _has_door(run):
        return None
    plant, context = run.system.sim.plant, run.plant_context()
    pelvis = plant.GetBodyByName(run.system.sim.robot.base_link).EvalPoseInWorld(context).translation()
    return door_truth(plant, context).beyond_threshold(pelvis)


DOOR_OPENED = Gauge("door opened", "deg", door_opened_deg)
HANDLE_PRESSED = Gauge("handle pressed", "deg", handle_deg)
PELVIS_BEYOND = Gauge("pelvis beyond the threshold", "m", pelvis_beyond)


DOOR_OPENED_DEG = 70.0
PELVIS_THROUGH = 1.0


def door_goals() -> list:
    """What a door run succeeds by (manipulation_truth.Goal): the door open
    past DOOR_OPENED_DEG and the pelvis PELVIS_THROUGH m past its threshold, at the end."""
    from drake_director.experiments.manipulation_truth import Goal

    return [Goal(DOOR_OPENED, DOOR_OPENED_DEG, at_least=True, final=True),
            Goal(PELVIS_BEYOND, PELVIS_THROUGH, at_least=True, final=True)]


def door_run_support() -> RunSupport:
    return RunSupport(click_targets={"door": click_on_door},
                      gauges=[DOOR_OPENED, HANDLE_PRESSED, PELVIS_BEYOND])


__all__ = ["CLICK_HEIGHTS", "DOOR_OPENED", "DOOR_OPENED_DEG", "PELVIS_THROUGH", "door_goals", "HANDLE_PRESSED", "PELVIS_BEYOND", "click_on_door", "door_opened_deg", "door_run_support", "handle_deg", "pelvis_beyond"]
