"""The robot side and the planner in this process, on memq:// LCM, stepped
by the caller: for tools (screenshots, the UI benchmark) and notebooks that
want the whole loop without processes or a network namespace.

``system.app`` is an App on the same handle; ``advance(seconds)`` runs the
sim and delivers every message. The planner answers on its own thread, or,
with ``lockstep``, between sim steps: the robot's time then stands still
while the planner and the fits (``app.busy``) work, and the task queues run
on the robot's time, so a scripted run repeats step for step.
"""

from __future__ import annotations

import threading
import time

from pydrake.systems.analysis import Simulator

from drake_director.lcm_handle import handle_pending, make_lcm
from drake_director.scenario import Scenario, load_scenario


class InProcessSystem:
    def __init__(self, scenario="valve", *, base: str = "floating", sensors: bool = False,
                 planner: bool = True, app_kwargs: dict | None = None, lockstep: bool = False):
        """``scenario``: a name, a file or a Scenario (e.g. a randomized valve trial)."""
        from drake_director.core.app import App
        from drake_director.planning.service import PlannerService
        from drake_director.sim.builder import build_sim

        self.lcm = make_lcm("memq://")
        self.scenario = scenario if isinstance(scenario, Scenario) else load_scenario(scenario, base=base)
        self.sim = build_sim(self.scenario, self.lcm, sensors=sensors)
        self.robot = self.sim.robot
        self.simulator = Simulator(self.sim.diagram)
        self.simulator.Initialize()
        self.app = App(self.robot, self.lcm, pump=False, **(app_kwargs or {}))
        self._stop = threading.Event()
        self.lockstep = lockstep
        self.planner = None
        self._planner_thread = None
        if lockstep:
            self.app.clock = lambda: self.simulator.get_context().get_time()
        if planner:
            self.planner = PlannerService(self.robot, self.lcm)
        if planner and not lockstep:
            self._planner_thread = threading.Thread(target=self.planner._work, args=(self._stop,),
                                                    name="planner", daemon=True)
            self._planner_thread.start()

    @property
    def time(self) -> float:
        return self.simulator.get_context().get_time()

    def advance(self, seconds: float, step: float = 0.02) -> None:
        """Runs the sim ``seconds`` further, delivering messages every ``step``."""
        end = self.time + seconds
        while self.time < end - 1e-9:
            self.simulator.AdvanceTo(min(end, self.time + step))
            if self.lockstep:
                self.settle()
            else:
                handle_pending(self.lcm)
                self.app.sync.process_pending()

    def settle(self, rounds: int = 3) -> None:
        """Lockstep: delivers messages, answers every planner request, waits
        out the fits and lets the task loop run what became ready, until
        nothing more happens without the robot's time moving on."""
        while True:
            handle_pending(self.lcm)
            self.app.sync.process_pending()
            answered = 0
            while self.planner is not None and self.planner.process_one(0.0):
                answered += 1
            handle_pending(self.lcm)
            for _ in range(rounds):  # each round lets woken tasks take one more step
                self.app.task_loop.call(lambda: None)
            if self.app.busy.count:
                time.sleep(0.001)
                continue
            if not answered and (self.planner is None or self.planner.pending == 0):
                return

    def close(self) -> None:
        self._stop.set()
        if self._planner_thread is not None:
            self._planner_thread.join(timeout=10)
        self.app.close()


__all__ = ["InProcessSystem"]
