"""Experiments' trials, each in a process of its own: run one, read the JSON
line it prints, and take medians over what came back (the valve and the
task experiments, tools/valve_experiment.py and tools/task_experiment.py)."""

from __future__ import annotations

import json
import subprocess
import time
from collections.abc import Iterable, Sequence


def run_trial_process(cmd: Sequence[str], timeout: float, failed: dict) -> dict:
    """The last JSON line ``cmd`` prints, or ``failed`` with state "timeout"
    or "crashed", a message and the wall time when it printed none."""
    started = time.monotonic()
    try:
        out = subprocess.run(list(cmd), capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {**failed, "state": "timeout", "message": f"no result within {timeout:.0f} s wall",
                "wall_time": time.monotonic() - started}
    lines = [line for line in out.stdout.splitlines() if line.startswith("{")]
    if out.returncode != 0 or not lines:
        tail = " | ".join((out.stderr or out.stdout).strip().splitlines()[-3:])
        return {**failed, "state": "crashed", "message": tail, "wall_time": time.monotonic() - started}
    return json.loads(lines[-1])


def median(values: Iterable[float | None]) -> float | None:
    """The median of the values that are not None (None when none is)."""
    values = sorted(v for v in values if v is not None)
    if not values:
        return None
    mid = len(values) // 2
    return values[mid] if len(values) % 2 else 0.5 * (values[mid - 1] + values[mid])


__all__ = ["median", "run_trial_process"]
