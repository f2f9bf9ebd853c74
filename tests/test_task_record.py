"""A run's task-event record: written by the core, read back, and reported
per task (robot time versus waiting for the operator) with its plot."""

from __future__ import annotations

import json
import time

import pytest

from drake_director.app.cli import main
from drake_director.tasks import Delay, UserPrompt
from drake_director.core.clock import PolledClock
from drake_director.core.task_loop import TaskLoop
from drake_director.core.task_queue import TaskQueue
from drake_director.core.task_record import read_record, task_timing, write_record


class Clock(PolledClock):
    """The queue's clock, moved by the test: timings are exact."""

    def __init__(self):
        super().__init__(lambda: self.time)
        self.time = 1000.0


def test_a_run_is_recorded_and_reported(tmp_path, capsys):
    clock = Clock()
    loop = TaskLoop()
    try:
        queue = TaskQueue("valve", [UserPrompt(name="approve fit", message="Fit ok?"), Delay(name="walk", seconds=0.0)],
                          loop, clock=clock)
        queue.start()
        deadline = time.monotonic() + 5
        while queue.prompt is None:
            assert time.monotonic() < deadline
            time.sleep(0.005)
        clock.time += 7.5  # the operator thinks for 7.5 s
        queue.answer("accept", by="operator", prompt_id=queue.prompt.id)
        while queue.state != "finished":
            assert time.monotonic() < deadline
            time.sleep(0.005)
    finally:
        loop.close()
    path = write_record(queue, tmp_path / "run.json")
    name, records = read_record(path)
    assert name == "valve" and [r.path for r in records] == ["approve fit", "walk"]
    first, second = task_timing(records)
    assert first.operator == pytest.approx(7.5) and first.robot == pytest.approx(0.0)
    assert second.outcome == "succeeded" and second.start == pytest.approx(7.5)
    assert records[0].prompts[0].resolved_by == "operator"
    assert main(["report", str(path)]) == 0
    out = capsys.readouterr().out
    assert "approve fit" in out and "7.50" in out and "waiting for the operator: 100% of the task time" in out
    plot = tmp_path / "run.png"
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and plot.stat().st_size > 2000


@pytest.mark.parametrize("content, error", [
    ("not json", "not a task record"),
    (json.dumps({"format": "something else"}), "expected format"),
    (json.dumps({"format": "drake-director task record 1", "records": [{"path": "x"}]}), "malformed"),
])
def test_a_bad_record_is_refused_in_one_line(tmp_path, capsys, content, error):
    bad = tmp_path / "bad.json"
    bad.write_text(content)
    assert main(["report", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and error in err[0]


def test_the_run_log_holds_every_message_in_lcm_loggers_format(tmp_path):
    from drake_director.core.run_log import RunLog, read_log
    from drake_director.comms.lcm_handle import handle_pending, make_lcm
    from drake_director.comms.lcmtypes import robot_stop_t

    handle = make_lcm("memq://")
    log = RunLog(handle, tmp_path / "run.lcmlog")
    for k in range(5):
        msg = robot_stop_t()
        msg.utime, msg.reason = k, f"stop {k}"
        handle.publish("STOP_COMMAND" if k % 2 else "OTHER", msg.encode())
    handle_pending(handle)
    path = log.close()
    events = read_log(path)
    assert [c for _, c, _ in events] == ["OTHER", "STOP_COMMAND", "OTHER", "STOP_COMMAND", "OTHER"]
    assert [robot_stop_t.decode(d).reason for _, _, d in events] == [f"stop {k}" for k in range(5)]
    assert all(a <= b for (a, _, _), (b, _, _) in zip(events, events[1:])) and log.count == 5


def test_the_record_is_rewritten_after_every_task_event(tmp_path):
    from drake_director.core.task_record import RecordWriter, load_record

    clock = Clock()
    loop = TaskLoop()
    path = tmp_path / "record.json"
    try:
        queue = TaskQueue("valve", [UserPrompt(name="approve fit", message="Fit ok?"), Delay(name="walk", seconds=0.0)],
                          loop, clock=clock)
        writer = RecordWriter(queue, path)
        seen = []
        queue.connect(lambda event: seen.append(load_record(path)))  # after the writer's: what a reader finds
        queue.start()
        deadline = time.monotonic() + 5
        while queue.prompt is None:
            assert time.monotonic() < deadline
            time.sleep(0.005)
        # Cut here, the file is a valid record of a run not finished: the fit is running, its prompt open.
        partial = load_record(path)
        assert not partial.complete and not partial.finished and partial.state == "running"
        assert partial.running == ["approve fit"] and partial.records[0].prompts[0].answer is None
        clock.time += 2.0
        queue.answer("accept", by="operator", prompt_id=queue.prompt.id)
        assert queue.wait(5) == "finished"
        done = writer.close(note="")
    finally:
        loop.close()
    assert all(isinstance(r.records, list) for r in seen) and len(seen) >= 6  # every event left a readable file
    final = load_record(done)
    assert final.complete and final.finished and [r.outcome for r in final.records] == ["succeeded", "succeeded"]
    assert final.records[0].prompts[0].resolved_by == "operator" and writer.error is None
    assert [p.name for p in tmp_path.iterdir()] == ["record.json"]  # no temporary file left behind


def test_a_record_that_cannot_be_written_never_stops_the_queue(tmp_path):
    from drake_director.core.task_record import RecordWriter

    loop = TaskLoop()
    try:
        queue = TaskQueue("q", [Delay(name="walk", seconds=0.0)], loop)
        writer = RecordWriter(queue, tmp_path / "gone" / "record.json")  # its directory does not exist
        queue.start()
        assert queue.wait(5) == "finished"
        writer.close()
    finally:
        loop.close()
    assert isinstance(writer.error, FileNotFoundError) and writer.writes == 0
