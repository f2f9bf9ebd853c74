"""The paper's valve experiment in simulation: four feature sets x N trials.

    python tools/valve_experiment.py [--trials 10] [--feature-sets 1,2,3,4] [--angle 360] [--jobs 2]

Each trial is a randomized valve scenario (drake_director/experiments/valve_scenarios.py:
valve height, wall distance and yaw, LIDAR noise; trial k uses seed k, the
hand alternates with the seed) run headless with the operator model of its
feature set (drake_director/experiments/valve_experiment.py). Every trial runs in a
process of its own, ``--jobs`` at a time. Prints the table, writes the
figure (docs/valve_experiment.png) and the per-trial results
(docs/valve_experiment.json), and prints one JSON object as its last line.

Robot time is simulated (walking, fitting, planning, motion: the sim time
of the run, in which the operator's answers come at once); operator time is
the operator model's stated seconds per action, added (the robot would
stand balancing meanwhile). Task time is their sum. Medians over trials.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def _one(feature_set: int, seed: int, angle: float) -> None:
    from drake_director.experiments.valve_experiment import run_trial

    result = run_trial(feature_set, seed, angle=angle)
    print(json.dumps({**asdict(result), "success": result.success}))


def _spawn(feature_set: int, seed: int, angle: float, timeout: float) -> dict:
    from drake_director.experiments.trial_runs import run_trial_process

    failed = {"feature_set": feature_set, "seed": seed, "success": False, "sim_time": None, "operator_time": None,
              "actions": None, "turned_deg": None}
    return run_trial_process([sys.executable, __file__, "--one", str(feature_set), str(seed), "--angle", str(angle)],
                             timeout, failed)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--trials", type=int, default=10, help="trials per feature set (seeds 1..N)")
    parser.add_argument("--feature-sets", default="1,2,3,4", help="comma-separated, of 1 2 3 4")
    parser.add_argument("--angle", type=float, default=360.0, help="requested turn [deg] (360: the DRC's)")
    parser.add_argument("--jobs", type=int, default=2, help="trials run at once (one process each)")
    parser.add_argument("--timeout", type=float, default=900.0, help="wall seconds a trial may take")
    parser.add_argument("--out", default=str(ROOT / "docs"), help="where the figure and per-trial JSON go")
    parser.add_argument("--summarize", metavar="JSON", help="no runs: the table, figure and JSON from a "
                        "previous run's per-trial file (e.g. docs/valve_experiment.json)")
    parser.add_argument("--one", nargs=2, type=int, metavar=("SET", "SEED"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        _one(args.one[0], args.one[1], args.angle)
        return 0
    from drake_director.app.operator_script import OPERATOR_COSTS
    from drake_director.experiments.valve_experiment import FEATURE_SETS, PLACEMENT, SUCCESS_TOLERANCE_DEG

    from drake_director.experiments.trial_runs import median as _median

    sets = [int(s) for s in args.feature_sets.split(",") if s.strip()]
    bad = [s for s in sets if s not in FEATURE_SETS]
    if bad or args.trials < 1:
        parser.error(f"feature sets are 1..4 (got {bad}) and --trials must be >= 1")
    started = time.monotonic()
    if args.summarize:
        results = [r for r in json.loads(Path(args.summarize).read_text())["trials"] if r["feature_set"] in sets]
        args.trials = len({r["seed"] for r in results})
    else:
        jobs = [(fs, seed) for seed in range(1, args.trials + 1) for fs in sets]
        with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            results = list(pool.map(lambda job: _spawn(job[0], job[1], args.angle, args.timeout), jobs))
    rows, summary = [], {}
    source = f"summarized from {args.summarize}" if args.summarize else f"{time.monotonic() - started:.0f} s wall"
    print(f"valve experiment: {args.trials} trials per feature set, turn {args.angle:+.0f} deg, success within "
          f"{SUCCESS_TOLERANCE_DEG:g} deg; {source}")
    print("robot time is simulated (sim time, answers at once); operator time is modelled and added (seconds per action: "
          + ", ".join(f"{k} {v:g}" for k, v in OPERATOR_COSTS.items()) + "; placed by eye off by "
          + ", ".join(f"{k} {e.position * 100:g} cm/{e.angle_deg:g} deg" for k, e in PLACEMENT.items()) + ")")
    print(f"{'set':<4}{'success':>9}{'robot s':>9}{'operator s':>12}{'task s':>8}{'actions':>9}  feature set")
    for fs in sets:
        mine = [r for r in results if r["feature_set"] == fs]
        done = [r for r in mine if r["sim_time"] is not None]
        rate = sum(r["success"] for r in mine) / len(mine)
        robot = _median([r["sim_time"] for r in done])
        operator = _median([r["operator_time"] for r in done])
        total = _median([r["sim_time"] + r["operator_time"] for r in done])
        actions = _median([r["actions"] for r in done])
        print(f"{fs:<4}{rate:>9.0%}{robot or 0:>9.1f}{operator or 0:>12.1f}{total or 0:>8.1f}{actions or 0:>9.0f}  "
              f"{FEATURE_SETS[fs]}")
        for r in mine:
            if not r["success"]:
                turned = f"{r['turned_deg']:+.1f} deg" if r.get("turned_deg") is not None else "no turn"
                why = r["message"][:150] or "finished, but off by more than the tolerance"
                print(f"      trial {r['seed']} ({r.get('hand', '?')} hand) failed ({r['state']}, {turned}): {why}")
        summary[f"fs{fs}_success_rate"] = rate
        summary[f"fs{fs}_sim_time_s"] = robot
        summary[f"fs{fs}_operator_time_s"] = operator
        summary[f"fs{fs}_task_time_s"] = total
        summary[f"fs{fs}_operator_actions"] = actions
        rows.append({"feature_set": fs, "label": FEATURE_SETS[fs].split(" (")[0],
                     "robot_times": [r["sim_time"] for r in done], "operator_times": [r["operator_time"] for r in done],
                     "successes": [bool(r["success"]) for r in done]})
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "valve_experiment.json").write_text(json.dumps({"trials": results, "summary": summary}, indent=1))
    from drake_director.ui.timing_plot import plot_feature_sets
    plot = plot_feature_sets(rows, out / "valve_experiment.png",
                             f"valve task, {args.angle:.0f}-degree turn, {args.trials} randomized trials per "
                             "feature set (simulated robot, modelled operator)")
    print(f"figure: {plot}\ntrials: {out / 'valve_experiment.json'}")
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
