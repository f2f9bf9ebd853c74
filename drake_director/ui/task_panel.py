"""The task panel (the paper's Fig. 3), a view over the core's queues: one
tab per loaded task sequence; the task tree with each task's status and the
current one highlighted; the active prompt with Accept and Reject; Pause,
Continue, Step, Skip and Run-from-selected; the sequence's parameters
(editors generated from its property set) and its button macros on the
left, the log at the bottom with failures in red.

Every button calls the same core method a script would; the panel only
listens to queue events (bridged onto the UI thread) and never waits.
"""

from __future__ import annotations

import html

from PySide6.QtGui import QBrush, QColor, QFont, QKeySequence, QShortcut
from PySide6.QtWidgets import (
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSplitter,
    QTabWidget,
    QTextEdit,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)
from PySide6.QtCore import Qt

from drake_director.core.task_queue import QueueError, QueueEvent, TaskQueue
from drake_director.core.tasks import fill_in
from drake_director.ui.property_form import PropertyForm
from drake_director.ui.qt_bridge import EventBridge
from drake_director.ui.sizing import scrolling, wrapping_label

STATUS_COLORS = {"pending": "#7f8c8d", "running": "#2471a3", "succeeded": "#1e8449", "failed": "#c0392b",
                 "skipped": "#a6acaf"}
SHORTCUTS = {"accept": "Ctrl+Return", "reject": "Ctrl+Backspace", "continue": "F5", "step": "F6",
             "pause": "F7", "skip": "F8"}


