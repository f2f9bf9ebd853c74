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
from typing import Callable, Hashable

from pydrake.geometry import Meshcat, MeshcatParams

from drake_director.ui.latest_queue import LatestQueue


class MeshcatHost:
    def __init__(self, port: int | None = None, host: str = "127.0.0.1"):
        self._jobs = LatestQueue()
        self._periodic: list[tuple[float, int, float, Callable]] = []
        self._periodic_lock = threading.Lock()
        self._counter = itertools.count()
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
        self._jobs.put((fn, args), key)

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
        with self._periodic_lock:
            heapq.heappush(self._periodic, (time.monotonic() + period, next(self._counter), period, fn))
        self.post(lambda: None)  # wakes the thread to schedule it

    def flush(self, timeout: float = 10.0) -> None:
        """Waits until every job posted before now has run."""
        self.call(lambda: None, timeout=timeout)

    def close(self) -> None:
        """Stops the jobs. Meshcat itself goes when the last drawing holding
        it is gone (it must die on its own thread)."""
        self._jobs.close()

    # -- the Meshcat thread --------------------------------------------------------------------
    def _run(self, port: int | None, host: str, ready: Future) -> None:
        try:
            meshcat = Meshcat(MeshcatParams(host=host, port=port))
        except BaseException as e:  # noqa: BLE001 - e.g. the port is taken: the caller hears it
            ready.set_exception(RuntimeError(f"Meshcat could not start on {host}:{port}: {e}"))
            return
        ready.set_result((meshcat, meshcat.web_url()))
        while not self._jobs.closed:
            with self._periodic_lock:
                wait = max(0.0, self._periodic[0][0] - time.monotonic()) if self._periodic else None
            jobs = self._jobs.take(timeout=wait)
            if self._jobs.closed:
                break
            due = []
            now = time.monotonic()
            with self._periodic_lock:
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


__all__ = ["MeshcatHost"]
