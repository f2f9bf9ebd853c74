"""The plan playback panel: pick a plan, animate it on the ghost robot
(play, scrub, speed), read its feasibility checks, and approve, execute
(commit) or stop it. Approve and execute are the plan lifecycle's own calls,
so every refusal (not approved, infeasible, the robot moved) shows as text.
"""

from __future__ import annotations

import time

from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QHBoxLayout,
    QLabel,
    QPlainTextEdit,
    QPushButton,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from drake_director.core.plan_lifecycle import Plan, PlanCommitRefused, PlanState
from drake_director.ui.qt_bridge import EventBridge

SCRUB_STEPS = 1000
SPEEDS = ("0.25x", "0.5x", "1x", "2x", "4x")


class PlaybackPanel(QWidget):
    """``scene``: the 3D view (an OperatorScene or a ViewProcess); ``by``:
    who approves, for the plan's record."""

    def __init__(self, app, scene, parent: QWidget | None = None, by: str = "operator"):
        super().__init__(parent)
        self.app, self.scene, self.by = app, scene, by
        self.plan: Plan | None = None
        self.plans = QComboBox()
        self.plans.currentIndexChanged.connect(self._picked)
        self.info = QPlainTextEdit()
        self.info.setReadOnly(True)
        self.info.setMaximumBlockCount(200)
        self.scrub = QSlider(Qt.Orientation.Horizontal)
        self.scrub.setRange(0, SCRUB_STEPS)
        self.scrub.valueChanged.connect(self._scrubbed)
        self.time_label = QLabel("0.00 s")
        self.speed = QComboBox()
        self.speed.addItems(list(SPEEDS))
        self.speed.setCurrentText("1x")
        self.loop = QCheckBox("loop")
        self.play_button = QPushButton("Play")
        self.play_button.clicked.connect(self.toggle_play)
        self.approve_button, self.execute_button = QPushButton("Approve"), QPushButton("Execute")
        self.reject_button, self.stop_button = QPushButton("Reject"), QPushButton("Stop robot")
        self.approve_button.clicked.connect(self.approve)
        self.execute_button.clicked.connect(self.execute)
        self.reject_button.clicked.connect(self.reject)
        self.stop_button.clicked.connect(self.stop)
        self.stop_button.setStyleSheet("color: #c0392b; font-weight: bold")
        self.message = QLabel("")
        self.message.setWordWrap(True)

        layout = QVBoxLayout(self)
        layout.addWidget(self.plans)
        layout.addWidget(self.info, 1)
        row = QHBoxLayout()
        row.addWidget(self.play_button)
        row.addWidget(self.scrub, 1)
        row.addWidget(self.time_label)
        row.addWidget(self.speed)
        row.addWidget(self.loop)
        layout.addLayout(row)
        buttons = QHBoxLayout()
        for b in (self.approve_button, self.execute_button, self.reject_button, self.stop_button):
            buttons.addWidget(b)
        layout.addLayout(buttons)
        layout.addWidget(self.message)

        self._timer = QTimer(self)
        self._timer.setInterval(33)
        self._timer.timeout.connect(self._tick)
        self._played_from = (0.0, 0.0)  # (wall time, plan time) when play started
        self._bridge = EventBridge(self._on_plan, self)
        self._stop_bridge = EventBridge(self._stop_ended, self)
        self._disconnect = app.plans.connect(self._bridge.listener)
        self.destroyed.connect(lambda *_: self._disconnect())
        for plan in app.plans.plans.values():
            self._on_plan(plan)
        self._refresh()

    # -- plans (UI thread) --------------------------------------------------------------
    def _on_plan(self, plan: Plan) -> None:
        index = self.plans.findData(plan.plan_id)
        label = f"{plan.plan_id}: {plan.description} [{plan.state.value}]"
        if index < 0:
            self.plans.addItem(label, plan.plan_id)
            if plan.state is PlanState.CANDIDATE:
                self.plans.setCurrentIndex(self.plans.count() - 1)
        else:
            self.plans.setItemText(index, label)
        if plan is self.plan:
            self._refresh()

    def _picked(self, index: int) -> None:
        plan_id = self.plans.itemData(index)
        self.plan = self.app.plans.plans.get(plan_id) if plan_id is not None else None
        self.pause()
        self.scrub.blockSignals(True)
        self.scrub.setValue(0)
        self.scrub.blockSignals(False)
        if self.plan is not None:
            self.scene.load_plan(self.plan)
        self._refresh()

    def _refresh(self) -> None:
        plan = self.plan
        self.info.setPlainText("" if plan is None else
                               f"{plan.description}: {plan.summary}\n{plan.feasibility_text()}\n"
                               f"state: {plan.state.value}" + (f" ({plan.reason})" if plan.reason else "") +
                               (f", progress {plan.progress:.0%}" if plan.state is PlanState.EXECUTING else ""))
        state = plan.state if plan is not None else None
        self.approve_button.setEnabled(state is PlanState.CANDIDATE)
        self.reject_button.setEnabled(state in (PlanState.CANDIDATE, PlanState.APPROVED))
        self.execute_button.setEnabled(state is PlanState.APPROVED)
        self.play_button.setEnabled(plan is not None and plan.kind == "joint_trajectory")
        self.scrub.setEnabled(self.play_button.isEnabled())

    # -- animation ---------------------------------------------------------------------------
    def duration(self) -> float:
        return self.plan.duration() if self.plan is not None else 0.0

    def plan_time(self) -> float:
        return self.duration() * self.scrub.value() / SCRUB_STEPS

    def seek(self, t: float) -> None:
        """Shows the plan at time t (and moves the scrub bar there)."""
        d = self.duration()
        self.scrub.setValue(int(round(SCRUB_STEPS * min(max(t / d, 0.0), 1.0))) if d > 0 else 0)

    def _scrubbed(self, _value: int) -> None:
        t = self.plan_time()
        self.time_label.setText(f"{t:.2f} s")
        self.scene.show_plan_at(t)

    def toggle_play(self) -> None:
        (self.pause if self._timer.isActive() else self.play)()

    def play(self) -> None:
        if self.plan is None or self.plan.kind != "joint_trajectory":
            return
        if self.scrub.value() >= SCRUB_STEPS:
            self.scrub.setValue(0)
        self._played_from = (time.monotonic(), self.plan_time())
        self._timer.start()
        self.play_button.setText("Pause")

    def pause(self) -> None:
        self._timer.stop()
        self.play_button.setText("Play")

    def _tick(self) -> None:
        wall0, t0 = self._played_from
        t = t0 + float(self.speed.currentText().rstrip("x")) * (time.monotonic() - wall0)
        if t >= self.duration():
            if self.loop.isChecked():
                self._played_from = (time.monotonic(), 0.0)
                t = 0.0
            else:
                t = self.duration()
                self.pause()
        self.seek(t)

    # -- the lifecycle ----------------------------------------------------------------------
    def _guard(self, action, done: str) -> None:
        try:
            action()
        except PlanCommitRefused as e:
            self.say(str(e), error=True)
            return
        self.say(done)
        self._refresh()

    def approve(self) -> None:
        if self.plan is not None:
            self._guard(lambda: self.app.plans.approve(self.plan, self.by), f"plan {self.plan.plan_id} approved")

    def reject(self) -> None:
        if self.plan is not None:
            self._guard(lambda: self.app.plans.reject(self.plan, self.by), f"plan {self.plan.plan_id} rejected")

    def execute(self) -> None:
        if self.plan is not None:
            self._guard(lambda: self.app.plans.commit(self.plan, self.by), f"plan {self.plan.plan_id} sent to the robot")

    def stop(self) -> None:
        done = self.app.robot_link.stop("operator stop (playback panel)")
        self.say("stop sent: repeating it until the robot confirms")
        done.add_done_callback(self._stop_bridge.listener)

    def _stop_ended(self, done) -> None:
        """Says whether the robot confirmed the stop (on the UI thread)."""
        error = done.exception()
        if error is None:
            self.say("stop confirmed: the robot halts and holds its posture")
        else:
            self.say(f"{error}; press Stop again", error=True)

    def say(self, text: str, error: bool = False) -> None:
        self.message.setStyleSheet("color: #c0392b" if error else "")
        self.message.setText(text)


__all__ = ["PlaybackPanel"]
