"""Counting what a process refuses, per LCM channel.

Every process here takes messages from processes it cannot trust to be
well (another host, a replayed log, a buggy peer). A handler that meets
bytes that do not decode, or a message that makes no sense, must refuse it
and go on: the LCM thread (or the sim's pump) never dies, and the process
reports how many it refused on each channel and why the last one was, so
the operator sees a sick peer instead of a frozen robot.

``subscribe(handle, channel, handler, refusals=...)`` (lcm_handle.py) runs
each handler under ``Refusals.guard``. A handler says why it refuses with
``raise Refused("...")``; any other exception is counted as undecodable.
"""

from __future__ import annotations

import logging
import threading
from dataclasses import dataclass
from typing import Callable

_log = logging.getLogger(__name__)

LOG_EVERY = 100
"""Refusals on one channel are logged the first time and every this many after (a storm must not flood the log)."""


class Refused(ValueError):
    """A message that decodes but is refused; the text says why (for the operator)."""


@dataclass(frozen=True)
class ChannelRefusals:
    """One channel's refusals so far."""

    channel: str
    count: int
    last_reason: str


class Refusals:
    """Per channel: how many messages were refused and why the last was.
    Thread-safe: handlers run on LCM threads, readers on others."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._counts: dict[str, int] = {}
        self._reasons: dict[str, str] = {}

    def refuse(self, channel: str, reason: str) -> None:
        """Counts one refused message on ``channel``."""
        with self._lock:
            count = self._counts.get(channel, 0) + 1
            self._counts[channel] = count
            self._reasons[channel] = reason
        if count % LOG_EVERY == 1:
            _log.warning("refused a message on %s (%d so far): %s", channel, count, reason)

    def count(self, channel: str | None = None) -> int:
        """Refusals on ``channel`` (None: on every channel)."""
        with self._lock:
            return sum(self._counts.values()) if channel is None else self._counts.get(channel, 0)

    def snapshot(self) -> list[ChannelRefusals]:
        """Every channel with a refusal, by name."""
        with self._lock:
            return [ChannelRefusals(c, self._counts[c], self._reasons[c]) for c in sorted(self._counts)]

    def guard(self, channel: str, handler: Callable[[bytes], None]) -> Callable[[bytes], None]:
        """``handler`` that counts, instead of raising, whatever it refuses."""

        def guarded(data: bytes) -> None:
            try:
                handler(data)
            except Refused as e:
                self.refuse(channel, str(e))
            except Exception as e:  # noqa: BLE001 - whatever the bytes break is a refusal, never a dead thread
                self.refuse(channel, f"undecodable ({type(e).__name__}: {e})")

        return guarded


__all__ = ["ChannelRefusals", "Refusals", "Refused"]