class QueueTab(QWidget):
    """One queue: tree, prompt, controls, parameters, macros, log."""

    def __init__(self, app, queue: TaskQueue, parent: QWidget | None = None):
        super().__init__(parent)
        self.app, self.queue = app, queue
        self.items: dict[int, QTreeWidgetItem] = {}

        self.tree = QTreeWidget()
        self.tree.setHeaderLabels(["task", "status"])
        self._build_tree()
        # Messages of any length wrap inside the window: a long one must not
        # widen it and push Accept off the screen.
        self.prompt = wrapping_label()
        self.accept_button, self.reject_button = QPushButton("Accept"), QPushButton("Reject")
        self.accept_button.clicked.connect(lambda: self.answer("accept"))
        self.reject_button.clicked.connect(lambda: self.answer("reject"))
        self.buttons = {name: QPushButton(label) for name, label in (
            ("pause", "Pause"), ("continue", "Continue"), ("step", "Step"), ("skip", "Skip"),
            ("run_selected", "Run from selected"))}
        self.buttons["pause"].clicked.connect(self.pause)
        self.buttons["continue"].clicked.connect(self.resume)
        self.buttons["step"].clicked.connect(self.step)
        self.buttons["skip"].clicked.connect(self.skip)
        self.buttons["run_selected"].clicked.connect(self.run_selected)
        self.state = wrapping_label()
        self.log = QTextEdit()
        self.log.setReadOnly(True)
        self.log.setLineWrapMode(QTextEdit.LineWrapMode.WidgetWidth)

        centre = QVBoxLayout()
        centre.addWidget(self.tree, 1)
        # Room for a prompt of four lines and its margins, the buttons at its top:
        # they stay where the operator's pointer is from one prompt to the next.
        self.prompt.setMinimumHeight(5 * self.prompt.fontMetrics().lineSpacing())
        self.prompt.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        prompt_row = QHBoxLayout()
        prompt_row.addWidget(self.prompt, 1)
        prompt_row.addWidget(self.accept_button, 0, Qt.AlignmentFlag.AlignTop)
        prompt_row.addWidget(self.reject_button, 0, Qt.AlignmentFlag.AlignTop)
        centre.addLayout(prompt_row)
        controls = QHBoxLayout()
        for button in self.buttons.values():
            controls.addWidget(button)
        controls.addStretch(1)
        centre.addLayout(controls)
        centre.addWidget(self.state)  # the queue's state and message, on a line of its own
        centre_widget = QWidget()
        centre_widget.setLayout(centre)

        left = QWidget()
        left_layout = QVBoxLayout(left)
        left_layout.addWidget(QLabel("<b>Task parameters</b>"))
        # The sequence's parameters (not the parameter item's own name and visibility).
        self.params = (PropertyForm(queue.context.params, exclude=("name", "visible"))
                       if queue.context.params is not None else None)
        if self.params is not None:
            left_layout.addWidget(self.params)
        # The macros under the parameters: one side column leaves the tree room on a shared screen.
        left_layout.addWidget(QLabel("<b>Macros</b>"))
        self.macros: dict[str, QPushButton] = {}
        sequence = getattr(app, "sequences", {}).get(queue.name)
        for macro in (sequence.macros if sequence is not None else []):
            button = QPushButton(macro.name)
            button.setToolTip(macro.doc)
            button.clicked.connect(lambda _=False, m=macro.name: self.run_macro(m))
            left_layout.addWidget(button)
            self.macros[macro.name] = button
        left_layout.addStretch(1)

        top = QSplitter()
        top.addWidget(scrolling(left))  # a long parameter list scrolls
        top.addWidget(centre_widget)
        top.setStretchFactor(1, 1)
        top.setSizes([250, 500])
        vertical = QSplitter(Qt.Orientation.Vertical)
        vertical.addWidget(top)
        vertical.addWidget(self.log)
        vertical.setStretchFactor(0, 3)
        layout = QVBoxLayout(self)
        layout.addWidget(vertical)

        self._bridge = EventBridge(self._on_event, self)
        self._disconnect = queue.connect(self._bridge.listener)
        self.destroyed.connect(lambda *_: self._disconnect())
        if queue.context.params is not None:
            # A parameter's new value shows in the task names that use it.
            self._params_bridge = EventBridge(lambda _change: self._label_tree(), self)
            unlisten = queue.context.params.connect(self._params_bridge.listener)
            self.destroyed.connect(lambda *_: unlisten())
        self._label_tree()
        self._refresh()

    # -- the tree ------------------------------------------------------------------------
    def _build_tree(self) -> None:
        groups: dict[str, QTreeWidgetItem] = {}
        self._names: list[tuple[QTreeWidgetItem, str]] = []  # (item, its name with {param} placeholders)
        for index, entry in enumerate(self.queue.entries):
            parts = entry.path.split("/")
            parent = None
            for depth in range(1, len(parts)):
                key = "/".join(parts[:depth])
                if key not in groups:
                    item = QTreeWidgetItem([parts[depth - 1], ""])
                    (parent.addChild(item) if parent is not None else self.tree.addTopLevelItem(item))
                    groups[key] = item
                    self._names.append((item, parts[depth - 1]))
                parent = groups[key]
            leaf = QTreeWidgetItem([parts[-1], entry.status])
            leaf.setData(0, Qt.ItemDataRole.UserRole, index)
            (parent.addChild(leaf) if parent is not None else self.tree.addTopLevelItem(leaf))
            self.items[index] = leaf
            self._names.append((leaf, parts[-1]))
        self.tree.expandAll()

    def _label_tree(self) -> None:
        """Task names with the sequence's parameter values filled in."""
        params = self.queue.context.params
        values = params.values() if params is not None else {}
        for item, name in self._names:
            item.setText(0, fill_in(name, values))
        self.tree.resizeColumnToContents(0)

    def task_names(self) -> list[str]:
        """The tree's task names as shown, in queue order."""
        return [self.items[index].text(0) for index in sorted(self.items)]

    def _paint(self, index: int) -> None:
        entry, item = self.queue.entries[index], self.items[index]
        item.setText(1, entry.status)
        item.setForeground(1, QBrush(QColor(STATUS_COLORS.get(entry.status, "#000000"))))
        font = QFont()
        font.setBold(entry.status == "running")
        item.setFont(0, font)
        item.setBackground(0, QBrush(QColor("#d6eaf8")) if entry.status == "running" else QBrush())
        if entry.status == "running":
            self.tree.scrollToItem(item)  # the running task stays in view as the queue moves down the tree

    def _refresh(self) -> None:
        for index in self.items:
            self._paint(index)
        q = self.queue
        self.state.setText(f"{q.state}" + (f": {q.message}" if q.message else ""))
        running = q.running
        self.buttons["pause"].setEnabled(running)
        for name in ("continue", "step", "run_selected"):
            self.buttons[name].setEnabled(not running)
        prompt = q.prompt
        self.prompt.setText(prompt.message if prompt is not None else "")
        self.accept_button.setEnabled(prompt is not None and "accept" in prompt.choices)
        self.reject_button.setEnabled(prompt is not None and "reject" in prompt.choices)

    # -- events (UI thread) ----------------------------------------------------------------
    def _on_event(self, event: QueueEvent) -> None:
        if event.kind == "task_ended" and event.message.startswith("failed"):
            self.write(f"{event.path}: {event.message}", error=True)
        elif event.kind == "state" and event.state == "paused" and event.message:
            self.write(f"paused: {event.message}", error="failed" in event.message or "raised" in event.message)
        elif event.kind == "log":
            self.write(event.message)
        elif event.kind == "prompt":
            self.write(f"asks: {event.message}")
        self._refresh()

    def write(self, text: str, error: bool = False) -> None:
        color = STATUS_COLORS["failed"] if error else "#000000"
        self.log.append(f'<span style="color:{color}">{html.escape(text)}</span>')

    # -- controls ------------------------------------------------------------------------
    def _guard(self, action) -> None:
        try:
            action()
        except QueueError as e:
            self.write(str(e), error=True)

    def resume(self) -> None:
        self._guard(lambda: self.app.panel.start(self.queue.name))

    def step(self) -> None:
        self._guard(lambda: self.app.panel.start(self.queue.name, step=True))

    def pause(self) -> None:
        self._guard(self.queue.pause)

    def skip(self) -> None:
        self._guard(self.queue.skip)

    def run_selected(self) -> None:
        item = self.tree.currentItem()
        index = item.data(0, Qt.ItemDataRole.UserRole) if item is not None else None
        if index is None:
            self.write("select a task to run from", error=True)
            return
        self._guard(lambda: (self.queue.select(int(index)), self.app.panel.start(self.queue.name)))

    def answer(self, choice: str) -> None:
        prompt = self.queue.prompt
        if prompt is None:
            return
        self._guard(lambda: self.queue.answer(choice, by="operator", prompt_id=prompt.id))

    def run_macro(self, name: str) -> None:
        self._guard(lambda: self.app.macro_queue(self.queue.name, name).start())


