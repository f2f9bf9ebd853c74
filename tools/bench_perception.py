#!/usr/bin/env python3
"""Perception benchmark: LIDAR sweep simulation, camera frame, every fit.

Usage: python tools/bench_perception.py [--trials N]
Runs the randomized trials of drake_director/experiments/fit_trials.py (the
tests' own, with their tolerances), prints failures and a summary, then one
JSON object as the last line:
  sweep_s              median wall time to simulate one 6 s sweep (~260k rays)
  camera_frame_ms      median time of one head-camera frame in the sim (render colour + depth, encode, publish)
  valve_fit_median_ms, valve_fit_error_mm, valve_success_rate
  <fit>_median_ms, <fit>_p95_ms, <fit>_success_rate, <fit>_error_mm for
  platform, door, drill, surfaces, objects (error: the fit's main figure,
  median of the successful trials; success: within tolerance)
  terrain_field_fit_median_ms, terrain_field_fit_max_ms, terrain_field_cells_ok
  the support-surface fit of a DRC terrain field (12 cells) swept from 0.7 m
  before it; ok: the fraction of cells in full view fitted within 2 cm and
  2 degrees, each its own surface
  stairs_fit_median_ms, stairs_levels_ok   the same for the DRC stairs
Only in-process LCM (memq://) is used: nothing leaves the machine.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from drake_director.comms.lcm_handle import make_lcm  # noqa: E402
from drake_director.experiments.fit_trials import TRIALS, run_trials  # noqa: E402
from drake_director.config.scenario import load_scenario  # noqa: E402
from drake_director.sim.builder import build_sim  # noqa: E402


def bench_camera(frames: int = 20) -> float:
    sim = build_sim(load_scenario("valve"), make_lcm("memq://"), control="limp")
    publisher = sim.sensors["head_camera"]
    context = sim.diagram.CreateDefaultContext()
    plant_context = sim.plant.GetMyMutableContextFromRoot(context)
    pub_context = publisher.GetMyContextFromRoot(context)
    neck = sim.plant.GetJointByName("neck_ay")
    times = []
    for k in range(frames + 2):
        neck.set_angle(plant_context, 0.3 * math.sin(k))  # a new view: nothing cached
        publisher.request()  # as a sensor request does
        t = time.perf_counter()
        publisher.publish_if_due(pub_context)
        times.append(time.perf_counter() - t)
    return 1e3 * statistics.median(times[2:])


def bench_courses(trials: int = 5) -> dict[str, float]:
    from drake_director.config.sensor_settings import LidarSettings
    from drake_director.perception.fit_surfaces import fit_support_surfaces
    from drake_director.perception.scene_kit import drc_stairs_course, drc_terrain_course

    out: dict[str, float] = {}
    for name, make in (("terrain_field", drc_terrain_course), ("stairs", drc_stairs_course)):
        times, ok, total = [], 0, 0
        for seed in range(trials):
            course = make(np.random.default_rng(seed))
            scene = course.scene(-0.7)
            points = scene.sweep(LidarSettings(seed=seed))
            t = time.perf_counter()
            found = fit_support_surfaces(points)
            times.append(1e3 * (time.perf_counter() - t))
            matches = course.match(found)
            distinct = len({m.surface for m in matches}) == len(matches)
            for k, m in enumerate(matches):
                if course.visible_fraction(scene, k) >= 0.95:
                    total += 1
                    ok += distinct and m.position_m <= 0.02 and m.tilt_deg <= 2.0
        key = "terrain_field_cells_ok" if name == "terrain_field" else "stairs_levels_ok"
        out[f"{name}_fit_median_ms"] = round(statistics.median(times), 1)
        out[f"{name}_fit_max_ms"] = round(max(times), 1)
        out[key] = round(ok / max(total, 1), 3)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=40)
    args = parser.parse_args()
    result: dict[str, float | None] = {}
    sweeps = []
    for name in TRIALS:
        trials = run_trials(name, args.trials)
        fit_ms = [t.fit_ms for t in trials if np.isfinite(t.fit_ms)]
        sweeps += [t.sweep_ms for t in trials if np.isfinite(t.sweep_ms)]
        errors = [t.errors["error_mm"] for t in trials if t.ok and "error_mm" in t.errors]
        rate = sum(t.ok for t in trials) / args.trials
        result[f"{name}_median_ms"] = round(statistics.median(fit_ms), 2) if fit_ms else None
        result[f"{name}_p95_ms"] = round(float(np.percentile(fit_ms, 95)), 2) if fit_ms else None
        result[f"{name}_success_rate"] = round(rate, 3)
        if errors:
            result[f"{name}_error_mm"] = round(statistics.median(errors), 2)
        for k, t in enumerate(trials):
            if not t.ok:
                print(f"{name} trial {k}: {t.message or t.errors}", file=sys.stderr)
        print(f"{name}: median {result[f'{name}_median_ms']} ms, {rate:.0%} within tolerance", file=sys.stderr)
    result["valve_fit_median_ms"] = result.pop("valve_median_ms")
    result["valve_fit_error_mm"] = result.pop("valve_error_mm", None)
    result["sweep_s"] = round(1e-3 * statistics.median(sweeps), 4)
    result["camera_frame_ms"] = round(bench_camera(), 2)
    result.update(bench_courses())
    first = ["sweep_s", "camera_frame_ms", "valve_fit_median_ms", "valve_fit_error_mm", "valve_success_rate"]
    print(json.dumps({**{k: result[k] for k in first}, **{k: v for k, v in result.items() if k not in first}}))


if __name__ == "__main__":
    main()
