"""What a headless run of the surprise plug task needs of the simulated
world (app/headless_run.RunSupport): where the operator model clicks (on
the plug's grip, standing in its socket; on the empty socket's rim, as seen
in the head camera) and the gauge a run is scored by: whether the plug is
seated in the second socket (experiments/surprise_scenarios.plug_truth).
The plug sequence gives it (task_sequences/surprise_plug.py: make_run_support).
"""

from __future__ import annotations

import numpy as np

from drake_director.app.headless_run import Gauge, HeadlessRun, RunSupport
from drake_director.experiments.surprise_scenarios import SOCKETS, plug_truth
from drake_director.perception.camera_model import CameraModel

TARGET = SOCKETS[1]
"""The scenario's second socket, where the plug is to go (it starts in the first)."""
MARGIN = 20
"""Pixels from the image's edge."""


def _model():
    from drake_director.core.affordances import make_affordance

    return make_affordance("plug", "plug"), make_affordance("socket", "socket")


def _has_plug(run: HeadlessRun) -> bool:
    return run.system.sim.plant.HasModelInstanceNamed("plug")


def _frame(run: HeadlessRun, model: str, frame: str):
    plant = run.system.sim.plant
    return plant.GetFrameByName(frame, plant.GetModelInstanceByName(model)).CalcPoseInWorld(run.plant_context())


def _click(run: HeadlessRun, camera: CameraModel, point: np.ndarray, what: str) -> list[tuple[float, float]]:
    (uv,), (depth,) = camera.project(point[None, :])
    if depth > 0 and MARGIN <= uv[0] < camera.width - MARGIN and MARGIN <= uv[1] < camera.height - MARGIN:
        return [(float(uv[0]), float(uv[1]))]
    raise ValueError(f"{what} is not in the head camera's view: turn the head toward it first")


def click_on_plug(run: HeadlessRun, camera: CameraModel) -> list[tuple[float, float]]:
    """One click on the middle of the plug's grip, its back (the face the cable leaves)."""
    if not _has_plug(run):
        raise ValueError(f"the operator model cannot click on the plug: scenario '{run.system.scenario.name}' has none")
    plug, _ = _model()
    back = plug.frame_pose("tail").translation() + [0.003, 0.0, 0.0]
    return _click(run, camera, _frame(run, "plug", "plug") @ back, "the plug")


def click_on_socket(run: HeadlessRun, camera: CameraModel) -> list[tuple[float, float]]:
    """One click on the empty socket's front, on its rim above the bore."""
    if not _has_plug(run):
        raise ValueError(f"the operator model cannot click on a socket: scenario '{run.system.scenario.name}' "
                         "has none")
    _, socket = _model()
    rim = np.array([-0.002, 0.0, socket.dim("bore") / 2 + socket.dim("wall") / 2])
    return _click(run, camera, _frame(run, TARGET, "socket") @ rim, "the empty socket")


def plug_seated(run: HeadlessRun) -> float | None:
    """1 when the plug is seated in the second socket, else 0."""
    if not _has_plug(run):
        return None
    return 1.0 if plug_truth(run.system.sim.plant, run.plant_context(), TARGET).seated() else 0.0


def plug_depth_mm(run: HeadlessRun) -> float | None:
    """How far the plug's tip is short of the second socket's bottom [mm] (while in it; else None)."""
    if not _has_plug(run):
        return None
    truth = plug_truth(run.system.sim.plant, run.plant_context(), TARGET)
    return 1e3 * truth.depth_error if truth.socket else None


PLUG_SEATED = Gauge("plug seated", "", plug_seated)


def plug_goals() -> list:
    """What a plug run succeeds by (manipulation_truth.Goal): the plug seated in the second socket at the end."""
    from drake_director.experiments.manipulation_truth import Goal

    return [Goal(PLUG_SEATED, 1.0, at_least=True, final=True)]


def plug_run_support() -> RunSupport:
    return RunSupport(click_targets={"plug": click_on_plug, "socket": click_on_socket}, gauges=[PLUG_SEATED])


__all__ = ["PLUG_SEATED", "TARGET", "click_on_plug", "click_on_socket", "plug_depth_mm", "plug_goals",
           "plug_run_support", "plug_seated"]
