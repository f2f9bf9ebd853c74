"""An LCM log of a run, in lcm-logger's format (lcm.EventLog), written from
an App's LCM handle: every message on every channel, with its receive time,
so a run can be replayed and inspected with LCM's own tools (lcm-logplayer,
lcm-spy) as well as ours.

Messages are queued by the LCM thread and written by a thread of the
log's own, so a slow disk never holds up the pump. The queue is bounded
(a stuck disk must not eat the memory): when it is full, messages are
dropped and counted. A failed write (disk full) ends the writing, never
the thread: the error is kept and logged once, and what comes after is
counted as dropped. ``problem`` says what the log is missing.

The events are written here, not with ``lcm.EventLog.write_event``,
which holds the interpreter's lock while it writes: on a slow disk every
thread of the process would wait for it.
"""

from __future__ import annotations

import logging
import queue
import struct
import threading
import time
from pathlib import Path

import lcm

from drake_director.comms.lcm_handle import QUEUE_CAPACITY

MAX_QUEUED = 10_000
"""Messages waiting for the disk before new ones are dropped (seconds of a run's traffic)."""

_SYNC = 0xEDA1DA01  # lcm-logger's event header: sync word, event number, utime, channel and data lengths
_HEADER = struct.Struct(">IqqII")
_log = logging.getLogger(__name__)


class RunLog:
    """``RunLog(handle, path)`` logs until ``close()``; ``channels`` is a
    regular expression of the channels to keep (default: all). ``clock``
    stamps the events (seconds; default the wall clock, a headless run's
    the robot's time). ``count``: events written; ``dropped``: messages
    not written (queue full, or after a failed write); ``error``: the
    failed write's error."""

    def __init__(self, handle: lcm.LCM, path: str | Path, channels: str = ".*", clock=time.time,
                 max_queued: int = MAX_QUEUED):
        self._clock = clock
        self.path = Path(path)
        self._file = open(self.path, "wb")
        self._queue: queue.Queue = queue.Queue(maxsize=max_queued)
        self._stop = threading.Event()
        self.count = 0
        self._full_drops = 0  # counted on the LCM thread
        self._failed_drops = 0  # counted on the writer's
        self.error: OSError | None = None
        self._stuck = False
        self._handle = handle
        self._subscription = handle.subscribe(channels, self._on_message)
        self._subscription.set_queue_capacity(QUEUE_CAPACITY)  # a burst must not be lost before it is queued here
        self._writer = threading.Thread(target=self._write, name="run log", daemon=True)
        self._writer.start()

    def _on_message(self, channel: str, data: bytes) -> None:
        try:
            self._queue.put_nowait((int(self._clock() * 1e6), channel, data))
        except queue.Full:
            if self._full_drops == 0:
                _log.warning("run log %s: the disk is not keeping up; %d messages are waiting, newer ones are "
                             "dropped (and counted)", self.path, self._queue.maxsize)
            self._full_drops += 1

    def _write(self) -> None:
        while True:
            try:
                item = self._queue.get(timeout=0.1)
            except queue.Empty:
                if self._stop.is_set():
                    return
                continue
            if item is None:
                return
            if self.error is not None:
                self._failed_drops += 1
                continue
            utime, channel, data = item
            name = channel.encode()
            try:
                self._file.write(_HEADER.pack(_SYNC, self.count, utime, len(name), len(data)) + name + data)
            except OSError as error:
                self._fail(error)
                self._failed_drops += 1
                continue
            self.count += 1

    def _fail(self, error: OSError) -> None:
        if self.error is None:
            _log.error("run log %s: cannot write (%s); the run goes on, the log stops here", self.path, error)
            self.error = error

    @property
    def dropped(self) -> int:
        return self._full_drops + self._failed_drops

    @property
    def problem(self) -> str | None:
        """What the log is missing, in a line for the operator (None: nothing)."""
        parts = []
        if self.error is not None:
            parts.append(f"writing failed ({self.error}); free space or pick another --out for the next run")
        if self._stuck:
            parts.append("the writer was still blocked on the disk at close")
        if self.dropped:
            parts.append(f"{self.dropped} messages dropped")
        return f"run log {self.path}: {'; '.join(parts)}" if parts else None

    def close(self, timeout: float = 30.0) -> Path:
        """Stops logging and closes the file: everything received is written,
        unless ``problem`` says otherwise (never blocks past ``timeout``)."""
        self._handle.unsubscribe(self._subscription)
        self._stop.set()
        try:
            self._queue.put_nowait(None)
        except queue.Full:
            pass  # the writer ends once it has drained the queue
        self._writer.join(timeout)
        if self._writer.is_alive():
            self._stuck = True
            _log.error("run log %s: the writer is still blocked on the disk after %g s", self.path, timeout)
            return self.path
        try:
            self._file.close()
        except OSError as error:  # the last buffered events could not be flushed
            self._fail(error)
        return self.path


def read_log(path: str | Path) -> list[tuple[int, str, bytes]]:
    """The events of an lcm-logger file: (utime, channel, data)."""
    log = lcm.EventLog(str(path), "r")
    try:
        return [(event.timestamp, event.channel, event.data) for event in log]
    finally:
        log.close()


__all__ = ["MAX_QUEUED", "RunLog", "read_log"]
