"""Drake's Meshcat on a thread of its own.

Meshcat accepts calls only from the thread that made it, while the object
model, the robot link and the teleop change on the LCM, task and drag
threads. So one thread owns Meshcat and runs every drawing job in order:
``post`` queues a job from any thread (a keyed job replaces a queued one
with the same key, so a fast stream draws only its newest value), ``call``
waits for a result, ``every`` runs a job periodically (state drawing,
slider polling). The UI thread only posts and never waits. Use ``host.meshcat`` only inside
jobs: Meshcat refuses (exits the process) on any other thread.
"""

from __future__ import annotations

import gc
import heapq
import sys
import itertools
import threading
import time
from concurrent.futures import Future
from typing import Any, Callable, Hashable

from pydrake.geometry import Meshcat, MeshcatParams


class MeshcatHost:
    def __init__(self, port: int | None = None, host: str = "127.0.0.1"):
        self._jobs: dict[Any, tuple[Callable, tuple]] = {}
        self._order: list[Any] = []
        self._periodic: list[tuple[float, int, float, Callable]] = []
        self._counter = itertools.count()
        self._cv = threading.Condition()
        self._closed = False
        self.errors: list[str] = []
        ready: Future = Future()
        self._thread = threading.Thread(target=self._run, args=(port, host, ready), name="meshcat", daemon=True)
        self._thread.start()
        self.meshcat: Meshcat
        self.meshcat, self.url = ready.result(timeout=30)
        self.port = int(self.url.rsplit(":", 1)[1].split("/")[0])

    # -- from any thread ---------------------------------------------------------------------
    def post(self, fn: Callable, *args, key: Hashable | None = None) -> None:
        """Runs fn(*args) on the Meshcat thread, in order; with ``key``, a job
        still queued under the same key is replaced by this one."""
        with self._cv:
            if self._closed:
                return
            slot = key if key is not None else ("job", next(self._counter))
            if slot not in self._jobs:
                self._order.append(slot)
            self._jobs[slot] = (fn, args)
            self._cv.notify()

    def call(self, fn: Callable, *args, timeout: float = 30.0):
        """fn(*args) on the Meshcat thread; waits for and returns its result."""
        if threading.current_thread() is self._thread:
            return fn(*args)
        future: Future = Future()

        def job():
            try:
                future.set_result(fn(*args))
            except BaseException as e:  # noqa: BLE001 - handed to the caller
                future.set_exception(e)
        self.post(job)
        return future.result(timeout=timeout)

    def every(self, period: float, fn: Callable[[], None]) -> None:
        """Runs fn on the Meshcat thread every ``period`` seconds."""
        with self._cv:
            heapq.heappush(self._periodic, (time.monotonic() + period, next(self._counter), period, fn))
            self._cv.notify()

    def flush(self, timeout: float = 10.0) -> None:
        """Waits until every job posted before now has run."""
        self.call(lambda: None, timeout=timeout)

    def close(self) -> None:
        """Stops the jobs. Meshcat itself goes when the last drawing holding
        it is gone (it must die on its own thread)."""
        with self._cv:
            self._closed = True
            self._cv.notify()

    # -- the Meshcat thread --------------------------------------------------------------------
    def _run(self, port: int | None, host: str, ready: Future) -> None:
        try:
            meshcat = Meshcat(MeshcatParams(host=host, port=port))
        except BaseException as e:  # noqa: BLE001 - e.g. the port is taken: the caller hears it
            ready.set_exception(RuntimeError(f"Meshcat could not start on {host}:{port}: {e}"))
            return
        ready.set_result((meshcat, meshcat.web_url()))
        while True:
            with self._cv:
                while not self._closed and not self._order and not self._due():
                    wait = self._periodic[0][0] - time.monotonic() if self._periodic else None
                    self._cv.wait(timeout=wait)
                if self._closed:
                    break
                jobs = [self._jobs.pop(slot) for slot in self._order]
                self._order.clear()
                due = []
                now = time.monotonic()
                while self._periodic and self._periodic[0][0] <= now:
                    _, n, period, fn = heapq.heappop(self._periodic)
                    due.append(fn)
                    heapq.heappush(self._periodic, (now + period, n, period, fn))
            for fn, args in jobs + [(fn, ()) for fn in due]:
                try:
                    fn(*args)
                except Exception as e:  # noqa: BLE001 - one bad drawing must not stop the others
                    self.errors.append(f"{getattr(fn, '__qualname__', fn)}: {e}")
                    del self.errors[:-50]
        # Meshcat must also be destroyed on this thread: wait until nobody else
        # holds it (drawings, the scene, the caller), then let it go here.
        del ready
        self.meshcat = None
        polls = 0
        while sys.getrefcount(meshcat) > 2:
            polls += 1
            if polls % 20 == 0:
                gc.collect()
            time.sleep(0.1)
        del meshcat

    def _due(self) -> bool:
        return bool(self._periodic) and self._periodic[0][0] <= time.monotonic()


__all__ = ["MeshcatHost"]
