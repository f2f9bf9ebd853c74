"""The task-event record of a run, and the per-task timing report made
from it (the paper's Fig. 7: for each task, the time the robot and the
autonomy worked and the time spent waiting for the operator).

A record is JSON: the queue's name and state, whether the run's last
write was its end (``complete``; a note says how it ended) and, per task
run, its path, start and end (seconds, the queue's clock), outcome,
message and prompts (asked, answered, by whom). Waiting for the operator
is the time a task's prompts stood open; the rest of the task's time is
the robot's.

``RecordWriter`` rewrites the file after every task event (a new file in
the same directory, then ``os.replace``), so a run that is killed or
crashes leaves a valid record up to its last event, not a missing or
half-written one.
"""

from __future__ import annotations

import json
import logging
import os
import threading
from dataclasses import asdict, dataclass
from pathlib import Path

from drake_director.core.task_queue import PromptRecord, QueueEvent, TaskQueue, TaskRecord

FORMAT = "drake-director task record 1"
CHANNEL = "DRAKE_DIRECTOR_TASK_RECORD"
"""A run's LCM log carries its record on this channel (JSON text, the last one counts)."""

_log = logging.getLogger(__name__)


class RecordError(ValueError):
    """A record file that cannot be read; the message says what is wrong."""


def record_data(queue: TaskQueue, *, complete: bool = True, note: str = "") -> dict:
    """``complete``: this is the run's last write (False: written mid-run,
    after a task event); ``note``: how the run ended, for the reader."""
    return {"format": FORMAT, "queue": queue.name, "state": queue.state, "complete": complete, "note": note,
            "records": [asdict(r) for r in list(queue.records)]}


def write_json_atomic(data: dict, path: str | Path) -> Path:
    """Writes ``path`` whole or not at all: a reader (or a run killed
    mid-write) never sees a half-written file."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{threading.get_ident()}.tmp")
    try:
        tmp.write_text(json.dumps(data, indent=1))
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def write_record(queue: TaskQueue, path: str | Path, *, complete: bool = True, note: str = "") -> Path:
    return write_json_atomic(record_data(queue, complete=complete, note=note), path)


class RecordWriter:
    """Keeps ``path`` the record of ``queue`` as it runs: rewritten after
    every task event (on the queue's loop) and once more by ``close()``,
    the run's end. A failed write (disk full) never stops the queue: it is
    logged once, kept in ``error`` and the next event tries again."""

    EVENTS = frozenset({"state", "task_started", "task_ended", "prompt", "prompt_resolved"})

    def __init__(self, queue: TaskQueue, path: str | Path):
        self.queue = queue
        self.path = Path(path)
        self.error: OSError | None = None
        self.writes = 0
        self._lock = threading.Lock()
        self._closed = False
        self.write(complete=False)
        self._disconnect = queue.connect(self._on_event)

    def _on_event(self, event: QueueEvent) -> None:
        if event.kind in self.EVENTS:
            self.write(complete=False)

    def write(self, *, complete: bool, note: str = "", data: dict | None = None) -> bool:
        """One write of the whole record (``data``: this record, as
        record_data made it); False (and ``error`` set) when it failed."""
        with self._lock:
            if self._closed:
                return False
            try:
                write_json_atomic(data or record_data(self.queue, complete=complete, note=note), self.path)
            except OSError as error:
                if self.error is None:
                    _log.error("cannot write the task record %s: %s (the run goes on; the record on disk "
                               "stops at its last good write)", self.path, error)
                self.error = error
                return False
            self.writes += 1
            return True

    def close(self, note: str = "", data: dict | None = None) -> Path:
        """The run's last write (``complete``), with ``note`` on how it ended
        (or ``data``, the record the caller also sent elsewhere)."""
        self._disconnect()
        self.write(complete=True, note=note, data=data)
        with self._lock:
            self._closed = True
        return self.path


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


@dataclass(frozen=True)
class RunRecord:
    """A record file read back."""

    queue: str
    records: list[TaskRecord]
    state: str = ""
    """The queue's state at the last write (finished: every task done)."""
    complete: bool = True
    """False: the last write was mid-run (the process was killed or crashed after it)."""
    note: str = ""
    """How the run ended, when its runner said (e.g. interrupted)."""

    @property
    def running(self) -> list[str]:
        """The tasks that were running at the last write."""
        return [r.path for r in self.records if r.outcome == "running"]

    @property
    def finished(self) -> bool:
        return self.complete and self.state == "finished"


def load_record(path: str | Path) -> RunRecord:
    """A record file, or the last record in a run's LCM log."""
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
    return RunRecord(str(data.get("queue", "")), records, str(data.get("state", "")),
                     bool(data.get("complete", True)), str(data.get("note", "")))


def read_record(path: str | Path) -> tuple[str, list[TaskRecord]]:
    """The queue name and the task runs of a record file, or of a run's LCM log."""
    record = load_record(path)
    return record.queue, record.records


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


__all__ = ["RecordError", "RecordWriter", "RunRecord", "TaskTiming", "format_report", "load_record", "read_record",
           "record_data", "task_timing", "write_json_atomic", "write_record"]
