#!/usr/bin/env python3
"""UI responsiveness: the longest UI-thread stall while the planner and the
fits work, and the latency from a robot state's publication to its drawing
in Meshcat. Runs inside the LCM sandbox (it enters it by itself).

Stall: the sim (valve, sensors on) and the planner run as their own
processes, as in the demo; this process is the operator: the main window
and task panel (offscreen Qt) with a Chromium page on its 3D view. For
``duration`` seconds an operator script nudges the teleop goal (drag
worker), asks for full teleop solves and reach and footstep plans, plays
the newest plan on the ghost, and runs a support-surface fit as a job,
while camera frames and LIDAR sweeps arrive and are drawn. A 2 ms Qt timer
measures how late the UI thread serves it; its worst lateness is the stall.

Latency: a stand-in robot in this process publishes robot states at 250 Hz
(utime = the wall clock, arm joints moving) over the sandbox's multicast;
each state the 3D view reports drawn gives one sample: the wall time of its
drawing minus its utime (LCM, the App's pump, the stream to the view
process at 60 Hz, and the draw).

Demo: the demo as a user has it (``drake-director demo valve``'s processes,
as demo.py starts them: the sim, floating base, with its controller's
process, the planner, and the real ``drake-director ui`` with its 3D view
process, offscreen) and one headless Chromium on the Meshcat URL, at the
niceness a user's browser has (0, its own session). After ``settle``
seconds, the sim's rate over ``window`` wall seconds comes from its own
SIM_STATUS messages: sim time (utime) gained over the wall time between
their arrivals. Beside it: each process's CPU over the window, in percent
of one core, and the sim's own account of a sim second's wall time.

JSON keys: max_ui_stall_ms, ui_stall_p99_ms, state_to_meshcat_ms (median),
state_to_meshcat_p95_ms, the counts of what ran, demo_realtime_rate (and its
worst 1 s status), demo_cpu_pct (per process), demo_sim_split_ms (the sim's
wall ms per sim second by part).
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")


def ended(proc: subprocess.Popen, timeout: float = 20.0) -> None:
    """Ends a process this benchmark started: SIGTERM, then SIGKILL after ``timeout``."""
    if proc.poll() is None:
        proc.terminate()
    try:
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def start_robot_side(stack: contextlib.ExitStack) -> list[subprocess.Popen]:
    """The sim and planner processes, each ended when ``stack`` closes (also
    when the other fails to start); they die with this process too (the
    demo's orphan guard)."""
    from drake_director.app.demo import orphan_guard_argv

    sim = [sys.executable, "-m", "drake_director", "sim", "--scenario", "valve"]
    planner = [sys.executable, "-m", "drake_director", "planner"]
    processes = []
    for argv in (sim, planner):
        processes.append(subprocess.Popen(orphan_guard_argv(argv), stdout=subprocess.DEVNULL,
                                          stderr=subprocess.DEVNULL, cwd=ROOT))
        stack.callback(ended, processes[-1])
    return processes


def stall_phase(qapp, duration: float) -> dict:
    import numpy as np
    from PySide6.QtCore import QTimer

    from drake_director.app.compose import operator_app
    from drake_director.comms.lcm_handle import make_lcm
    from drake_director.ui.headless_browser import viewer_process
    from drake_director.ui.operator_ui import OperatorUi, fit_worker, robot_of_scenario

    counts = {"teleop_nudges": 0, "teleop_solves": 0, "reach_plans": 0, "footstep_plans": 0, "fits": 0,
              "plans_answered": 0}
    with contextlib.ExitStack() as stack:  # every process started here ends on every way out
        start_robot_side(stack)
        compute = fit_worker()
        stack.callback(compute.close)
        app = operator_app(robot_of_scenario("valve"), make_lcm(), compute=compute)
        stack.callback(app.close)
        ui = OperatorUi(app)
        stack.callback(ui.close)
        ui.load_sequence("reach_and_grasp")
        ui.show()
        app.robot_link.wait_for_state(120.0)
        with viewer_process(ui.scene.url, niceness=10):
            lateness: list[float] = []
            last = [time.perf_counter()]
            period = 0.002

            big: list[tuple[float, float]] = []

            def tick():
                now = time.perf_counter()
                lateness.append(max(0.0, now - last[0] - period) * 1000.0)
                if lateness[-1] > 20.0:
                    big.append((round(now - started[0], 2), round(lateness[-1], 1)))
                last[0] = now
            started = [time.perf_counter()]
            probe = QTimer()
            probe.setInterval(int(period * 1000))
            probe.timeout.connect(tick)
            window = ui.window
            futures = []

            def operator_step(k: int):
                state = app.robot_link.state()
                window.teleop.nudge("+z" if (k // 4) % 2 == 0 else "-z")
                counts["teleop_nudges"] += 1
                if k % 4 == 3:
                    window.teleop.solve()
                    counts["teleop_solves"] += 1
                if k % 4 == 1:
                    X = app.teleop.hand_pose("right")
                    from pydrake.math import RigidTransform
                    futures.append(app.planner.reach(state, "right", RigidTransform(
                        X.rotation(), X.translation() + [0.1, 0.0, 0.15])))
                    counts["reach_plans"] += 1
                if k % 8 == 5:
                    futures.append(app.planner.footsteps(state, [1.5, 0.0], 0.0))
                    counts["footstep_plans"] += 1
                if k % 6 == 2 and app.sensors.latest_cloud() is not None:
                    window.jobs.start("surfaces", lambda cancel: app.fitters["support_surfaces"](app, {}),
                                      lambda result, error: counts.__setitem__("fits", counts["fits"] + 1))
                if not window.playback._timer.isActive() and window.playback.plan is not None:
                    window.playback.loop.setChecked(True)
                    window.playback.play()

            operator = QTimer()
            operator.setInterval(250)
            step = [0]
            operator.timeout.connect(lambda: (operator_step(step[0]), step.__setitem__(0, step[0] + 1)))
            # Let the first camera frame and sweep arrive before measuring; then
            # measure in Qt's own event loop, as the UI runs.
            QTimer.singleShot(7000, lambda: qapp.exit(0))  # exit, not quit: quit closes the windows
            qapp.exec()
            last[0] = started[0] = time.perf_counter()
            probe.start()
            operator.start()
            QTimer.singleShot(int(1000 * duration), lambda: qapp.exit(0))
            qapp.exec()
            probe.stop()
            operator.stop()
            counts["plans_answered"] = sum(1 for f in futures if f.done())
            counts["view_errors"] = len(ui.scene.errors)
        print(f"bench_ui: UI stalls over 20 ms (s into the run, ms): {big}", file=sys.stderr)
        lateness.sort()
        return {"max_ui_stall_ms": round(lateness[-1], 2),
                "ui_stall_p99_ms": round(float(np.percentile(lateness, 99)), 2), **counts}


def latency_phase(qapp, duration: float) -> dict:
    import numpy as np

    from drake_director.core.app import App
    from drake_director.comms.lcm_handle import make_lcm
    from drake_director.comms.lcmtypes import robot_state_t
    from drake_director.ui.headless_browser import viewer_process
    from drake_director.ui.scene_source import AppScene
    from drake_director.ui.view_process import ViewProcess
    from drake_director.ui.operator_ui import robot_of_scenario

    robot = robot_of_scenario("valve")
    stop = threading.Event()
    stack = contextlib.ExitStack()  # the view process ends on every way out
    stack.callback(stop.set)
    app = stack.enter_context(App(robot, handle=make_lcm()))
    samples: list[float] = []
    q0 = app.kinematics.plant.GetDefaultPositions()

    def robot_loop():
        handle = make_lcm()
        names = list(robot.joint_names)
        positions = [float(q0[app.kinematics.q_index(n)]) for n in names]
        elbow = names.index(robot.arm_joints("left")[3])
        k = 0
        while not stop.is_set():
            msg = robot_state_t()
            msg.utime = int(time.time() * 1e6)
            msg.base_position = list(q0[4:7])
            msg.base_quaternion = list(q0[:4])
            msg.num_joints = len(names)
            msg.joint_name = names
            positions[elbow] = 0.5 + 0.4 * np.sin(0.01 * k)
            msg.joint_position = list(positions)
            msg.joint_velocity = [0.0] * len(names)
            msg.joint_effort = [0.0] * len(names)
            handle.publish(robot.channels.state, msg.encode())
            k += 1
            time.sleep(0.004)

    def sampler():
        last = -1
        while not stop.is_set():
            utime, at = view.drawn_utime, view.drawn_at_wall
            if utime > 0 and utime != last:
                last = utime
                samples.append((at - utime / 1e6) * 1000.0)
            time.sleep(0.001)
    with stack:
        view = ViewProcess(AppScene(app))
        stack.callback(view.close)
        with viewer_process(view.url, niceness=10):
            publisher = threading.Thread(target=robot_loop, daemon=True)
            publisher.start()
            time.sleep(1.0)
            watcher = threading.Thread(target=sampler, daemon=True)
            watcher.start()
            time.sleep(duration)
            stop.set()
            publisher.join(timeout=5)
            watcher.join(timeout=5)
    return {"state_to_meshcat_ms": round(statistics.median(samples), 2),
            "state_to_meshcat_p95_ms": round(float(np.percentile(samples, 95)), 2), "states_drawn": len(samples)}


class _Lines:
    """The demo's relayed output, kept (the UI prints its Meshcat URL there)."""

    def __init__(self):
        self.lines: list[str] = []

    def write(self, text: str) -> None:
        self.lines.extend(line for line in text.splitlines() if line)

    def flush(self) -> None:
        pass

    def find(self, prefix: str) -> str | None:
        return next((line for line in list(self.lines) if prefix in line), None)


def _free_port() -> int:
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _process_tree(proc) -> list:
    import psutil
    try:
        root = psutil.Process(proc.pid)
        return [root, *root.children(recursive=True)]
    except psutil.Error:
        return []


def _cpu_seconds(processes) -> float:
    import psutil
    total = 0.0
    for p in processes:
        try:
            t = p.cpu_times()
            total += t.user + t.system
        except psutil.Error:
            pass
    return total


def demo_groups(supervisor, browser) -> dict[str, list]:
    """The demo's processes by role: sim, controller (the sim's child), planner,
    ui, view (the UI's 3D view process), ui_workers (the fits' process) and
    browser (Chromium and its Playwright driver)."""
    sim = _process_tree(supervisor.processes["sim"])
    ui = _process_tree(supervisor.processes["ui"])

    def cmdline(p) -> str:
        import psutil
        try:
            return " ".join(p.cmdline())
        except psutil.Error:  # gone
            return ""
    view = [p for p in ui[1:] if "view_process" in cmdline(p)]
    return {"sim": sim[:1], "controller": sim[1:], "planner": _process_tree(supervisor.processes["planner"]),
            "ui": ui[:1], "view": view, "ui_workers": [p for p in ui[1:] if p not in view],
            "browser": _process_tree(browser)}


def demo_phase(window: float, settle: float, browser_niceness: int = 0) -> dict:
    """The demo's sim rate with the UI and one browser attached (see the module's doc)."""
    from drake_director.app.demo import Supervisor, default_sequences, demo_processes
    from drake_director.comms.lcm_handle import make_lcm, subscribe
    from drake_director.comms.lcmtypes import sim_status_t
    from drake_director.ui.headless_browser import viewer_process
    from drake_director.ui.operator_ui import robot_of_scenario

    os.chdir(ROOT)  # the processes run this tree's package
    scenario = "valve"
    port = _free_port()
    statuses: list[tuple[float, sim_status_t]] = []
    stop = threading.Event()
    handle = make_lcm()
    subscribe(handle, robot_of_scenario(scenario).channels.sim_status,
              lambda data: statuses.append((time.monotonic(), sim_status_t.decode(data))))

    def listen():
        while not stop.is_set():
            handle.handle_timeout(100)
    listener = threading.Thread(target=listen, daemon=True)
    listener.start()
    out = _Lines()
    supervisor = Supervisor(demo_processes(scenario, base="floating", meshcat_port=port, headless=False,
                                           sequences=default_sequences(scenario)), out=out)
    try:
        supervisor.start()
        deadline = time.monotonic() + 240.0
        while out.find("meshcat: ") is None or not statuses:
            if supervisor.first_exited() is not None or time.monotonic() > deadline:
                raise RuntimeError("the demo did not start:\n" + "\n".join(out.lines[-30:]))
            time.sleep(0.2)
        url = out.find("meshcat: ").split("meshcat: ", 1)[1].strip()
        with viewer_process(url, niceness=browser_niceness) as browser:
            time.sleep(settle)
            groups = demo_groups(supervisor, browser)
            cpu0 = {name: _cpu_seconds(ps) for name, ps in groups.items()}
            start, n0 = time.monotonic(), len(statuses)
            time.sleep(window)
            wall = time.monotonic() - start
            cpu1 = {name: _cpu_seconds(ps) for name, ps in groups.items()}
            window_statuses = statuses[n0:]
            exited = supervisor.first_exited()
            if exited is not None:
                raise RuntimeError(f"the demo's {exited} exited:\n" + "\n".join(out.lines[-30:]))
    finally:
        supervisor.stop()
        stop.set()
        listener.join(timeout=5)
    (w0, s0), (w1, s1) = window_statuses[0], window_statuses[-1]
    rate = (s1.utime - s0.utime) / 1e6 / (w1 - w0)
    cpu = {name: round(100.0 * (cpu1[name] - cpu0[name]) / wall, 1) for name in groups}
    cpu["total"] = round(sum(cpu.values()), 1)
    result = {"demo_realtime_rate": round(rate, 3),
              "demo_worst_status_rate": round(min(s.realtime_rate for _, s in window_statuses), 3),
              "demo_window_s": round(w1 - w0, 1), "demo_cpu_pct": cpu,
              "demo_cpus": os.cpu_count()}
    split = demo_sim_split(window_statuses)
    if split:
        result["demo_sim_split_ms"] = split
    print(f"bench_ui: demo at {rate:.3f}x real time over {w1 - w0:.0f} s; CPU % of a core: {cpu}",
          file=sys.stderr)
    return result


def demo_sim_split(statuses) -> dict:
    """The sim's own account (sim_status_t), averaged over the window: wall ms per sim second by part, and
    the controller's ms per tick."""
    fields = [f for f in ("step_ms", "controller_wait_ms", "sensors_ms", "publish_ms", "idle_ms", "cpu_wait_ms",
                          "controller_tick_ms", "controller_cpu_wait_ms") if hasattr(statuses[0][1], f)]
    return {f: round(statistics.fmean(getattr(s, f) for _, s in statuses), 1) for f in fields}


def main() -> int:
    from drake_director.app.demo import orphan_guard_argv

    if os.environ.get("DRAKE_DIRECTOR_LCM_SANDBOX") != "1":
        sandbox = ROOT / "tools" / "lcm_sandbox.py"  # (it passes SIGTERM on; the guard sends it if we die)
        return subprocess.call(orphan_guard_argv([sys.executable, str(sandbox), sys.executable,
                                                  str(Path(__file__).resolve()), *sys.argv[1:]]))
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))  # the phases' cleanup runs
    import argparse
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="seconds of each phase (default 20)")
    parser.add_argument("--demo-window", type=float, default=60.0,
                        help="wall seconds over which the demo's real-time rate is measured (default 60)")
    parser.add_argument("--demo-settle", type=float, default=15.0,
                        help="wall seconds the demo runs with the browser attached before measuring (default 15)")
    parser.add_argument("--only", choices=("stall", "latency", "demo"), help="run one phase only")
    args = parser.parse_args()
    out = {}
    if args.only in (None, "demo"):  # first: the UI phases' Qt application stays in this process
        out.update(demo_phase(args.demo_window, args.demo_settle))
    if args.only in (None, "stall", "latency"):
        from PySide6.QtWidgets import QApplication
        qapp = QApplication.instance() or QApplication([])
        if args.only in (None, "stall"):
            out.update(stall_phase(qapp, args.duration))
        if args.only in (None, "latency"):
            out.update(latency_phase(qapp, min(args.duration, 10.0)))
    out["notes"] = ("stall: worst lateness of a 2 ms UI-thread timer while the planner (own process), a fit (the "
                    "UI's worker process) and teleop work and sensors arrive; latency: state publication (wall "
                    "utime) to its drawing by the 3D view process, Chromium connected. Headless Chromium's session "
                    "(software WebGL here, a GPU on an operator's machine) runs at autogroup nice 10; demo: the demo's "
                    "processes (sim, controller, planner, ui, its 3D view) and a Chromium at nice 0 in its own "
                    "session; demo_realtime_rate = sim seconds per wall second over the window, from SIM_STATUS "
                    "utimes; demo_cpu_pct = each process's CPU over the window (100 = one core)")
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
