"""The task-event record of a run, and the per-task timing report made
from it (the paper's Fig. 7: for each task, the time the robot and the
autonomy worked and the time spent waiting for the operator).

A record is JSON: the queue's name and, per task run, its path, start and
end (seconds, the queue's clock), outcome, message and prompts (asked,
answered, by whom). Waiting for the operator is the time a task's prompts
stood open; the rest of the task's time is the robot's.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

from drake_director.core.task_queue import PromptRecord, TaskQueue, TaskRecord

FORMAT = "drake-director task record 1"
CHANNEL = "DRAKE_DIRECTOR_TASK_RECORD"
"""A run's LCM log carries its record on this channel (JSON text, the last one counts)."""


class RecordError(ValueError):
    """A record file that cannot be read; the message says what is wrong."""


def record_data(queue: TaskQueue) -> dict:
    return {"format": FORMAT, "queue": queue.name, "records": [asdict(r) for r in queue.records]}


def write_record(queue: TaskQueue, path: str | Path) -> Path:
    path = Path(path)
    path.write_text(json.dumps(record_data(queue), indent=1))
    return path


def _record_text(path: Path) -> str:
    """The record's JSON: the file itself, or the last record in an LCM log."""
    head = path.read_bytes()[:4]
    if head != b"\xed\xa1\xda\x01":  # not lcm-logger's sync word: a JSON file
        return path.read_text()
    from drake_director.core.run_log import read_log
    found = [data for _, channel, data in read_log(path) if channel == CHANNEL]
    if not found:
        raise RecordError(f"{path}: an LCM log with no task record on {CHANNEL} (was it written by "
                          "`drake-director run`?)")
    return found[-1].decode()


def read_record(path: str | Path) -> tuple[str, list[TaskRecord]]:
    """The queue name and the task runs of a record file, or of a run's LCM log."""
    try:
        data = json.loads(_record_text(Path(path)))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise RecordError(f"{path}: not a task record ({e})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise RecordError(f"{path}: not a task record (expected format '{FORMAT}')")
    try:
        records = [TaskRecord(**{**r, "prompts": [PromptRecord(**{**p, "choices": tuple(p["choices"])})
                                                  for p in r["prompts"]]}) for r in data["records"]]
    except (KeyError, TypeError) as e:
        raise RecordError(f"{path}: a task run is malformed ({e})") from None
    return str(data.get("queue", "")), records


@dataclass(frozen=True)
class TaskTiming:
    path: str
    outcome: str
    start: float
    """Seconds since the run's first task started."""
    total: float
    operator: float
    """Seconds its prompts waited for an answer."""

    @property
    def robot(self) -> float:
        return max(0.0, self.total - self.operator)


def task_timing(records: list[TaskRecord]) -> list[TaskTiming]:
    """Per task run, in order (runs still going count up to their last event)."""
    if not records:
        return []
    t0 = min(r.started for r in records)
    latest = max([r.ended or r.started for r in records] +
                 [p.resolved_at or p.asked_at for r in records for p in r.prompts])
    out = []
    for r in records:
        end = r.ended if r.ended is not None else latest
        waiting = sum(((p.resolved_at if p.resolved_at is not None else end) - p.asked_at) for p in r.prompts)
        out.append(TaskTiming(r.path, r.outcome, r.started - t0, end - r.started, min(waiting, end - r.started)))
    return out


def format_report(name: str, timings: list[TaskTiming]) -> str:
    """The table: task, outcome, robot time, operator time, and the totals."""
    width = max([len(t.path) for t in timings] + [4])
    lines = [f"task record of '{name}': {len(timings)} task runs",
             f"{'task':<{width}}  {'outcome':<11} {'start s':>8} {'robot s':>8} {'operator s':>10}"]
    for t in timings:
        lines.append(f"{t.path:<{width}}  {t.outcome:<11} {t.start:8.2f} {t.robot:8.2f} {t.operator:10.2f}")
    robot, operator = sum(t.robot for t in timings), sum(t.operator for t in timings)
    lines.append(f"{'total':<{width}}  {'':<11} {'':>8} {robot:8.2f} {operator:10.2f}")
    share = operator / (robot + operator) if robot + operator > 0 else 0.0
    lines.append(f"waiting for the operator: {share:.0%} of the task time")
    return "\n".join(lines)


__all__ = ["RecordError", "TaskTiming", "format_report", "read_record", "record_data", "task_timing",
           "write_record"]
