"""``drake-director ui``: one operator instance on a desktop.

``run_ui`` builds the App on LCM with the perception fits and their worker
process, puts an OperatorUi over it, loads the task sequences, shows the
windows and runs Qt until the windows close, SIGINT/SIGTERM, or ``duration``.

A UI may start (or start again) while the robot runs: it catches up by
itself (robot state and plan status arrive periodically, the affordances
come from the peers the App asks at start) and prints one ``caught up``
line once the robot's state and plan status are in, so the operator (and a
supervisor) sees the link works.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import time
from dataclasses import dataclass, field
from typing import Callable

from drake_director.comms.lcmtypes import plan_status_t
from drake_director.config.paths import DEMO_SCENARIO
from drake_director.ui.operator_ui import OperatorUi, fit_worker, has_display, robot_of_scenario


@dataclass
class UiOptions:
    scenario: str = DEMO_SCENARIO
    sequences: list[str] = field(default_factory=list)
    meshcat_port: int | None = None
    lcm_url: str | None = None
    duration: float | None = None
    instance_id: str | None = None


def run_ui(options: UiOptions) -> int:
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    from drake_director.app.compose import operator_app
    from drake_director.comms.lcm_handle import make_lcm

    if not has_display():
        print("drake-director ui: no display (DISPLAY or WAYLAND_DISPLAY unset). Run it on a desktop, or set "
              "QT_QPA_PLATFORM=offscreen to run it without windows; `drake-director demo --headless` skips it.",
              file=sys.stderr)
        return 2
    stopping = []

    def stop(*_) -> None:  # before Qt's loop runs too (a quit() then is lost): the loop checks it first
        stopping.append(True)
        QTimer.singleShot(0, qapp.quit)
    robot = robot_of_scenario(options.scenario)
    qapp = QApplication.instance() or QApplication(sys.argv[:1])
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, stop)
    with contextlib.ExitStack() as stack:  # whatever fails, the worker processes end with this one
        compute = fit_worker()
        stack.callback(compute.close)
        app = operator_app(robot, make_lcm(options.lcm_url), instance_id=options.instance_id, compute=compute)
        stack.callback(app.close)
        ui = OperatorUi(app, meshcat_port=options.meshcat_port)
        stack.callback(ui.close)
        for name in options.sequences:
            ui.load_sequence(name)
        ui.show()
        print(f"drake-director ui: {robot.name}, instance {app.instance_id}; meshcat: {ui.scene.url}", flush=True)
        wake = QTimer()  # lets Python run its signal handlers while Qt waits
        wake.start(100)
        wake.timeout.connect(catch_up_reporter(app))
        if options.duration is not None:
            QTimer.singleShot(int(1000 * options.duration), qapp.quit)
        qapp.setQuitOnLastWindowClosed(True)
        start = time.monotonic()
        if not stopping:
            qapp.exec()
        print(f"drake-director ui: stopped after {time.monotonic() - start:.1f} s", flush=True)
    return 0


def catch_up_reporter(app) -> Callable[[], None]:
    """A poll (call it every 100 ms) that prints once what the UI caught up on:
    the robot's state, and the plan status (or that none came within 2 s of
    the state: a robot that never ran a plan may not report)."""
    state_at: list[float] = []
    done: list[bool] = []

    def poll() -> None:
        if done:
            return
        state = app.robot_link.state()
        if state is None:
            return
        if not state_at:
            state_at.append(time.monotonic())
        status = app.robot_link.plan_status()
        if status is None and time.monotonic() - state_at[0] < 2.0:
            return
        done.append(True)
        base = ", ".join(f"{v:.2f}" for v in state.base_position)
        plan = "no plan status yet" if status is None else \
            f"plan {status.plan_id} {PLAN_STATUS_NAMES.get(status.status, status.status)}"
        print(f"drake-director ui: caught up: robot state at t = {state.utime / 1e6:.2f} s, base at [{base}]; "
              f"{plan}", flush=True)
    return poll


PLAN_STATUS_NAMES = {getattr(plan_status_t, name): name.lower()
                     for name in ("IDLE", "EXECUTING", "SUCCEEDED", "FAILED", "STOPPED")}


__all__ = ["UiOptions", "catch_up_reporter", "run_ui"]
