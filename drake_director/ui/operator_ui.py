"""``drake-director ui``: one operator instance.

``OperatorUi`` wires a view over an App: the Meshcat scene on its own
thread, the main window and the task panel. ``run_ui`` is the command: it
makes the App on LCM, loads the task sequences, shows the windows and runs
Qt until the windows close, SIGINT/SIGTERM, or ``duration``.
"""

from __future__ import annotations

import gc
import importlib
import os
import signal
import sys
import time
from dataclasses import dataclass, field

from drake_director.core.compute import ProcessCompute, inline
from drake_director.robot_config import RobotConfig

FIT_MODULES = tuple(f"drake_director.perception.{m}" for m in
                    ("fit_valve", "fit_platform", "fit_door", "fit_drill", "fit_surfaces", "fit_objects"))


@dataclass
class UiOptions:
    scenario: str = "valve"
    sequences: list[str] = field(default_factory=list)
    meshcat_port: int | None = None
    lcm_url: str | None = None
    duration: float | None = None
    instance_id: str | None = None


def has_display() -> bool:
    """Whether Qt can open windows here (a display, or an offscreen platform)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY") or
                os.environ.get("QT_QPA_PLATFORM")) or sys.platform in ("darwin", "win32")


class OperatorUi:
    """The views of one App. Build it on the Qt thread; ``close`` ends them.
    The 3D view runs in a process of its own (ViewProcess); ``view_in_process``
    draws it on a thread of this process instead (a quicker start, for tests
    that read Meshcat directly)."""

    def __init__(self, app, *, meshcat_port: int | None = None, view_in_process: bool = False):
        from drake_director.planning.joint_plans import load_postures
        from drake_director.ui.main_window import MainWindow
        from drake_director.ui.meshcat_host import MeshcatHost
        from drake_director.ui.operator_scene import OperatorScene
        from drake_director.ui.task_panel import TaskPanel

        self.app = app
        # The fits' geometry runs in a worker process (open3d holds the GIL while it
        # works, which would freeze this UI); their modules load here, before any window.
        for module in FIT_MODULES:
            importlib.import_module(module)
        self.compute = ProcessCompute(preload=FIT_MODULES)
        app.compute = self.compute
        if view_in_process:
            self.host = MeshcatHost(meshcat_port)
            self.scene = OperatorScene(app, self.host)
        else:
            from drake_director.ui.view_process import ViewProcess
            self.host = None
            self.scene = ViewProcess(app, meshcat_port)
        self.task_panel = TaskPanel(app)
        path = app.robot.postures_path()
        postures = list(load_postures(path, app.robot.joint_names)) if path is not None else []
        self.window = MainWindow(app, self.scene, task_panel=self.task_panel, postures=postures)
        self.window.resize(1400, 900)
        self.task_panel.resize(1100, 650)
        # Everything built so far lives as long as the UI: leave it out of the
        # cyclic collector, whose full passes over pydrake, open3d and Qt's
        # objects would otherwise stop every thread for tens of milliseconds.
        gc.collect()
        gc.freeze()

    def load_sequence(self, name: str):
        queue = self.app.load_task_sequence(name)
        self.task_panel.add_queue(queue)
        return queue

    def show(self) -> None:
        self.window.show()
        self.task_panel.show()

    def close(self) -> None:
        self.task_panel.close()
        self.window.close()
        self.scene.close()
        if self.host is not None:
            self.host.close()
        self.app.compute = inline
        self.compute.close()


def robot_of_scenario(scenario: str) -> RobotConfig:
    from drake_director.robot_config import load_robot_config
    from drake_director.scenario import load_scenario

    return load_robot_config(load_scenario(scenario).robot_path())


def run_ui(options: UiOptions) -> int:
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    from drake_director.core.app import App
    from drake_director.lcm_handle import make_lcm

    if not has_display():
        print("drake-director ui: no display (DISPLAY or WAYLAND_DISPLAY unset). Run it on a desktop, or set "
              "QT_QPA_PLATFORM=offscreen to run it without windows; `drake-director demo --headless` skips it.",
              file=sys.stderr)
        return 2
    robot = robot_of_scenario(options.scenario)
    qapp = QApplication.instance() or QApplication(sys.argv[:1])
    app = App(robot, make_lcm(options.lcm_url), instance_id=options.instance_id)
    ui = OperatorUi(app, meshcat_port=options.meshcat_port)
    try:
        for name in options.sequences:
            ui.load_sequence(name)
        ui.show()
        print(f"drake-director ui: {robot.name}, instance {app.instance_id}; meshcat: {ui.scene.url}", flush=True)
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, lambda *_: qapp.quit())
        wake = QTimer()  # lets Python run its signal handlers while Qt waits
        wake.start(100)
        wake.timeout.connect(lambda: None)
        if options.duration is not None:
            QTimer.singleShot(int(1000 * options.duration), qapp.quit)
        qapp.setQuitOnLastWindowClosed(True)
        start = time.monotonic()
        qapp.exec()
        print(f"drake-director ui: stopped after {time.monotonic() - start:.1f} s", flush=True)
    finally:
        ui.close()
        app.close()
    return 0


__all__ = ["OperatorUi", "UiOptions", "has_display", "robot_of_scenario", "run_ui"]
