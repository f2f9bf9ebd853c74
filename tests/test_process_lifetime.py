"""Processes end together, and only when they should (issue 20): the demo
outlives its UI and takes everything with it when it is killed; a UI
started again while the robot walks catches up; helpers die with their
parent (all in the LCM sandbox)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import threading
import time

import psutil
import pytest

from conftest import ROOT
from drake_director.comms.lcm_handle import make_lcm
from drake_director.comms.lcmtypes import affordance_set_t, plan_status_t
from drake_director.config.robot_config import load_robot_config
from drake_director.core.app import App
from lcm_helpers import Collector

ROBOT = ROOT / "models" / "atlas" / "robot.yaml"


class Output:
    """A process's output lines, read by a thread (so that waits have deadlines)."""

    def __init__(self, proc: subprocess.Popen):
        self.lines: list[str] = []
        threading.Thread(target=lambda: self.lines.extend(proc.stdout), daemon=True).start()

    def wait_for(self, pattern: str, timeout: float, start: int = 0) -> re.Match:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for line in self.lines[start:]:
                if m := re.search(pattern, line):
                    return m
            time.sleep(0.1)
        raise AssertionError(f"no line matching {pattern!r} in:\n{''.join(self.lines[-40:])}")


def start(*args: str) -> tuple[subprocess.Popen, Output]:
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-m", "drake_director", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, env=env)
    return proc, Output(proc)


def tree(pid: int) -> list[psutil.Process]:
    root = psutil.Process(pid)
    return [root, *root.children(recursive=True)]


def named(processes: list[psutil.Process], word: str) -> psutil.Process:
    return next(p for p in processes if word in p.cmdline())


def assert_all_end(processes: list[psutil.Process], timeout: float) -> None:
    _, alive = psutil.wait_procs(processes, timeout=timeout)
    assert not alive, [p.cmdline()[:6] for p in alive]


def strays() -> list[list[str]]:
    """drake-director processes left in this sandbox that no live process of
    the test's owns: what a killed demo orphaned (the suite's own helpers,
    children of the test's process, are not the demo's)."""
    here = os.stat("/proc/self/ns/net").st_ino
    found = []
    for p in psutil.process_iter():
        try:
            if (os.stat(f"/proc/{p.pid}/ns/net").st_ino == here and "drake_director" in " ".join(p.cmdline())
                    and os.getpid() not in (a.pid for a in p.parents())):
                found.append(p.cmdline()[:6])
        except (OSError, psutil.Error):
            pass
    return found


