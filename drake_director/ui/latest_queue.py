"""A queue for drawing streams: items come out in the order they went in,
and an item put under a key replaces one still queued under that key, so
a fast stream (robot states, a dragged goal) delivers only its newest value
to a slower consumer. Shared by the Meshcat thread and the pipe to the 3D
view process."""

from __future__ import annotations

import itertools
import threading
from typing import Any, Hashable


class LatestQueue:
    def __init__(self):
        self._items: dict[Hashable, Any] = {}
        self._order: list[Hashable] = []
        self._cv = threading.Condition()
        self._ids = itertools.count()
        self.closed = False

    def put(self, item: Any, key: Hashable | None = None) -> bool:
        """Queues ``item``; False (and nothing queued) once closed."""
        with self._cv:
            if self.closed:
                return False
            slot = key if key is not None else ("item", next(self._ids))
            if slot not in self._items:
                self._order.append(slot)
            self._items[slot] = item
            self._cv.notify()
            return True

    def take(self, timeout: float | None = None) -> list[Any]:
        """Everything queued, in order; waits up to ``timeout`` (None: until
        something comes or the queue closes). [] on timeout, or closed and empty."""
        with self._cv:
            if not self._order and not self.closed:
                self._cv.wait(timeout=timeout)
            items = [self._items.pop(slot) for slot in self._order]
            self._order.clear()
            return items

    def close(self) -> None:
        """No more puts; what is queued can still be taken."""
        with self._cv:
            self.closed = True
            self._cv.notify_all()


__all__ = ["LatestQueue"]
