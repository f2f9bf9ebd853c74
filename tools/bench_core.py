#!/usr/bin/env python3
"""Benchmark: the shared-autonomy core.

- affordance sync latency between two processes over LCM (inside the LCM
  sandbox, which this script enters by itself): an operator drags an
  affordance (edits at 60 Hz for 5 s); for each edit, the time from the edit
  in this process to the first state at least that new arriving in the
  peer process. Both read the same system clock. The sync sends at most 30
  messages per second, so under a drag an edit waits up to 33 ms for its
  turn; isolated edits (10 Hz) go out at once and are reported too;
- queue overhead per task: 2000 tasks that do nothing, run by one queue;
- scene save and load of 200 affordances (every type, with an operator frame).
Prints one JSON object as its last line.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pydrake.math import RigidTransform, RollPitchYaw  # noqa: E402

from drake_director.app.demo import orphan_guard_argv  # noqa: E402
from drake_director.core.affordance_manager import AffordanceManager  # noqa: E402
from drake_director.core.affordances import AFFORDANCE_TYPES  # noqa: E402
from drake_director.comms.lcm_handle import make_lcm  # noqa: E402
from drake_director.core.app import App  # noqa: E402
from drake_director.core.object_model import ObjectModel  # noqa: E402
from drake_director.core.scene_file import load_scene, save_scene  # noqa: E402
from drake_director.core.task_loop import TaskLoop  # noqa: E402
from drake_director.core.task_queue import TaskQueue  # noqa: E402
from drake_director.core.tasks import as_task  # noqa: E402

PEER = ROOT / "tests" / "affordance_peer.py"


def sync_latency(rate: float, seconds: float) -> list[float]:
    """Per-edit latencies [ms] of a drag at ``rate`` Hz for ``seconds``."""
    peer = subprocess.Popen(orphan_guard_argv([sys.executable, str(PEER), "peer"]), stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True)

    def ask(command: str) -> str:
        peer.stdin.write(command + "\n")
        peer.stdin.flush()
        return peer.stdout.readline().strip()

    try:
        with App.for_robot_file(ROOT / "models" / "atlas" / "robot.yaml", handle=make_lcm(), instance_id="bench") as app:
            ping = app.affordances.create("box", "ping")
            app.affordances.create("box", "pong")
            deadline = time.monotonic() + 20
            while len(json.loads(ask("dump"))["affordances"]) < 2:
                assert time.monotonic() < deadline, "the peer never received the affordances"
                time.sleep(0.05)
            assert ask("echo ping pong") == "ok"
            time.sleep(0.2)
            edits = []
            period = 1.0 / rate
            start = time.monotonic()
            for k in range(1, int(rate * seconds) + 1):
                while time.monotonic() < start + k * period:
                    time.sleep(0.0005)
                edits.append((time.time(), float(k)))
                ping.set_pose(RigidTransform([float(k), 0.0, 0.0]))
            time.sleep(0.5)
            arrivals = json.loads(ask("log"))
            ask("quit")
    finally:  # the peer quits at the end of its input (also after a failure here)
        with contextlib.suppress(OSError):
            peer.stdin.close()
        try:
            peer.wait(timeout=20)
        except subprocess.TimeoutExpired:
            peer.kill()
            peer.wait()
    latencies = []
    for t_edit, x in edits:
        seen = [t for t, value in arrivals if value >= x]
        if seen:
            latencies.append(1000.0 * (min(seen) - t_edit))
    if len(latencies) < len(edits):
        raise RuntimeError(f"{len(edits) - len(latencies)} of {len(edits)} edits never arrived")
    return latencies


def queue_overhead(count: int = 2000) -> float:
    """Milliseconds of queue machinery per task (the tasks do nothing)."""
    loop = TaskLoop()
    try:
        runs = []
        for _ in range(5):
            queue = TaskQueue("bench", [as_task(lambda: None, f"t{k}") for k in range(count)], loop)
            t0 = time.perf_counter()
            queue.start()
            queue.wait(60)
            runs.append((time.perf_counter() - t0) * 1000.0 / count)
        return statistics.median(runs)
    finally:
        loop.close()


def scene_roundtrip(count: int = 200) -> float:
    model = ObjectModel()
    manager = AffordanceManager(model)
    rng = np.random.default_rng(0)
    types = sorted(AFFORDANCE_TYPES)
    for k in range(count):
        aff = manager.create(types[k % len(types)], f"a{k}",
                             RigidTransform(RollPitchYaw(*rng.uniform(-1, 1, 3)), rng.uniform(-3, 3, 3)))
        aff.add_frame("operator", RigidTransform(rng.uniform(-0.2, 0.2, 3)))
    times = []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(5):
            t0 = time.perf_counter()
            save_scene(model, Path(tmp) / "scene.yaml")
            load_scene(ObjectModel(), Path(tmp) / "scene.yaml")
            times.append((time.perf_counter() - t0) * 1000.0)
    return statistics.median(times)


def main() -> int:
    if os.environ.get("DRAKE_DIRECTOR_LCM_SANDBOX") != "1":
        sandbox = ROOT / "tools" / "lcm_sandbox.py"
        return subprocess.call(orphan_guard_argv([sys.executable, str(sandbox), sys.executable,
                                                  str(Path(__file__).resolve())]))
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))  # the peer's cleanup runs
    drag = sync_latency(60.0, 5.0)
    isolated = sync_latency(10.0, 5.0)
    out = {
        "affordance_sync_latency_ms": round(statistics.median(drag), 2),
        "affordance_sync_latency_p95_ms": round(float(np.percentile(drag, 95)), 2),
        "affordance_sync_latency_isolated_ms": round(statistics.median(isolated), 2),
        "queue_overhead_ms": round(queue_overhead(), 4),
        "scene_roundtrip_ms": round(scene_roundtrip(), 1),
        "notes": "latency: median per edit of a 60 Hz drag between two processes (the sync sends <= 30 Hz); "
                 "isolated: edits at 10 Hz; scene: save + load of 200 affordances",
    }
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
