"""Core events onto the Qt thread.

The core calls its listeners on whatever thread changed it (the task loop,
the LCM pump, a script). Widgets may only be touched on the UI thread, so a
listener here only emits a queued signal; the slot runs on the UI thread.
"""

from __future__ import annotations

from typing import Any, Callable

from PySide6.QtCore import QObject, Qt, Signal


class EventBridge(QObject):
    """``bridge.listener`` goes to the core; ``handler`` runs on the UI thread."""

    event = Signal(object)

    def __init__(self, handler: Callable[[Any], None], parent: QObject | None = None):
        super().__init__(parent)
        self.event.connect(handler, Qt.ConnectionType.QueuedConnection)

    def listener(self, *args: Any) -> None:
        self.event.emit(args[0] if len(args) == 1 else args)
