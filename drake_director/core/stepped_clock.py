"""A clock that a stepping loop moves on (the robot's time in a headless,
lock-step run), and waits on it that wake when it passes their time.

Task queues poll the wall clock for their sleeps and timeouts; on a stepped
clock a poll would wake at some wall moment, one sim step or another, and
the same run would not repeat. Here a wait registers its deadline and the
stepper, after each step, wakes exactly the waits that came due.
"""

from __future__ import annotations

import asyncio
import threading
from typing import Callable


class SteppedClock:
    """``clock()`` is the time; ``await clock.wait_until(t)`` on the task loop;
    the stepper calls ``advanced(loop)`` after moving the time on."""

    def __init__(self, now: Callable[[], float]):
        self._now = now
        self._lock = threading.Lock()
        self._waiters: list[tuple[float, asyncio.Future]] = []

    def __call__(self) -> float:
        return self._now()

    async def wait_until(self, deadline: float) -> None:
        if self._now() >= deadline:
            return
        future = asyncio.get_running_loop().create_future()
        with self._lock:
            self._waiters.append((deadline, future))
        await future

    async def next_step(self) -> None:
        """Until the stepper has moved the time on at least once."""
        await self.wait_until(self._now() + 1e-9)

    def advanced(self, loop: asyncio.AbstractEventLoop) -> int:
        """Wakes the waits due by now (from the stepper's thread); how many."""
        now = self._now()
        with self._lock:
            due = [f for t, f in self._waiters if t <= now]
            self._waiters = [(t, f) for t, f in self._waiters if t > now]
        for future in due:
            loop.call_soon_threadsafe(_wake, future)
        return len(due)


def _wake(future: asyncio.Future) -> None:
    if not future.done():
        future.set_result(None)


__all__ = ["SteppedClock"]