def wait_until(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, what
        time.sleep(0.05)


def end(*procs: subprocess.Popen) -> None:
    for proc in procs:
        if proc.poll() is None:
            proc.terminate()
    for proc in procs:
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def test_the_demo_outlives_its_ui_and_everything_ends_when_the_demo_is_killed(lcm_sandbox):
    demo, out = start("demo", "empty")
    try:
        with App.for_robot_file(ROBOT, handle=make_lcm(), instance_id="watch", request_affordances=False) as app:
            out.wait_for(r"\[ui\] drake-director ui: caught up", 240)
            everything = tree(demo.pid)
            ui = named(everything, "ui")
            ui_tree = tree(ui.pid)  # the UI, its 3D view and its fit worker
            assert len(ui_tree) == 3, [p.cmdline()[:6] for p in ui_tree]
            ui.kill()
            assert_all_end(ui_tree, 10)
            said = out.wait_for(r"the ui ended \(killed by SIGKILL\).*sim and planner keep running.*"
                                r"(Restarting the ui|To start it again)", 10)
            if said.group(1) != "Restarting the ui":  # it ran too briefly: the command that starts one
                out.wait_for(r"^ +\S.*drake-director ui --scenario empty$", 5)
            killed_at = app.robot_link.state().utime
            wait_until(lambda: app.robot_link.state().utime > killed_at + 1_000_000, 30, "the sim stopped")
            assert demo.poll() is None
            everything = tree(demo.pid)  # (a restarted UI too)
            demo.kill()
            assert_all_end(everything, 15)
            wait_until(lambda: not strays(), 10, f"processes outlived the demo: {strays()}")
    finally:
        if demo.poll() is None:
            demo.kill()
        demo.wait()


@pytest.mark.long  # 31 s: the default suite is at its 15 minutes
def test_a_ui_started_again_while_the_robot_walks_catches_up(lcm_sandbox):
    robot = load_robot_config(ROBOT)
    sim, _ = start("sim", "--scenario", "empty")
    planner, _ = start("planner")
    ui, ui_out = start("ui", "--scenario", "empty", "--instance-id", "first")
    again = None
    try:
        with App(robot, handle=make_lcm(), instance_id="peer") as app:
            app.affordances.create("box", "crate")
            answers = Collector(app.lcm, robot.channels.affordances, affordance_set_t)
            ui_out.wait_for("caught up", 240)
            state = app.robot_link.wait_for_state(60)
            x0 = state.base_position[0]
            response = app.planner.footsteps(state, [x0 + 0.4, state.base_position[1]], 0.0).result(timeout=120)
            walk = app.plans.add_response(response, state, "walk")
            app.plans.commit(app.plans.approve(walk, "test"), "test")

            def status_is(code: int) -> bool:
                s = app.robot_link.plan_status()
                return s is not None and s.plan_id == walk.plan_id and s.status == code
            wait_until(lambda: status_is(plan_status_t.EXECUTING), 60, "the walk did not start")
            ui_tree = tree(ui.pid)
            ui.kill()  # mid-walk
            assert_all_end(ui_tree, 10)
            wait_until(lambda: status_is(plan_status_t.SUCCEEDED), 180, f"the walk did not finish: "
                       f"{app.robot_link.plan_status()}")
            state = app.robot_link.state()
            assert state.base_position[0] > x0 + 0.3 and state.base_position[2] > 0.8  # walked, standing

            again, again_out = start("ui", "--scenario", "empty", "--instance-id", "again")
            caught = again_out.wait_for(r"caught up: robot state at t = [\d.]+ s, base at \[([-\d.]+), .*; "
                                        r"plan (\d+) (\w+)", 240)
            assert abs(float(caught.group(1)) - app.robot_link.state().base_position[0]) < 0.05
            assert (int(caught.group(2)), caught.group(3)) == (walk.plan_id, "succeeded")

            def holds_the_crate() -> bool:  # its answer to a request carries what it got from this peer
                app.sync.request_all()
                time.sleep(0.5)
                return any(m.origin == "again" and m.reply_to and "crate" in [a.name for a in m.affordances]
                           for m in list(answers.messages))
            wait_until(holds_the_crate, 60, "the new UI did not get the affordance from its peer")
        # The sim's controller process ends with the sim, however the sim ends.
        sim_tree = tree(sim.pid)
        assert len(sim_tree) == 2, [p.cmdline()[:6] for p in sim_tree]
        sim.kill()
        assert_all_end(sim_tree, 10)
    finally:
        end(*(p for p in (ui, again, planner, sim) if p is not None))


def test_the_supervisor_restarts_a_crash_not_a_closed_window_and_ends_with_the_sim(monkeypatch):
    import io

    from drake_director.app import demo

    monkeypatch.setattr(demo, "RESTART_AFTER", 0.3)
    monkeypatch.setattr(demo, "RESTART_DELAY", 0.0)
    python = [sys.executable, "-c"]
    out = io.StringIO()
    supervisor = demo.Supervisor([demo.ProcessSpec("sim", [*python, "import time; time.sleep(60)"], ends_demo=True),
                                  demo.ProcessSpec("ui", [*python, "import os, time; time.sleep(0.5); os.abort()"]),
                                  demo.ProcessSpec("planner", [*python, "pass"])], out=out)
    try:
        supervisor.start()
        crashed = supervisor.processes["ui"]
        wait_until(lambda: supervisor.supervise() is None and supervisor.processes["ui"] is not crashed, 30,
                   out.getvalue())
        assert "the ui ended (killed by SIGABRT)" in out.getvalue()
        assert re.search(r"the planner ended \(exit code 0\).*To start it again.*\n.*-c pass", out.getvalue())
        assert supervisor.supervise() is None  # (reported once)
        supervisor.processes["sim"].kill()
        wait_until(lambda: supervisor.supervise() == 1, 10, out.getvalue())
    finally:
        supervisor.stop()
    assert all(p.poll() is not None for p in supervisor.processes.values())
