"""The core App on an in-process sim and planner (one memq:// handle), stepped
by the test: the whole operator loop without processes."""

from __future__ import annotations

import threading
import time

from drake_director.core.app import App
from drake_director.core.task_queue import TaskQueue
from drake_director.planning.service import PlannerService
from sim_helpers import InProcessSim


class CoreRig:
    def __init__(self, scenario: str = "empty", base: str = "floating", sensors: bool = False):
        self.sim = InProcessSim(scenario=scenario, base=base, sensors=sensors)
        self.robot = self.sim.sim.robot
        # The sim's LCM pump dispatches the shared handle for everyone.
        self.app = App(self.robot, self.sim.lcm, pump=False)
        self.service = PlannerService(self.robot, self.sim.lcm)
        self._stop = threading.Event()
        self._planner = threading.Thread(target=self.service.answer_requests, args=(self._stop,), daemon=True)
        self._planner.start()
        self.sim.advance(0.3)

    def step(self, seconds: float = 0.02) -> None:
        self.sim.advance(seconds)
        self.app.sync.process_pending()

    def answer(self, future, wall_limit: float = 120.0):
        """A planner future's result, stepping the sim (whose pump delivers it)."""
        deadline = time.monotonic() + wall_limit
        while not future.done():
            assert time.monotonic() < deadline, "no planner answer"
            self.step()
        return future.result()

    def run(self, queue: TaskQueue, sim_limit: float = 60.0, wall_limit: float = 240.0) -> str:
        """Starts (or continues) the queue and steps the sim until it stops."""
        queue.start()
        t_end = self.sim.simulator.get_context().get_time() + sim_limit
        deadline = time.monotonic() + wall_limit
        while queue.state == "running":
            assert self.sim.simulator.get_context().get_time() < t_end, "queue still running (sim time)"
            assert time.monotonic() < deadline, "queue still running (wall time)"
            self.step()
        return queue.state

    def close(self) -> None:
        self._stop.set()
        self._planner.join(timeout=10)
        self.app.close()
