#!/usr/bin/env python3
"""Benchmark: the balance controller closed loop, in sim time.

Runs, in rounds of one of each (medians reported, with the spread as noise):
- plant alone: the floating robot standing on joint servos, no QP;
- standing: 10 s under the whole-body QP controller;
- reach: a 2 s left-arm joint-space plan and 1 s of settling;
- walking: 6 steps, 1.5 m forward;
- climbing: the stairs course's nominal flight, arms tucked, the surface
  planner's footsteps onto its true treads, timed over 8 s of climbing;
and times the QP solve alone (p50/p95 over the standing runs: nearly every
tick the equality-constrained minimizer answers, see qp_solvers.py; the
share it answered is reported), and every backend by itself, on 2 s of
standing each, so the default is chosen by data.
Reach and walking run with the sim's LCM interface publishing state and
status over memq://, as `drake-director sim` does; as in the product,
nothing decodes the state messages in the sim's thread, and the balance
controller runs in a process of its own (control/controller_process.py),
its torques applying one plant step after the state they answer (the
robot's control delay). That process's start (about a second, once per
sim) is timed apart from the closed loop, as controller_start_s.
Prints one JSON object as its last line.
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from pydrake.systems.analysis import Simulator  # noqa: E402

from drake_director.control.qp_solvers import SOLVERS  # noqa: E402
from drake_director.comms.lcmtypes import plan_status_t  # noqa: E402
from drake_director.config.scenario import load_scenario  # noqa: E402
from drake_director.sim.builder import build_sim  # noqa: E402
from drake_director.app.in_process import InProcessSystem  # noqa: E402
from walking_helpers import footstep_message, sole_poses  # noqa: E402

RUNS = 5


def timed_advance(simulator, seconds: float) -> float:
    t0 = simulator.get_context().get_time()
    start = time.perf_counter()
    simulator.AdvanceTo(t0 + seconds)
    return seconds / (time.perf_counter() - start)


def plant_alone() -> float:
    sim = build_sim(load_scenario("empty", base="floating"), None, control="servo")
    simulator = Simulator(sim.diagram)
    simulator.Initialize()
    return timed_advance(simulator, 10.0)


def standing(solver: str = "proxqp", seconds: float = 10.0,
             equality_first: bool = True) -> tuple[float, list[float], list[float], float, float]:
    """Real-time factor, solve times, tick times, the share of solves the
    equality-constrained minimizer answered, and the seconds from building
    the sim to a controller ready to tick."""
    start = time.perf_counter()
    sim = build_sim(load_scenario("empty", base="floating"), None, qp_solver=solver,
                    qp_equality_first=equality_first)
    simulator = Simulator(sim.diagram)
    simulator.Initialize()
    sim.controller.wait_until_started()  # once per sim: timed apart, as controller_start_s
    start_s = time.perf_counter() - start
    rtf = timed_advance(simulator, seconds)
    timings = sim.controller.timings()
    share = timings["shortcuts"] / timings["calls"] if equality_first else 0.0
    sim.controller.close()
    return rtf, timings["solve_ms"], timings["tick_ms"], share, start_s


def reach() -> float:
    run = InProcessSystem.sim_only(scenario="empty", base="floating", record_states=False)
    run.advance(0.3)
    names = ["l_arm_shz", "l_arm_shx", "l_arm_ely", "l_arm_elx"]
    context = run.plant_context()
    q0 = [run.sim.plant.GetJointByName(n).GetOnePosition(context) for n in names]
    run.send_plan(1, names, [0.0, 2.0], [q0, [-0.1, -0.5, 1.0, 1.0]])
    rtf = timed_advance(run.simulator, 3.0)
    run.lcm.handle_timeout(0)
    run.sim.controller.close()  # (a sim is never garbage: see WholeBodyController.close)
    return rtf


def walking() -> float:
    run = InProcessSystem.sim_only(scenario="empty", base="floating", record_states=False)
    run.advance(0.5)
    soles = sole_poses(run)
    y = {side: soles[side].translation()[1] for side in soles}
    x0 = soles["left"].translation()[0]
    steps = [(side, [x0 + 0.25 * (k + 1), y[side], 0.0], 0.0)
             for k, side in enumerate(["left", "right"] * 3)]
    run.publish_plan(footstep_message(1, steps))
    run.advance(0.05)
    rtf = timed_advance(run.simulator, 10.0)
    run.advance(0.5)
    if run.messages.plan_status.last.status != plan_status_t.SUCCEEDED:
        raise SystemExit(f"bench_controller: the walk did not succeed: {run.messages.plan_status.last.reason}")
    run.sim.controller.close()
    return rtf


def climbing() -> float:
    from drake_director.experiments.course_truth import course_truth
    from drake_director.planning.footsteps import footstep_message as plan_message
    from drake_director.core.task_sequence import load_sequence
    from drake_director.planning.joint_plans import load_postures
    from drake_director.planning.surface_footsteps import SupportTop, plan_on_surfaces, sole_points_in_sole_frames

    run = InProcessSystem.sim_only(scenario="stairs", base="floating", record_states=False)
    run.advance(0.5)
    plant, context, robot = run.sim.plant, run.plant_context(), run.sim.robot
    # The arms as the stairs sequence folds them while it climbs.
    posture = load_sequence("stairs").params.get("walk_posture")
    tuck = load_postures(robot.postures_path(), robot.joint_names)[posture]
    names = list(tuck)
    run.send_plan(1, names, [0.0, 1.5], [[plant.GetJointByName(n).get_angle(context) for n in names],
                                         [tuck[n] for n in names]])
    run.advance(2.0)
    truth = course_truth(plant, context, "stairs")
    tops = [SupportTop(t.X_WT, tuple(t.size)) for t in truth]
    landing = truth[-1].X_WT
    x = landing.rotation().col(0)
    steps, _ = plan_on_surfaces(sole_poses(run), tops, landing.translation()[:2], float(np.arctan2(x[1], x[0])),
                                robot.balance.steps, sole_points_in_sole_frames(plant, context, robot.feet),
                                ground_z=0.0, max_steps=10)
    run.publish_plan(plan_message(2, steps))
    run.advance(0.05)
    rtf = timed_advance(run.simulator, 8.0)
    status = run.messages.plan_status.last
    if status.plan_id != 2 or status.status not in (plan_status_t.EXECUTING, plan_status_t.SUCCEEDED):
        raise SystemExit(f"bench_controller: the climb did not go on: {status.reason}")
    run.sim.controller.close()
    return rtf


def median_and_noise(values: list[float]) -> tuple[float, float]:
    m = statistics.median(values)
    return m, (max(values) - min(values)) / m


def main() -> int:
    # One round runs every case once, back to back, and rounds repeat: the
    # host's speed drifts over a run, so each case's median sees the same
    # mix of fast and slow moments, and the standing-to-plant ratio is taken
    # per round (paired) before its median.
    plant, stand, reach_runs, walk_runs, solve, tick, shares, startup = [], [], [], [], [], [], [], []
    climb_runs = []
    for _ in range(RUNS):
        plant.append(plant_alone())
        rtf, s, t, share, start_s = standing()
        stand.append(rtf)
        startup.append(start_s)
        solve.append(s)
        tick.append(t)
        shares.append(share)
        reach_runs.append(reach())
        walk_runs.append(walking())
        climb_runs.append(climbing())
    solve = np.concatenate(solve)
    tick = np.concatenate(tick)
    backends = {}
    for name in SOLVERS:
        _, s, _, _, _ = standing(name, 2.0, equality_first=False)
        backends[name] = round(float(np.median(s)), 3)
    out = {}
    noise = {}
    for key, values in (("plant_alone_rtf", plant), ("standing_rtf", stand), ("reach_rtf", reach_runs),
                        ("walking_rtf", walk_runs), ("stairs_rtf", climb_runs)):
        m, n = median_and_noise(values)
        out[key] = round(m, 3)
        noise[key] = round(100 * n, 1)
    out["standing_to_plant_ratio"] = round(statistics.median(s / p for s, p in zip(stand, plant)), 3)
    out["qp_solve_p50_ms"] = round(float(np.percentile(solve, 50)), 3)
    out["qp_solve_p95_ms"] = round(float(np.percentile(solve, 95)), 3)
    out["qp_tick_p50_ms"] = round(float(np.percentile(tick, 50)), 3)
    out["qp_tick_p95_ms"] = round(float(np.percentile(tick, 95)), 3)
    out["qp_equality_only_share"] = round(float(np.mean(shares)), 3)
    out["controller_start_s"] = round(statistics.median(startup), 3)
    out["solver_p50_ms"] = backends
    out["noise_pct"] = noise
    out["control_period_s"] = 0.002
    print(f"standing {out['standing_rtf']}x (plant alone {out['plant_alone_rtf']}x), "
          f"reach {out['reach_rtf']}x, walking {out['walking_rtf']}x, climbing {out['stairs_rtf']}x, "
          f"QP solve p50 {out['qp_solve_p50_ms']} ms")
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
