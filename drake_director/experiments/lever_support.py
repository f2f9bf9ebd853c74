"""What a headless run of the surprise lever task needs of the simulated
world (app/headless_run.RunSupport): where the operator model clicks (on the
lever's arm near its pivot, as seen in the head camera) and the gauges a run
is scored by: how far the lever is pulled now and the most it was pulled
over the run (it springs back up once let go). The lever sequence gives it
(task_sequences/surprise_lever.py: make_run_support).
"""

from __future__ import annotations

import math

import numpy as np

from drake_director.app.headless_run import Gauge, HeadlessRun, RunSupport
from drake_director.experiments.surprise_scenarios import lever_truth
from drake_director.perception.camera_model import CameraModel

CLICK_ALONG = 0.2
"""The operator clicks on the arm this far along it from the pivot (of its length)."""
MARGIN = 20
"""Pixels from the image's edge."""
LEVER_PULLED_DEG = 45.0
"""A lever trial succeeds with the lever pulled down past this (the DRC's day-1 surprise task)."""


def _has_lever(run: HeadlessRun) -> bool:
    return run.system.sim.plant.HasModelInstanceNamed("lever")


def _lever_model():
    from drake_director.core.affordances import make_affordance

    return make_affordance("lever", "lever")  # the scenario's lever is the default one (world_models.lever)


def click_on_lever(run: HeadlessRun, camera: CameraModel) -> list[tuple[float, float]]:
    """One click on the front of the lever's arm near its pivot (the truth)."""
    if not _has_lever(run):
        raise ValueError(f"the operator model cannot click on the lever: scenario '{run.system.scenario.name}' "
                         "has none")
    truth = lever_truth(run.system.sim.plant, run.plant_context())
    model = _lever_model()
    toward = 1.0 if model.dim("points") == "right" else -1.0
    down = math.radians(truth.pulled_deg)
    along = CLICK_ALONG * model.dim("arm_length")
    front = model.dim("arm_standoff") + 0.5 * model.dim("arm_width")
    point = truth.X_WP @ np.array([front, toward * along * math.cos(down), -along * math.sin(down)])
    (uv,), (depth,) = camera.project(point[None, :])
    if depth > 0 and MARGIN <= uv[0] < camera.width - MARGIN and MARGIN <= uv[1] < camera.height - MARGIN:
        return [(float(uv[0]), float(uv[1]))]
    raise ValueError("the lever is not in the head camera's view: turn the head toward it first")


def lever_deg(run: HeadlessRun) -> float | None:
    return lever_truth(run.system.sim.plant, run.plant_context()).pulled_deg if _has_lever(run) else None


class MostPulled:
    """The most the lever has been pulled so far in one run (a gauge's reader:
    it is read every 0.1 s)."""

    def __init__(self):
        self.most: float | None = None

    def __call__(self, run: HeadlessRun) -> float | None:
        now = lever_deg(run)
        if now is not None:
            self.most = now if self.most is None else max(self.most, now)
        return self.most


LEVER_NOW = Gauge("lever pulled", "deg", lever_deg)


def lever_goals() -> list:
    """What a lever run succeeds by (manipulation_truth.Goal): the lever
    pulled past LEVER_PULLED_DEG at some point of the run (a gauge of its own per run)."""
    from drake_director.experiments.manipulation_truth import Goal

    return [Goal(Gauge("lever most pulled", "deg", MostPulled()), LEVER_PULLED_DEG, at_least=True, final=True)]


def lever_run_support() -> RunSupport:
    return RunSupport(click_targets={"lever": click_on_lever}, gauges=[LEVER_NOW])


__all__ = ["CLICK_ALONG", "LEVER_NOW", "LEVER_PULLED_DEG", "MostPulled", "click_on_lever", "lever_deg",
           "lever_goals", "lever_run_support"]
