#!/usr/bin/env python3
"""Writes PNGs of the UI's panels (offscreen Qt) to docs/screenshots/.

Usage: python tools/screenshots.py [--out DIR]
The task panel (the reach_and_grasp sequence asking its first question),
the scene browser with a valve selected, and, on the valve scenario
simulated in this process, the head camera view with two clicks left and
right of the valve and the square they bracket, the main window with a
teleop plan in review and the Meshcat 3D view of it in headless Chromium
(the robot translucent, the teleop goal opaque).
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")


def settle(qapp, seconds: float = 0.5) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        qapp.processEvents()
        time.sleep(0.01)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "screenshots")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    # SIGTERM ends it as Ctrl-C does: through the finally blocks that end the 3D view's process.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))

    import numpy as np
    from pydrake.math import RigidTransform, RotationMatrix
    from PySide6.QtWidgets import QApplication

    from drake_director.core.app import App
    from drake_director.comms.lcm_handle import make_lcm
    from drake_director.config.robot_config import load_robot_config
    from drake_director.ui.scene_browser import SceneBrowser
    from drake_director.ui.task_panel import TaskPanel

    qapp = QApplication.instance() or QApplication([])
    app = App(load_robot_config(ROOT / "models" / "atlas" / "robot.yaml"), handle=make_lcm("memq://"), pump=False,
              request_affordances=False)
    try:
        app.affordances.create("ring", "valve", RigidTransform(RotationMatrix.MakeYRotation(-np.pi / 2),
                                                               [1.0, 0.3, 1.1]), radius=0.18)
        queue = app.load_task_sequence("reach_and_grasp")
        panel = TaskPanel(app)
        panel.resize(1100, 650)
        panel.show()
        queue.start()
        settle(qapp)
        written = [args.out / "task_panel.png"]
        panel.grab().save(str(written[-1]))

        browser = SceneBrowser(app.model)
        browser.resize(420, 700)
        browser.show()
        browser.select(app.affordances.get("valve"))
        settle(qapp, 0.2)
        written.append(args.out / "scene_browser.png")
        browser.grab().save(str(written[-1]))

    finally:
        app.close()
    written += main_window_and_3d_view(qapp, args.out)
    for path in written:
        print(f"wrote {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}")
    return 0


def main_window_and_3d_view(qapp, out: Path) -> list[Path]:
    import numpy as np
    from pydrake.math import RigidTransform, RotationMatrix

    from PySide6.QtCore import Qt
    from PySide6.QtGui import QMouseEvent

    from drake_director.app.in_process import InProcessSystem
    from drake_director.perception.clouds import bracket_clicks
    from drake_director.ui.headless_browser import meshcat_page, wait_for_node
    from drake_director.ui.operator_ui import OperatorUi

    system = InProcessSystem("valve", sensors=True)
    ui = None
    try:
        ui = OperatorUi(system.app)
        ui.load_sequence("reach_and_grasp")
        ui.show()
        ui.window.resize(1400, 900)  # (the offscreen screen is smaller than a desktop's)
        ui.window.arrange_docks()
        plant = system.sim.plant
        context = plant.GetMyContextFromRoot(system.simulator.get_context())
        center = plant.GetFrameByName("valve_center").CalcPoseInWorld(context).translation()
        valve = system.app.affordances.create("ring", "valve", RigidTransform(RotationMatrix.MakeYRotation(-np.pi / 2),
                                                                              center), radius=0.18)
        for _ in range(75):  # a camera frame and the first sweep (a half turn takes 6 s)
            system.advance(0.1)
            qapp.processEvents()
        # The camera view: two clicks left and right of the valve, and the square they bracket.
        view = ui.window.camera
        for pixel in bracket_clicks(view.camera, center, np.array([-1.0, 0.0, 0.0]), 0.22, "left_right"):
            point = view.to_widget(*pixel).toPoint()
            view.mousePressEvent(QMouseEvent(QMouseEvent.Type.MouseButtonPress, point, view.mapToGlobal(point),
                                             Qt.MouseButton.LeftButton, Qt.MouseButton.LeftButton,
                                             Qt.KeyboardModifier.NoModifier))
        settle(qapp, 0.2)
        written = [out / "camera_view.png"]
        view.grab().save(str(written[-1]))
        view.clear()
        ui.window.browser.select(valve)
        teleop = ui.window.teleop
        teleop.hand.setCurrentText("left")
        teleop.step.setValue(0.05)
        for name in ("+x", "+x", "+z", "+z", "+z", "+z", "+y"):
            teleop.nudge(name)
        teleop.solve()
        while system.app.teleop.last_plan is None:
            system.advance(0.02)
            qapp.processEvents()
        settle(qapp, 0.3)
        ui.window.docks["Plan playback"].raise_()
        ui.window.playback.seek(ui.window.playback.duration() / 2)
        settle(qapp, 0.3)
        written.append(out / "main_window.png")
        ui.window.grab().save(str(written[-1]))
        ui.scene.query("set_camera", [-0.6, 2.4, 2.1], [0.55, 0.0, 0.9])
        ui.scene.flush()
        with meshcat_page(ui.scene.url, width=1200, height=800) as page:
            wait_for_node(page, f"/drake_director/affordances/{valve.id}")
            wait_for_node(page, "/drake_director/teleop_goal/atlas/pelvis")
            page.wait_for_timeout(2000)
            written.append(out / "meshcat_view.png")
            page.screenshot(path=str(written[-1]))
        return written
    finally:
        if ui is not None:
            ui.close()
        system.close()


if __name__ == "__main__":
    sys.exit(main())
