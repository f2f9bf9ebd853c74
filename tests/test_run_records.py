"""A run's record and log lose nothing: each run gets a directory of its
own, Ctrl-C leaves a valid partial record, and the LCM log's writer
reports a full disk or a slow one instead of dying or blocking the pump."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

from drake_director.app.cli import main
from drake_director.app.headless_run import RunDirError, check_out_dir, new_run_dir
from drake_director.comms.lcm_handle import handle_pending, make_lcm
from drake_director.core.run_log import RunLog, read_log
from drake_director.core.task_record import RecordError, load_record


def wait_for(condition, timeout: float, what: str):
    deadline = time.monotonic() + timeout
    while not (value := condition()):
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.05)
    return value


# -- a directory per run -------------------------------------------------------------
def test_each_run_gets_a_new_directory_and_latest_points_at_the_newest(tmp_path):
    root = tmp_path / "runs"
    first = new_run_dir(root)
    (first / "record.json").write_text("the first run's")
    second = new_run_dir(root)  # the same second: the number tells them apart
    assert first != second and first.parent == second.parent == root
    assert (first / "record.json").read_text() == "the first run's" and not any(second.iterdir())
    assert (root / "latest").is_symlink() and (root / "latest").resolve() == second.resolve()
    assert sorted(p.name for p in root.iterdir()) == sorted(["latest", first.name, second.name])


def test_an_old_runs_latest_directory_is_kept_as_a_numbered_run(tmp_path):
    root = tmp_path / "runs"
    (root / "latest").mkdir(parents=True)
    (root / "latest" / "record.json").write_text("an older drake-director's run")
    new = new_run_dir(root)
    kept = [p for p in root.iterdir() if p.name not in ("latest", new.name)]
    assert len(kept) == 1 and (kept[0] / "record.json").read_text() == "an older drake-director's run"
    assert (root / "latest").resolve() == new.resolve()


def test_out_naming_an_earlier_run_is_refused_without_force(tmp_path, capsys):
    operator = tmp_path / "op.yaml"
    operator.write_text("name: tester\nparams: {auto_fit: true}\n")
    earlier = tmp_path / "earlier"
    earlier.mkdir()
    (earlier / "record.json").write_text("keep me")
    assert main(["run", "valve", "--operator", str(operator), "--out", str(earlier)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(earlier) in err[0] and "--force" in err[0]
    assert (earlier / "record.json").read_text() == "keep me"
    assert check_out_dir(earlier, force=True) == earlier
    assert check_out_dir(tmp_path / "new") == tmp_path / "new"  # new or empty is fine
    with pytest.raises(RunDirError, match="is a file"):
        check_out_dir(operator, force=True)


# -- Ctrl-C during `drake-director run` ------------------------------------------------------
def test_ctrl_c_during_a_run_leaves_a_valid_partial_record_and_keeps_the_earlier_run(tmp_path):
    operator = tmp_path / "op.yaml"
    operator.write_text("name: tester\nparams: {auto_fit: true}\n")
    earlier = tmp_path / "runs" / "latest"  # an earlier run, in the layout before a directory per run
    earlier.mkdir(parents=True)
    (earlier / "record.json").write_text("the earlier run's record")
    proc = subprocess.Popen([sys.executable, "-m", "drake_director.app.cli", "run", "valve", "--operator",
                             str(operator), "--sim-limit", "120"], cwd=tmp_path, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        record = tmp_path / "runs" / "latest" / "record.json"

        def first_task_event():
            assert proc.poll() is None, proc.communicate()
            if not record.exists() or not (tmp_path / "runs" / "latest").is_symlink():
                return None
            try:
                return load_record(record).records  # written whole each time: always a valid record
            except RecordError as error:
                pytest.fail(f"a half-written record: {error}")

        wait_for(first_task_event, 180, "the first task event in the record")
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, (out, err)
    assert "Traceback" not in err and "interrupted" in out, (out, err)
    run = load_record(record)
    assert run.complete and not run.finished and run.note.startswith("interrupted by the operator"), run
    assert run.state == "paused" and run.records and run.records[-1].outcome == "interrupted"
    assert run.records[-1].message.startswith("interrupted by the operator")
    assert load_record(record.parent / "run.lcmlog").records == run.records  # the log carries the same record
    # The earlier run is still there, under a number of its own; latest is this run.
    kept = [p for p in (tmp_path / "runs").iterdir() if p.name != "latest" and p.resolve() != record.parent.resolve()]
    assert [(p / "record.json").read_text() for p in kept] == ["the earlier run's record"]


# -- the LCM log's writer -----------------------------------------------------------------
def test_a_full_disk_is_reported_and_the_writer_goes_on_counting(tmp_path):
    handle = make_lcm("memq://")
    log = RunLog(handle, "/dev/full")  # every write fails: no space left on device
    handle.publish("CAMERA", b"x" * 100_000)
    handle.publish("STATE", b"y" * 100)
    handle_pending(handle)
    log.close()
    assert isinstance(log.error, OSError) and log.error.errno == errno.ENOSPC
    assert log.count == 0 and log.dropped == 2
    assert "writing failed" in log.problem and "No space left" in log.problem and "2 messages dropped" in log.problem


def test_a_disk_that_does_not_keep_up_drops_and_counts_instead_of_blocking(tmp_path):
    """A pipe nobody reads yet is a disk that has stopped: the writer blocks on it."""
    fifo = tmp_path / "slow.lcmlog"
    os.mkfifo(fifo)
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
    handle = make_lcm("memq://")
    log = RunLog(handle, fifo, max_queued=5)
    sent = 50
    for k in range(sent):
        handle.publish(f"BIG{k}", b"x" * 100_000)  # each more than the pipe holds
    pump = threading.Thread(target=handle_pending, args=(handle,))
    pump.start()
    pump.join(30)
    assert not pump.is_alive(), "the log blocked the LCM pump"
    assert log.dropped >= sent - 6 and log.problem is not None and f"{log.dropped} messages dropped" in log.problem
    # The disk comes back: what was queued is written, nothing more, nothing less.
    os.set_blocking(reader, True)
    copy = tmp_path / "copy.lcmlog"
    drained = threading.Thread(target=lambda: copy.write_bytes(b"".join(iter(lambda: os.read(reader, 1 << 16), b""))))
    drained.start()
    log.close()
    drained.join(30)
    os.close(reader)
    events = read_log(copy)
    assert len(events) == log.count == sent - log.dropped and log.error is None
    kept = [int(c.removeprefix("BIG")) for _, c, _ in events]  # those that found room, in the order sent
    assert kept == sorted(set(kept)) and kept[:5] == [0, 1, 2, 3, 4]
