"""The robot side, the planner and an App in this process, on memq:// LCM,
stepped by the caller: the one in-process rig for tests, tools
(screenshots, benchmarks) and notebooks that want the whole loop, or a part
of it, without processes or a network namespace.

``InProcessSystem(scenario)`` is the whole loop; ``InProcessSystem.sim_only``
the robot side alone (its controller in a process of its own, as
``drake-director sim`` runs it). ``advance(seconds)`` runs the sim and
delivers every message; ``messages`` keeps what the robot published. The
planner answers on its own thread, or, with ``lockstep``, between sim steps:
the robot's time then stands still while the planner and the fits
(``app.busy``) work, and the task queues run on the robot's time, so a
scripted run repeats step for step.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass
from typing import Any, Iterable, Sequence

import numpy as np
from pydrake.systems.analysis import Simulator

from drake_director.comms.lcm_handle import Collector, handle_pending, make_lcm
from drake_director.comms.lcmtypes import (footstep_plan_t, gripper_command_t, joint_command_t, joint_trajectory_t, plan_status_t,
                                           robot_state_t, robot_stop_t, sim_status_t)
from drake_director.config.paths import DEMO_SCENARIO
from drake_director.config.scenario import Scenario, load_scenario
from drake_director.core.clock import SteppedClock


@dataclass
class RobotMessages:
    """What the robot side published, decoded: ``states`` (None when not
    recorded: decoding each state in the sim's thread costs a benchmark
    time the robot does not spend), ``sim_status`` and ``plan_status``."""

    states: Collector | None
    sim_status: Collector
    plan_status: Collector


class InProcessSystem:
    def __init__(self, scenario: str | Scenario = DEMO_SCENARIO, *, base: str = "floating", sensors: bool = False,
                 pushes: bool = False, planner: bool = True, app: bool = True, app_kwargs: dict | None = None,
                 lockstep: bool = False, controller_process: bool = False, record_states: bool = True):
        """``scenario``: a name, a file or a Scenario (e.g. a randomized
        trial). ``controller_process``: the balance controller in a process
        of its own (the sim's speed); by default it stays here, since the
        app's and the planner's threads share the GIL with the sim's, and a
        sim waiting for a controller process would hold it from them.
        ``app``: an App on the same handle, with the perception fits."""
        from drake_director.sim.builder import build_sim

        self.lcm = make_lcm("memq://")
        self.scenario = scenario if isinstance(scenario, Scenario) else load_scenario(scenario, base=base)
        self.sim = build_sim(self.scenario, self.lcm, pushes=pushes, sensors=sensors,
                             controller_process=controller_process)
        self.robot = self.sim.robot
        channels = self.robot.channels
        self.messages = RobotMessages(Collector(self.lcm, channels.state, robot_state_t) if record_states else None,
                                      Collector(self.lcm, channels.sim_status, sim_status_t),
                                      Collector(self.lcm, channels.plan_status, plan_status_t))
        self.simulator = Simulator(self.sim.diagram)
        self.simulator.Initialize()
        self.lockstep = lockstep
        self.clock = SteppedClock(lambda: self.simulator.get_context().get_time()) if lockstep else None
        self.app = None
        if app:
            from drake_director.app.compose import operator_app
            self.app = operator_app(self.robot, self.lcm, pump=False, clock=self.clock, **(app_kwargs or {}))
        self._stop = threading.Event()
        self.planner = None
        self._planner_thread = None
        if planner:
            from drake_director.planning.service import PlannerService
            self.planner = PlannerService(self.robot, self.lcm)
        if planner and not lockstep:
            self._planner_thread = threading.Thread(target=self.planner.answer_requests, args=(self._stop,),
                                                    name="planner", daemon=True)
            self._planner_thread.start()

    @classmethod
    def sim_only(cls, scenario: str | Scenario = DEMO_SCENARIO, *, base: str = "harnessed",
                 controller_process: bool = True, **kwargs: Any) -> "InProcessSystem":
        """The robot side alone, as ``drake-director sim`` runs it."""
        return cls(scenario, base=base, planner=False, app=False, controller_process=controller_process, **kwargs)

    # -- time ------------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return self.simulator.get_context().get_time()

    def advance(self, seconds: float, step: float = 0.02) -> None:
        """Runs the sim ``seconds`` further, delivering messages every ``step``.
        Lockstep: what the caller set going (a queue started, a prompt
        answered) first runs out at the present time, before time moves on."""
        if self.lockstep:
            self.settle()
        end = self.time + seconds
        while self.time < end - 1e-9:
            self.simulator.AdvanceTo(min(end, self.time + step))
            if self.lockstep:
                self.settle()
            else:
                self.deliver()

    def deliver(self) -> None:
        """Dispatches the messages received and flushes the App's sync."""
        handle_pending(self.lcm)
        if self.app is not None:
            self.app.sync.process_pending()

    def settle(self) -> None:
        """Lockstep: delivers messages, answers every planner request, wakes
        the task waits that came due, waits out the fits and lets the task
        loop run until nothing more happens without the robot's time
        moving on."""
        self.clock.advanced(self.app.task_loop.loop)
        while True:
            moved = handle_pending(self.lcm)
            self.app.sync.process_pending()
            while self.planner is not None and self.planner.process_one(0.0):
                moved += 1
            moved += handle_pending(self.lcm)
            moved += self.app.task_loop.run_until_idle()
            if self.app.busy.count:
                time.sleep(0.001)
                continue
            if not moved and (self.planner is None or self.planner.pending == 0):
                return

    def result(self, future, wall_limit: float = 120.0, step: float = 0.02):
        """A future's result (a planner answer), stepping the sim until it comes."""
        deadline = time.monotonic() + wall_limit
        while not future.done():
            if time.monotonic() > deadline:
                raise TimeoutError(f"no answer within {wall_limit:g} wall seconds")
            self.advance(step, step)
        return future.result()

    def run(self, queue, sim_limit: float = 60.0, wall_limit: float = 240.0) -> str:
        """Starts (or continues) a task queue and steps the sim until it stops;
        its state then. Raises TimeoutError when it is still running after
        ``sim_limit`` robot seconds or ``wall_limit`` wall seconds."""
        queue.start()
        t_end = self.time + sim_limit
        deadline = time.monotonic() + wall_limit
        while queue.state == "running":
            if self.time > t_end or time.monotonic() > deadline:
                raise TimeoutError(f"queue '{queue.name}' still running after {self.time - t_end + sim_limit:.1f} "
                                   f"robot seconds: {queue.message}")
            self.advance(0.02)
        return queue.state

    def wait_for_plan(self, plan_id: int, timeout: float) -> plan_status_t | None:
        """Advances until plan ``plan_id`` leaves EXECUTING, or ``timeout``
        robot seconds; the last plan status."""
        for _ in range(int(timeout / 0.1)):
            self.advance(0.1)
            status = self.messages.plan_status.last
            if status is not None and status.plan_id == plan_id and status.status != plan_status_t.EXECUTING:
                return status
        return self.messages.plan_status.last

    # -- commands, as the operator side sends them ----------------------------------------------------
    def command(self, names: Sequence[str], positions: Sequence[float],
                velocities: Sequence[float] | None = None) -> None:
        """A joint-level command (the servo interface)."""
        msg = joint_command_t()
        msg.num_joints = len(names)
        msg.joint_name = list(names)
        msg.position = list(positions)
        msg.velocity = list(velocities) if velocities is not None else [0.0] * len(names)
        self.lcm.publish(self.robot.channels.command, msg.encode())

    def send_plan(self, plan_id: int, names: Sequence[str], times: Sequence[float],
                  positions: Iterable[Sequence[float]]) -> None:
        """A committed joint trajectory (as the plan manager commits one)."""
        msg = joint_trajectory_t()
        msg.plan_id = plan_id
        msg.num_joints = len(names)
        msg.joint_name = list(names)
        msg.num_knots = len(times)
        msg.times = list(times)
        msg.positions = [list(map(float, row)) for row in positions]
        self.publish_plan(msg)

    def publish_plan(self, msg: joint_trajectory_t | footstep_plan_t) -> None:
        """A committed plan message, as the plan manager commits one: planned
        in this session of the robot, from its state now."""
        msg.session_id = self.sim.session_id
        msg.state_utime = int(round(self.time * 1e6))
        channels = self.robot.channels
        self.lcm.publish(channels.plan if isinstance(msg, joint_trajectory_t) else channels.footsteps, msg.encode())

    def stop(self, reason: str = "operator stop", stop_id: int = 0) -> None:
        msg = robot_stop_t()
        msg.reason = reason
        msg.stop_id = stop_id
        self.lcm.publish(self.robot.channels.stop, msg.encode())

    def gripper(self, side: str, close: bool) -> None:
        msg = gripper_command_t()
        msg.side = side
        msg.close = close
        self.lcm.publish(self.robot.channels.gripper, msg.encode())

    # -- the robot, as published and as simulated ---------------------------------------------------
    def joint(self, name: str, field: str = "joint_position") -> float:
        """A joint's value in the last published state."""
        msg = self.messages.states.last
        return getattr(msg, field)[msg.joint_name.index(name)]

    def joints_now(self, names: Iterable[str]) -> np.ndarray:
        msg = self.messages.states.last
        return np.array([msg.joint_position[msg.joint_name.index(n)] for n in names])

    def plant_context(self):
        return self.sim.plant.GetMyContextFromRoot(self.simulator.get_context())

    def com(self) -> np.ndarray:
        """The robot's centre of mass in the world (ground truth)."""
        return self.sim.plant.CalcCenterOfMassPositionInWorld(self.plant_context(), [self.sim.robot_instance])

    def base_height(self) -> float:
        """The robot's base link height (ground truth)."""
        return self.sim.plant.GetBodyByName(self.robot.base_link).EvalPoseInWorld(
            self.plant_context()).translation()[2]

    # -- lifetime ----------------------------------------------------------------------------------
    def close(self) -> None:
        """Ends the planner's thread, the App and the controller's process (if it has one)."""
        self._stop.set()
        if self._planner_thread is not None:
            self._planner_thread.join(timeout=10)
        if self.app is not None:
            self.app.close()
        self.sim.close()

    def __enter__(self) -> "InProcessSystem":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


__all__ = ["InProcessSystem", "RobotMessages"]