class TaskPanel(QWidget):
    """The window: a tab per queue of ``app.panel``."""

    def __init__(self, app, parent: QWidget | None = None):
        super().__init__(parent)
        self.app = app
        self.setWindowTitle("drake-director: task panel")
        self.tabs = QTabWidget()
        layout = QVBoxLayout(self)
        layout.addWidget(self.tabs)
        self.queue_tabs: dict[str, QueueTab] = {}
        for queue in app.panel.queues.values():
            self.add_queue(queue)
        for action, keys in SHORTCUTS.items():
            shortcut = QShortcut(QKeySequence(keys), self)
            shortcut.activated.connect(lambda a=action: self._shortcut(a))

    def add_queue(self, queue: TaskQueue) -> QueueTab:
        tab = QueueTab(self.app, queue)
        self.queue_tabs[queue.name] = tab
        self.tabs.addTab(tab, queue.name)
        return tab

    def current(self) -> QueueTab | None:
        return self.tabs.currentWidget()

    def _shortcut(self, action: str) -> None:
        tab = self.current()
        if tab is None:
            return
        {"accept": lambda: tab.answer("accept"), "reject": lambda: tab.answer("reject"),
         "continue": tab.resume, "step": tab.step, "pause": tab.pause, "skip": tab.skip}[action]()
