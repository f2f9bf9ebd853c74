"""An LCM log of a run, in lcm-logger's format (lcm.EventLog), written from
an App's LCM handle: every message on every channel, with its receive time,
so a run can be replayed and inspected with LCM's own tools (lcm-logplayer,
lcm-spy) as well as ours.

Messages are queued by the LCM thread and written by a thread of the
log's own, so a slow disk never holds up the pump.
"""

from __future__ import annotations

import queue
import threading
import time
from pathlib import Path

import lcm


class RunLog:
    """``RunLog(handle, path)`` logs until ``close()``; ``channels`` is a
    regular expression of the channels to keep (default: all). ``clock``
    stamps the events (seconds; default the wall clock, a headless run's
    the robot's time)."""

    def __init__(self, handle: lcm.LCM, path: str | Path, channels: str = ".*", clock=time.time):
        self._clock = clock
        self.path = Path(path)
        self._log = lcm.EventLog(str(self.path), "w", overwrite=True)
        self._queue: queue.Queue = queue.Queue()
        self._handle = handle
        self._subscription = handle.subscribe(channels, self._on_message)
        self.count = 0
        self._writer = threading.Thread(target=self._write, name="run log", daemon=True)
        self._writer.start()

    def _on_message(self, channel: str, data: bytes) -> None:
        self._queue.put((int(self._clock() * 1e6), channel, data))

    def _write(self) -> None:
        while True:
            item = self._queue.get()
            if item is None:
                return
            utime, channel, data = item
            self._log.write_event(utime, channel, data)
            self.count += 1

    def close(self) -> Path:
        """Stops logging and closes the file (everything received is written)."""
        self._handle.unsubscribe(self._subscription)
        self._queue.put(None)
        self._writer.join(timeout=30)
        self._log.close()
        return self.path


def read_log(path: str | Path) -> list[tuple[int, str, bytes]]:
    """The events of an lcm-logger file: (utime, channel, data)."""
    log = lcm.EventLog(str(path), "r")
    try:
        return [(event.timestamp, event.channel, event.data) for event in log]
    finally:
        log.close()


__all__ = ["RunLog", "read_log"]
