#!/usr/bin/env python3
"""Perception benchmark: LIDAR sweep simulation, camera frame, valve fit.

Usage: python tools/bench_perception.py [--trials N]
Prints progress, then one JSON object as the last line:
  sweep_s              median wall time to simulate one 6 s sweep (~260k rays) of the valve scene
  camera_frame_ms      median time of one head-camera frame in the sim (render colour + depth, encode, publish)
  valve_fit_median_ms  median time of the two-click valve fit
  valve_fit_error_mm   median centre error of the successful fits
  valve_angle_error_deg  median axis error of the successful fits
  valve_success_rate   share of random trials fitted within 1 cm and 2 degrees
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

from drake_director.lcm_handle import make_lcm  # noqa: E402
from drake_director.perception.clouds import FitError  # noqa: E402
from drake_director.perception.fit_valve import fit_valve  # noqa: E402
from drake_director.perception.lidar import SpinningLidar  # noqa: E402
from drake_director.perception.valve_scene import random_valve_scene  # noqa: E402
from drake_director.scenario import load_scenario  # noqa: E402
from drake_director.sensor_settings import LidarSettings  # noqa: E402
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=40)
    args = parser.parse_args()
    rng = np.random.default_rng(2026)
    sweep_times, fit_times, errors, angles, good = [], [], [], [], 0
    for trial in range(args.trials):
        scene = random_valve_scene(rng)
        settings = LidarSettings(range_noise=rng.uniform(0.002, 0.01), dropout=rng.uniform(0.0, 0.05), seed=trial)
        lidar = SpinningLidar(settings, scene.world)
        t = time.perf_counter()
        points = lidar.sweep(scene.X_WS, scene.poses)
        sweep_times.append(time.perf_counter() - t)
        a, b = scene.clicks(rng)
        t = time.perf_counter()
        try:
            fit = fit_valve(points, scene.camera, a, b)
        except FitError as e:
            fit_times.append(time.perf_counter() - t)
            print(f"trial {trial}: fit failed: {e}", file=sys.stderr)
            continue
        fit_times.append(time.perf_counter() - t)
        error = float(np.linalg.norm(fit.X_WV.translation() - scene.centre))
        angle = math.degrees(math.acos(np.clip(fit.X_WV.rotation().col(2) @ scene.axis, -1, 1)))
        errors.append(error)
        angles.append(angle)
        good += error <= 0.01 and angle <= 2.0
    camera_ms = bench_camera()
    p = np.percentile
    print(f"sweep: median {statistics.median(sweep_times):.3f} s (p95 {p(sweep_times, 95):.3f}); "
          f"points per sweep ~{len(points)}", file=sys.stderr)
    print(f"valve fit: median {1e3 * statistics.median(fit_times):.1f} ms (p95 {1e3 * p(fit_times, 95):.1f}), "
          f"{good}/{args.trials} within 1 cm and 2 deg", file=sys.stderr)
    result = {
        "sweep_s": round(statistics.median(sweep_times), 4),
        "camera_frame_ms": round(camera_ms, 2),
        "valve_fit_median_ms": round(1e3 * statistics.median(fit_times), 2),
        "valve_fit_p95_ms": round(1e3 * float(p(fit_times, 95)), 2),
        "valve_fit_error_mm": round(1e3 * statistics.median(errors), 2) if errors else None,
        "valve_angle_error_deg": round(statistics.median(angles), 3) if angles else None,
        "valve_success_rate": round(good / args.trials, 3),
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
