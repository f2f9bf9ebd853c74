"""The robot side and the planner in this process, on memq:// LCM, stepped
by the caller: for tools (screenshots, the UI benchmark) and notebooks that
want the whole loop without processes or a network namespace.

``system.app`` is an App on the same handle; ``advance(seconds)`` runs the
sim and delivers every message (the planner answers on its own thread).
"""

from __future__ import annotations

import threading

from pydrake.systems.analysis import Simulator

from drake_director.lcm_handle import handle_pending, make_lcm
from drake_director.scenario import load_scenario


class InProcessSystem:
    def __init__(self, scenario: str = "valve", *, base: str = "floating", sensors: bool = False,
                 planner: bool = True, app_kwargs: dict | None = None):
        from drake_director.core.app import App
        from drake_director.planning.service import PlannerService
        from drake_director.sim.builder import build_sim

        self.lcm = make_lcm("memq://")
        self.scenario = load_scenario(scenario, base=base)
        self.sim = build_sim(self.scenario, self.lcm, sensors=sensors)
        self.robot = self.sim.robot
        self.simulator = Simulator(self.sim.diagram)
        self.simulator.Initialize()
        self.app = App(self.robot, self.lcm, pump=False, **(app_kwargs or {}))
        self._stop = threading.Event()
        self.planner = None
        self._planner_thread = None
        if planner:
            self.planner = PlannerService(self.robot, self.lcm)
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
            handle_pending(self.lcm)
            self.app.sync.process_pending()

    def close(self) -> None:
        self._stop.set()
        if self._planner_thread is not None:
            self._planner_thread.join(timeout=10)
        self.app.close()


__all__ = ["InProcessSystem"]
