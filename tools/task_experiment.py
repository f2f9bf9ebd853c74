"""The tasks' experiment: N randomized trials of a task's sequence.

    python tools/task_experiment.py TASK [TASK ...] [--trials 10] [--jobs 2] [--hands alternate]
    python tools/task_experiment.py --figure    (redraw docs/task_experiment.png from docs/*.json)

TASK is terrain, stairs, egress, valve, door, surprise_lever or surprise_plug (several may be
given). Trial k runs the
course's scenario of seed k (drake_director/experiments/courses.py) with the
task's sequence headless and the approving operator
(task_sequences/operators/TASK_approve.yaml; ``--operator nudge``: the one that
nudges a fit and resumes after a foot landed off its foothold), every trial in a process of
its own, ``--jobs`` at a time. Success is measured from the sim's ground
truth (experiments/course_truth.course_outcome): terrain, the pelvis past the
field's far edge and both feet on the ground beyond it; stairs, both feet on
the landing; egress, both feet on the ground clear of the vehicle; valve,
the wheel turned by the operator file's turn_angle (360) within 5 degrees,
even seeds with the left hand, odd with the right; door, the door open past
70 degrees and the pelvis 1 m past its threshold; lever, pulled past 45
degrees; plug, seated in the second socket; in every case standing,
and nothing but the feet (and for the valve the hands) touching the world
all run long. ``--hands alternate`` runs the one-handed tasks with the
right hand on odd seeds and the left on even ones (the operator file's
hand otherwise).
Prints per task the success rate, the median robot time and operator
actions and why each failure failed; writes docs/TASK_experiment.json (the valve's: valve_task_experiment.json) and a
figure of every task's latest run (docs/task_experiment.png); prints one JSON object as its last line
(TASK_success_rate, TASK_sim_time_s, TASK_operator_actions).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def trial_hand(hands: str, seed: int) -> str:
    """The hand a trial uses: the operator file's (""), or with "alternate"
    the right on odd seeds and the left on even ones (as the valve
    experiment's trials)."""
    if hands == "alternate":
        return "left" if seed % 2 == 0 else "right"
    return ""


def _one(task: str, seed: int, operator: str, hands: str) -> None:
    from drake_director.app.operator_script import load_operator_script
    from drake_director.experiments.course_experiment import operator_file, run_task_trial

    script = load_operator_script(operator_file(task, operator))
    if hand := trial_hand(hands, seed):
        script = dataclasses.replace(script, params={**script.params, "hand": hand})
    result = asdict(run_task_trial(task, seed, script=script))
    print(json.dumps({**result, "hand": script.params.get("hand", "")}))


def _spawn(task: str, seed: int, timeout: float, operator: str, hands: str) -> dict:
    from drake_director.experiments.trial_runs import run_trial_process

    failed = {"task": task, "seed": seed, "success": False, "sim_time": None, "operator_actions": None,
              "operator_time": None, "events": []}
    result = run_trial_process([sys.executable, __file__, "--one", task, str(seed), "--operator", operator,
                                "--hands", hands], timeout, failed)
    result.setdefault("reasons", [result.get("message", "")])
    return result


def _experiment_file(out: Path, task: str) -> Path:
    # The valve's own experiment (tools/valve_experiment.py) has valve_experiment.json.
    return out / (f"{task}_task_experiment.json" if task == "valve" else f"{task}_experiment.json")


def _figure(out: Path, trials: int) -> Path:
    """docs/task_experiment.png: every task's latest run (the JSON files in ``out``)."""
    from drake_director.experiments.course_experiment import TASKS
    from drake_director.ui.timing_plot import plot_feature_sets

    rows = []
    for task in TASKS:
        if not _experiment_file(out, task).exists():
            continue
        mine = json.loads(_experiment_file(out, task).read_text())["trials"]
        done = [r for r in mine if r["sim_time"] is not None]
        rows.append({"feature_set": task, "label": task, "robot_times": [r["sim_time"] for r in done],
                     "operator_times": [r["operator_time"] for r in done],
                     "successes": [bool(r["success"]) for r in done]})
    return plot_feature_sets(rows, out / "task_experiment.png",
                             f"tasks, {trials} randomized trials each (simulated robot, modelled operator)")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    from drake_director.experiments.course_experiment import TASKS

    parser.add_argument("tasks", nargs="*", choices=TASKS, metavar="TASK", help=", ".join(TASKS))
    parser.add_argument("--trials", type=int, default=10, help="trials per task (seeds 1..N)")
    parser.add_argument("--jobs", type=int, default=2, help="trials run at once (one process each)")
    parser.add_argument("--timeout", type=float, default=900.0, help="wall seconds a trial may take")
    parser.add_argument("--out", default=str(ROOT / "docs"), help="where the figure and per-trial JSON go")
    parser.add_argument("--operator", choices=("approve", "nudge"), default="approve",
                        help="the operator file: task_sequences/operators/TASK_OPERATOR.yaml (approve: approvals "
                        "only; nudge: one nudge, and a resume after a foot landed off its foothold)")
    parser.add_argument("--hands", choices=("operator", "alternate"), default="operator",
                        help="operator: the operator file's hand; alternate: the right hand on odd trials, the "
                        "left on even ones")
    parser.add_argument("--figure", action="store_true",
                        help="only redraw the figure from the JSON files in --out (no trials)")
    parser.add_argument("--one", nargs=2, metavar=("TASK", "SEED"), help=argparse.SUPPRESS)
    if "--one" in sys.argv:
        i = sys.argv.index("--one")
        operator = sys.argv[sys.argv.index("--operator") + 1] if "--operator" in sys.argv else "approve"
        hands = sys.argv[sys.argv.index("--hands") + 1] if "--hands" in sys.argv else "operator"
        _one(sys.argv[i + 1], int(sys.argv[i + 2]), operator, hands)
        return 0
    args = parser.parse_args()
    if args.figure:
        print(f"figure: {_figure(Path(args.out), args.trials)}")
        return 0
    if not args.tasks:
        parser.error(f"name a TASK ({', '.join(TASKS)}), or give --figure")
    if args.trials < 1:
        parser.error("--trials must be >= 1")
    started = time.monotonic()
    jobs = [(task, seed) for task in args.tasks for seed in range(1, args.trials + 1)]
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        results = list(pool.map(lambda job: _spawn(job[0], job[1], args.timeout, args.operator, args.hands), jobs))
    from drake_director.experiments.trial_runs import median as _median

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    summary = {}
    print(f"task experiment: {args.trials} randomized trials per task, operator '{args.operator}', hands "
          f"'{args.hands}'; "
          f"{time.monotonic() - started:.0f} s wall")
    print(f"{'task':<9}{'success':>9}{'robot s':>9}{'actions':>9}")
    for task in args.tasks:
        mine = [r for r in results if r["task"] == task]
        done = [r for r in mine if r["sim_time"] is not None]
        rate = sum(bool(r["success"]) for r in mine) / len(mine)
        robot = _median([r["sim_time"] for r in done])
        actions = _median([r["operator_actions"] for r in done])
        print(f"{task:<9}{rate:>9.0%}{robot or 0:>9.1f}{actions or 0:>9.0f}")
        for r in mine:
            if not r["success"]:
                print(f"      trial {r['seed']} failed ({r['state']}): {'; '.join(r['reasons'])[:300]}")
        summary[f"{task}_success_rate"] = rate
        summary[f"{task}_sim_time_s"] = robot
        summary[f"{task}_operator_actions"] = actions
        _experiment_file(out, task).write_text(json.dumps({"trials": mine, "hands": args.hands, "summary": {
            k: v for k, v in summary.items() if k.startswith(task)}}, indent=1))
    print(f"figure: {_figure(out, args.trials)}")
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
