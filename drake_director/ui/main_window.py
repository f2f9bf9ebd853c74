"""The main window (the paper's Fig. 2), a view over one App.

Centre: the Meshcat URL (with a button that opens it) above the robot's camera
view, whose clicks become the hints of the fits. Docks: the scene browser
and properties (left), the teleop and plan playback panels (right), the
Python console (bottom). The status bar shows the controller, the plan
status, how old the latest robot state is (red when the robot side may be
gone), LCM rates, the messages refused per channel (this side's and the
robot's) and any long job with Cancel. Alt+arrows, Alt+PgUp/PgDn
and Alt+[ / ] nudge the selected affordance (1 cm, 2 degrees).
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt, QTimer, QUrl
from PySide6.QtGui import QAction, QDesktopServices, QKeySequence, QShortcut
from PySide6.QtWidgets import (
    QComboBox,
    QDockWidget,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QMainWindow,
    QPushButton,
    QVBoxLayout,
    QWidget,
)
from pydrake.math import RigidTransform, RotationMatrix

from drake_director.core.affordances import Affordance
from drake_director.tasks import place_fit
from drake_director.comms.lcmtypes import plan_status_t, sim_status_t
from drake_director.comms.refusals import Refusals
from drake_director.ui.camera_view import CameraView
from drake_director.ui.console import Console
from drake_director.ui.jobs import JobsWidget
from drake_director.ui.playback_panel import PlaybackPanel
from drake_director.ui.qt_bridge import EventBridge
from drake_director.ui.scene_browser import SceneBrowser
from drake_director.ui.sim_health import combined, short_of_time
from drake_director.ui.sizing import scrolling
from drake_director.ui.teleop_panel import TeleopPanel

NUDGE_M, NUDGE_RAD = 0.01, np.radians(2.0)
NUDGE_KEYS = {"Alt+Up": ((NUDGE_M, 0, 0), 0.0), "Alt+Down": ((-NUDGE_M, 0, 0), 0.0),
              "Alt+Left": ((0, NUDGE_M, 0), 0.0), "Alt+Right": ((0, -NUDGE_M, 0), 0.0),
              "Alt+PgUp": ((0, 0, NUDGE_M), 0.0), "Alt+PgDown": ((0, 0, -NUDGE_M), 0.0),
              "Alt+[": ((0, 0, 0), NUDGE_RAD), "Alt+]": ((0, 0, 0), -NUDGE_RAD)}
STATE_AGE_WARNING = 0.5
"""Seconds past which the status bar shows the latest robot state's age in red."""
_RED = "color: #c0392b"
_STATUS_TEXT = {plan_status_t.IDLE: "idle", plan_status_t.EXECUTING: "executing",
                plan_status_t.SUCCEEDED: "succeeded", plan_status_t.FAILED: "failed",
                plan_status_t.STOPPED: "stopped"}


def state_age_text(age: float) -> tuple[str, bool]:
    """The status bar's words for the latest state's age; True: show it red."""
    if age == float("inf"):
        return "state: none yet", True
    return f"state {age:.1f} s old" if age >= 1.0 else f"state {age * 1000:.0f} ms old", age > STATE_AGE_WARNING


def refusals_text(refusals: Refusals, robot_side: sim_status_t | None = None) -> tuple[str, str]:
    """The status bar's words for the refused messages (the channel with the
    most of this side's, else of the robot side's) and a tooltip listing every
    channel's; ("", "") when nothing was refused. ``refusals``: a
    Refusals; ``robot_side``: the latest sim_status_t (its refusal arrays)."""
    mine = refusals.snapshot()
    theirs = [] if robot_side is None else list(zip(robot_side.refusal_channel, robot_side.refusal_count,
                                                    robot_side.refusal_reason))
    lines = [f"{r.channel}: {r.count} (last: {r.last_reason})" for r in mine]
    lines += [f"robot side, {c}: {n} (last: {why})" for c, n, why in theirs]
    if not lines:
        return "", ""
    if mine:
        top = max(mine, key=lambda r: r.count)
        text = f"refused: {top.channel} {top.count} (last: {top.last_reason})"
    else:
        channel, count, reason = max(theirs, key=lambda t: t[1])
        text = f"robot refused: {channel} {count} (last: {reason})"
    if len(lines) > 1:
        text += f", +{len(lines) - 1} more"
    return (text if len(text) <= 120 else text[:117] + "..."), "messages refused, per channel:\n" + "\n".join(lines)


