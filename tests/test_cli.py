"""The drake-director command: help, errors, and the one-command demo."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
import urllib.request

import psutil
import pytest

from drake_director.cli import make_parser, main


@pytest.mark.parametrize("argv", [["--help"], ["sim", "--help"], ["planner", "--help"], ["demo", "--help"]])
def test_every_subcommand_has_help(argv, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: drake-director")
    if argv[0] != "--help":
        assert argv[0] in out


def test_subcommands_are_listed():
    parser = make_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert {"sim", "planner", "demo"} <= set(sub.choices)


def test_a_bad_scenario_exits_2_with_one_clear_line(tmp_path, capsys):
    bad = tmp_path / "bad.scenario.yaml"
    bad.write_text("name: bad\nrobot: package://drake_director_models/atlas/robot.yaml\n"
                   "directives: []\nbase: flying\n")
    assert main(["sim", "--scenario", str(bad), "--duration", "0.1", "--lcm-url", "memq://"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert str(bad) in err[0] and "field 'base'" in err[0] and "'floating', 'harnessed'" in err[0]


def test_sim_runs_for_a_duration_and_exits_0(capsys):
    assert main(["sim", "--scenario", "empty", "--base", "harnessed", "--duration", "0.2",
                 "--realtime-rate", "0", "--lcm-url", "memq://"]) == 0
    out = capsys.readouterr().out
    assert "scenario 'empty', atlas harnessed" in out
    assert "stopped at t = 0.200 s" in out


def read_until(proc, pattern: str, timeout: float) -> re.Match:
    deadline = time.monotonic() + timeout
    seen = []
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            break
        seen.append(line)
        if m := re.search(pattern, line):
            return m
    raise AssertionError(f"no line matching {pattern!r} in:\n{''.join(seen)}")


def test_demo_serves_meshcat_and_stops_all_its_processes(lcm_sandbox):
    proc = subprocess.Popen([sys.executable, "-m", "drake_director", "demo", "valve"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        url = read_until(proc, r"meshcat: (http://127\.0\.0\.1:\d+)", 120).group(1)
        with urllib.request.urlopen(url, timeout=10) as response:
            assert response.status == 200
            assert b"meshcat" in response.read().lower()
        children = psutil.Process(proc.pid).children(recursive=True)
        assert children, "the demo started no process"
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=60) == 0
        gone, alive = psutil.wait_procs(children, timeout=10)
        assert not alive
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_demo_refuses_an_unknown_scenario_before_starting_anything(capsys):
    assert main(["demo", "atlantis"]) == 2
    assert "no scenario named 'atlantis'" in capsys.readouterr().err
