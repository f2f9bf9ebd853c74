"""The Python console dock: the app object (and the window) in its
namespace, so anything the UI does can be typed, as in Director.

Lines run on the UI thread, as typed; the core's own calls return at once
(plans and fits come back as futures), so a console line does not stall
the UI unless the operator asks it to wait.
"""

from __future__ import annotations

import code
import contextlib
import io
import sys
import traceback

from PySide6.QtCore import Qt
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import QLineEdit, QPlainTextEdit, QVBoxLayout, QWidget


class _Interpreter(code.InteractiveInterpreter):
    """Tracebacks go to the console pane, whatever sys.excepthook is."""

    def showtraceback(self) -> None:
        kind, value, tb = sys.exc_info()
        self.write("".join(traceback.format_exception(kind, value, tb.tb_next if tb else None)))

    def showsyntaxerror(self, filename=None, **kwargs) -> None:
        self.write("".join(traceback.format_exception_only(*sys.exc_info()[:2])))


class _Input(QLineEdit):
    def __init__(self, console: "Console"):
        super().__init__()
        self.console = console

    def keyPressEvent(self, event: QKeyEvent) -> None:
        if event.key() == Qt.Key.Key_Up:
            self.console.history_step(-1)
        elif event.key() == Qt.Key.Key_Down:
            self.console.history_step(1)
        else:
            super().keyPressEvent(event)


class Console(QWidget):
    def __init__(self, namespace: dict, parent: QWidget | None = None):
        super().__init__(parent)
        self.interpreter = _Interpreter(namespace)
        self.namespace = namespace
        self.output = QPlainTextEdit()
        self.output.setReadOnly(True)
        self.output.setMaximumBlockCount(5000)
        self.input = _Input(self)
        self.input.setPlaceholderText(">>> app.  (names: " + ", ".join(sorted(namespace)) + ")")
        self.input.returnPressed.connect(lambda: self.run(self.input.text()))
        self.history: list[str] = []
        self._history_at = 0
        self._buffer: list[str] = []
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.output, 1)
        layout.addWidget(self.input)

    def run(self, line: str) -> bool:
        """Runs one line (a block continues while more input is needed);
        returns whether more is needed. Output and tracebacks go to the pane."""
        self.input.clear()
        if line.strip():
            self.history.append(line)
        self._history_at = len(self.history)
        self.output.appendPlainText(("... " if self._buffer else ">>> ") + line)
        self._buffer.append(line)
        out = io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
            more = self.interpreter.runsource("\n".join(self._buffer), "<console>")
        if not more:
            self._buffer = []
        text = out.getvalue().rstrip("\n")
        if text:
            self.output.appendPlainText(text)
        return more

    def history_step(self, step: int) -> None:
        if not self.history:
            return
        self._history_at = min(max(self._history_at + step, 0), len(self.history))
        self.input.setText(self.history[self._history_at] if self._history_at < len(self.history) else "")


__all__ = ["Console"]
