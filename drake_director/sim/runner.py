"""Runs the robot-side simulation until it is stopped.

Used by ``drake-director sim``: builds the scenario's diagram, optionally
serves Meshcat on loopback, advances the Simulator at the requested real-time
rate and stops cleanly on SIGINT or SIGTERM, whatever the controller's
process does (a lost controller is held off within HANG_AFTER, then killed).
"""

from __future__ import annotations

import logging
import signal
import sys
import time
from dataclasses import dataclass

from pydrake.geometry import Meshcat, MeshcatParams
from pydrake.lcm import DrakeLcm
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus

from drake_director.comms.lcm_handle import lcm_url, make_lcm
from drake_director.config.scenario import BaseMode, load_scenario
from drake_director.sim.builder import build_sim

_log = logging.getLogger(__name__)


@dataclass
class SimOptions:
    scenario: str
    base: BaseMode | None = None
    realtime_rate: float = 1.0
    """Target sim seconds per wall second; 0 runs as fast as possible."""
    meshcat: bool = False
    meshcat_port: int | None = None
    duration: float | None = None
    """Sim seconds to run; None runs until stopped."""
    lcm_url: str | None = None
    """None uses LCM_DEFAULT_URL (or LCM's default)."""
    trial: int | None = None
    """A seed: the scenario's randomized trial of that seed (the factory its ``trials:`` names)."""


class _StopFlag:
    def __init__(self) -> None:
        self.stop = False

    def __call__(self, signum, frame) -> None:
        self.stop = True


def run_sim(options: SimOptions, out=None) -> int:
    """Runs until stopped or ``duration``; returns a process exit code."""
    out = out or sys.stdout
    scenario = load_scenario(options.scenario, base=options.base, trial=options.trial)
    if options.trial is not None:
        print(f"drake-director sim: {scenario.description}", file=out, flush=True)
    url = lcm_url(options.lcm_url)
    handle = make_lcm(url)
    meshcat = None
    if options.meshcat:
        meshcat = Meshcat(MeshcatParams(host="127.0.0.1", port=options.meshcat_port))
    sim = build_sim(scenario, handle, viewer_lcm=DrakeLcm(url), meshcat=meshcat)
    simulator = Simulator(sim.diagram)
    simulator.set_target_realtime_rate(options.realtime_rate)
    simulator.Initialize()
    channels = sim.robot.channels
    base = scenario.base if sim.robot.floating_base else "fixed base"  # (the robot file welds it)
    print(
        f"drake-director sim: scenario '{scenario.name}', {sim.robot.name} {base}; "
        f"LCM {url}; state on {channels.state} every "
        f"{scenario.lcm.robot_state_period * 1e3:g} ms, commands on {channels.command}, "
        f"status on {channels.sim_status}",
        file=out,
        flush=True,
    )
    if meshcat is not None:
        print(f"meshcat: {meshcat.web_url()}", file=out, flush=True)
    flag = _StopFlag()
    previous = {s: signal.signal(s, flag) for s in (signal.SIGINT, signal.SIGTERM)}
    # A chunk of sim time can take long in wall time (a fallen robot's many contacts): the monitor
    # ends it at the step after a signal.
    simulator.set_monitor(lambda context: EventStatus.ReachedTermination(sim.diagram, "stopped by a signal")
                          if flag.stop else EventStatus.DidNothing())
    try:
        chunk = 0.05
        start = time.monotonic()
        while not flag.stop:
            t = simulator.get_context().get_time()
            if options.duration is not None and t >= options.duration - 1e-9:
                break
            target = t + chunk
            if options.duration is not None:
                target = min(target, options.duration)
            simulator.AdvanceTo(target)
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        sim.close()
    t = simulator.get_context().get_time()
    wall = time.monotonic() - start
    print(f"drake-director sim: stopped at t = {t:.3f} s after {wall:.1f} s wall", file=out, flush=True)
    return 0