class MainWindow(QMainWindow):
    def __init__(self, app, scene, *, task_panel=None, postures: list[str] = ()):
        super().__init__()
        self.app, self.scene, self.task_panel = app, scene, task_panel
        self.setWindowTitle(f"drake-director: {app.robot.name}")

        # -- centre: Meshcat URL and the robot's camera --------------------------------------
        self.url = QLineEdit(scene.url)
        self.url.setReadOnly(True)
        self.open_button = QPushButton("Open 3D view")
        self.open_button.clicked.connect(self.open_meshcat)
        self.camera = CameraView()
        self.fitter = QComboBox()
        self.fitter.addItems(sorted(app.fitters))
        self.fit_name = QLineEdit(self.fitter.currentText())
        self.fit_name.setMinimumWidth(90)
        self.fit_name.setMaximumWidth(160)
        self.request_button = QPushButton("Request frame")
        self.request_button.clicked.connect(self.request_frame)
        self.fit_button = QPushButton("Fit")
        self.fit_button.clicked.connect(self.fit_from_clicks)
        self.hints_button = QPushButton("Clicks to tasks")
        self.hints_button.setToolTip("the clicks become the hints of the task queues' fit of this affordance")
        self.hints_button.clicked.connect(self.clicks_to_tasks)
        self.fit_message = QLabel("")
        self.fit_message.setWordWrap(True)
        centre = QWidget()
        layout = QVBoxLayout(centre)
        url_row = QHBoxLayout()
        url_row.addWidget(QLabel("3D view:"))
        url_row.addWidget(self.url, 1)
        url_row.addWidget(self.open_button)
        layout.addLayout(url_row)
        layout.addWidget(self.camera, 1)
        fit_row, hand_over_row = QHBoxLayout(), QHBoxLayout()
        for w in (self.request_button, QLabel("fit"), self.fitter, QLabel("as"), self.fit_name):
            fit_row.addWidget(w)
        fit_row.addStretch(1)
        for w in (self.fit_button, self.hints_button):
            hand_over_row.addWidget(w)
        hand_over_row.addStretch(1)
        layout.addLayout(fit_row)
        layout.addLayout(hand_over_row)
        layout.addWidget(self.fit_message)
        self.setCentralWidget(centre)

        # -- docks ---------------------------------------------------------------------------------
        self.browser = SceneBrowser(app.model)
        self.browser.tree.currentItemChanged.connect(lambda *_: self._selection_changed())
        self.teleop = TeleopPanel(app.teleop, postures)
        self.playback = PlaybackPanel(app, scene)
        self.console = Console({"app": app, "window": self, "scene": scene, "np": np})
        self.docks = {}
        for name, widget, area in (("Scene", self.browser, Qt.DockWidgetArea.LeftDockWidgetArea),
                                   ("Teleop", self.teleop, Qt.DockWidgetArea.RightDockWidgetArea),
                                   ("Plan playback", self.playback, Qt.DockWidgetArea.RightDockWidgetArea),
                                   ("Console", self.console, Qt.DockWidgetArea.BottomDockWidgetArea)):
            dock = QDockWidget(name, self)
            dock.setObjectName(name)
            # The teleop and playback panels scroll when their dock is smaller than they are.
            dock.setWidget(scrolling(widget) if widget in (self.teleop, self.playback) else widget)
            self.addDockWidget(area, dock)
            self.docks[name] = dock
        self.tabifyDockWidget(self.docks["Teleop"], self.docks["Plan playback"])
        self.browser.setMinimumWidth(280)  # room for the property editors' values
        self.docks["Teleop"].raise_()
        self.arrange_docks()
        view = self.menuBar().addMenu("&View")
        for dock in self.docks.values():
            view.addAction(dock.toggleViewAction())
        if task_panel is not None:
            show_panel = QAction("Task panel", self)
            show_panel.setShortcut(QKeySequence("Ctrl+T"))
            show_panel.triggered.connect(lambda: (task_panel.show(), task_panel.raise_()))
            view.addAction(show_panel)

        # -- status bar --------------------------------------------------------------------------
        self.controller_label, self.plan_label, self.rates_label = QLabel(""), QLabel(""), QLabel("")
        self.age_label, self.refusals_label = QLabel(""), QLabel("")
        for w in (self.controller_label, self.plan_label, self.age_label, self.rates_label, self.refusals_label):
            self.statusBar().addWidget(w)
        self.jobs = JobsWidget()
        self.statusBar().addPermanentWidget(self.jobs)
        self._status_timer = QTimer(self)
        self._status_timer.setInterval(250)
        self._status_timer.timeout.connect(self.refresh_status)
        self._status_timer.start()
        self._camera_utime = -1
        self._camera_timer = QTimer(self)
        self._camera_timer.setInterval(100)
        self._camera_timer.timeout.connect(self._show_new_frame)
        self._camera_timer.start()
        for keys, (translation, yaw) in NUDGE_KEYS.items():
            shortcut = QShortcut(QKeySequence(keys), self)
            shortcut.activated.connect(lambda t=translation, y=yaw: self.nudge_selected(t, y))
        self._bridge = EventBridge(lambda _plan: self.refresh_status(), self)
        self._disconnect = app.plans.connect(self._bridge.listener)
        self.refresh_status()

    def arrange_docks(self) -> None:
        """Gives the docks their shares of the window as it is now sized (the
        scene a quarter of its width, teleop and playback a third, the
        console a sixth of its height); the camera view takes the rest."""
        width, height = self.width(), self.height()
        self.resizeDocks([self.docks["Scene"], self.docks["Teleop"]], [max(280, width // 4), max(300, width // 3)],
                         Qt.Orientation.Horizontal)
        self.resizeDocks([self.docks["Console"]], [max(120, height // 6)], Qt.Orientation.Vertical)

    # -- status -----------------------------------------------------------------------------------
    def refresh_status(self) -> None:
        link = self.app.robot_link
        state, status = link.state(), link.plan_status()
        if state is None:
            self.controller_label.setText("robot: no state (is the sim running?)")
            self.controller_label.setStyleSheet("color: #c0392b")
        else:
            text = f"robot: t={state.utime / 1e6:.1f} s"
            recent = link.recent_sim_statuses()
            sim = combined(recent) if recent else None
            short = None
            if sim is not None:
                text += f", {sim.base_mode}, {sim.realtime_rate:.2f}x real time"
                short = short_of_time(sim)
                if short is not None:
                    text += f": {short}"
                if sim.commands_rejected:
                    text += f", {sim.commands_rejected} command(s) refused: {sim.last_rejection}"
            lost = sim is not None and not sim.controller_ok and bool(sim.controller_problem)
            if lost:
                text += f", controller lost: {sim.controller_problem} (restart it: app.robot_link.restart_controller())"
            self.controller_label.setText(text)
            self.controller_label.setStyleSheet(_RED if sim is not None and (sim.commands_rejected or lost)
                                                else "color: #b9770e" if short is not None else "")
        if status is None:
            self.plan_label.setText("plan: no status")
        else:
            text = _STATUS_TEXT.get(status.status, str(status.status))
            detail = f" {status.progress:.0%}" if status.status == plan_status_t.EXECUTING else \
                (f" ({status.reason})" if status.reason else "")
            which = f"plan {status.plan_id}" if status.plan_id >= 0 else "plan"
            self.plan_label.setText(f"{which}: {text}{detail}")
            self.plan_label.setStyleSheet("color: #c0392b" if status.status == plan_status_t.FAILED else "")
        self.rates_label.setText(f"LCM: state {link.rate('state'):.0f} Hz, status {link.rate('status'):.0f} Hz")
        age, red = state_age_text(link.state_age())
        self.age_label.setText(age)
        self.age_label.setStyleSheet(_RED if red else "")
        text, tooltip = refusals_text(self.app.refusals, link.sim_status())
        self.refusals_label.setText(text)
        self.refusals_label.setToolTip(tooltip)
        self.refusals_label.setStyleSheet(_RED if text else "")

    def open_meshcat(self) -> None:
        QDesktopServices.openUrl(QUrl(self.scene.url))

    # -- camera and fits -----------------------------------------------------------------------
    def _show_new_frame(self) -> None:
        msg = self.app.sensors.latest_image()
        if msg is not None and msg.utime != self._camera_utime:
            self._camera_utime = msg.utime
            try:
                self.camera.show_frame(msg)
            except ValueError as e:
                self.fit_message.setText(str(e))

    def request_frame(self) -> None:
        self.app.sensors.request_camera()

    def follow_sequence(self, queue) -> None:
        """The fit box starts at the sequence's first fit: its fitter and its
        affordance's name (a sequence without one leaves it as it is)."""
        from drake_director.tasks import FitAffordance

        for entry in queue.entries:
            if isinstance(entry.task, FitAffordance):
                fitter = entry.task.value(queue.context, "fitter")
                if fitter in self.app.fitters:
                    self.fitter.setCurrentText(fitter)
                    self.fit_name.setText(entry.task.value(queue.context, "affordance") or fitter)
                return

    def fit_from_clicks(self) -> None:
        """Runs the chosen fit on a worker (the clicks as hints); its
        affordance joins the scene, or its refusal shows in red."""
        name, fitter = self.fit_name.text().strip() or self.fitter.currentText(), self.fitter.currentText()
        try:
            takes_clicks = getattr(self.app.fitters.get(fitter), "takes_clicks", False)
            hints = self.camera.take_hints() if takes_clicks else {}
        except ValueError as e:
            self._fit_said(str(e), error=True)
            return

        def done(result, error):
            if error is not None:
                self._fit_said(str(error), error=True)
            elif not result.ok:
                self._fit_said(f"fit of {name} failed: {result.message or 'quality below threshold'}", error=True)
            else:
                place_fit(self.app, name, result.affordance)
                for k, other in enumerate(result.others, start=2):
                    place_fit(self.app, f"{name} {k}", other)
                self._fit_said(f"fitted {name}: quality {result.quality:.3g}. {result.message}")
        self.jobs.start(f"fit {name}", lambda cancel: self.app.fitters[fitter](self.app, hints), done)
        self._fit_said(f"fitting {name}...")

    def clicks_to_tasks(self) -> None:
        try:
            hints = self.camera.take_hints()
        except ValueError as e:
            self._fit_said(str(e), error=True)
            return
        name = self.fit_name.text().strip()
        for queue in self.app.panel.queues.values():
            queue.context.store.hints[name] = hints
        self._fit_said(f"clicks given to the tasks' fit of {name}")

    def _fit_said(self, text: str, error: bool = False) -> None:
        self.fit_message.setStyleSheet("color: #c0392b" if error else "")
        self.fit_message.setText(text)

    # -- the selected affordance ------------------------------------------------------------------
    def selected_affordance(self) -> Affordance | None:
        node = self.browser.tree.currentItem()
        item = self.app.model.get(node.data(0, Qt.ItemDataRole.UserRole)) if node is not None else None
        return item if isinstance(item, Affordance) else None

    def _selection_changed(self) -> None:
        self.scene.edit_with_sliders(self.selected_affordance())

    def nudge_selected(self, translation=(0.0, 0.0, 0.0), yaw: float = 0.0) -> bool:
        """Moves the selected affordance (world translation, yaw about its z)."""
        affordance = self.selected_affordance()
        if affordance is None:
            self.statusBar().showMessage("select an affordance in the scene browser to nudge it", 3000)
            return False
        X = affordance.pose()
        affordance.set_pose(RigidTransform(RotationMatrix.MakeZRotation(yaw) @ X.rotation(),
                                           X.translation() + np.asarray(translation, dtype=float)))
        return True

    def closeEvent(self, event) -> None:
        self._disconnect()
        self.jobs.close_pool()
        super().closeEvent(event)


__all__ = ["MainWindow"]
