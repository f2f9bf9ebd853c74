"""Long work off the UI thread, with progress and cancel.

A job is a function that runs on a worker thread and takes a
``threading.Event`` it may poll to stop early; the status bar shows it as a
busy bar with a Cancel button. Cancelling sets the event and drops the
result (a fit or plan that finishes after Cancel changes nothing); the
done callback runs on the UI thread.
"""

from __future__ import annotations

import threading
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any, Callable

from PySide6.QtWidgets import QHBoxLayout, QLabel, QProgressBar, QPushButton, QWidget

from drake_director.ui.qt_bridge import EventBridge


@dataclass
class Job:
    name: str
    cancel: threading.Event = field(default_factory=threading.Event)
    future: Future | None = None

    @property
    def cancelled(self) -> bool:
        return self.cancel.is_set()


class JobsWidget(QWidget):
    """The status bar's corner: what runs, a busy bar, Cancel."""

    def __init__(self, parent: QWidget | None = None, workers: int = 2):
        super().__init__(parent)
        self._pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="ui job")
        self.jobs: list[Job] = []
        self.label = QLabel("")
        self.bar = QProgressBar()
        self.bar.setRange(0, 0)  # busy
        self.bar.setMaximumWidth(120)
        self.cancel_button = QPushButton("Cancel")
        self.cancel_button.clicked.connect(self.cancel_all)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        for w in (self.label, self.bar, self.cancel_button):
            layout.addWidget(w)
        self._bridge = EventBridge(self._finished, self)
        self._refresh()

    def start(self, name: str, work: Callable[[threading.Event], Any],
              done: Callable[[Any, BaseException | None], None]) -> Job:
        """Runs work(cancel_event) on a worker; done(result, error) on the UI
        thread unless the job was cancelled."""
        job = Job(name)
        job.future = self._pool.submit(work, job.cancel)
        job.future.add_done_callback(lambda f: self._bridge.listener((job, done)))
        self.jobs.append(job)
        self._refresh()
        return job

    def _finished(self, event) -> None:
        job, done = event
        if job in self.jobs:
            self.jobs.remove(job)
        self._refresh()
        if job.cancelled:
            return
        error = job.future.exception()
        done(None if error is not None else job.future.result(), error)

    def cancel_all(self) -> None:
        for job in self.jobs:
            job.cancel.set()
        self.jobs.clear()
        self._refresh()

    def _refresh(self) -> None:
        busy = bool(self.jobs)
        self.label.setText(", ".join(j.name for j in self.jobs) + "..." if busy else "")
        self.bar.setVisible(busy)
        self.cancel_button.setVisible(busy)

    def close_pool(self) -> None:
        self.cancel_all()
        self._pool.shutdown(wait=False, cancel_futures=True)


__all__ = ["Job", "JobsWidget"]
