#!/usr/bin/env python3
"""Reliability benchmark: storms of malformed messages at the robot side,
the planner and an operator App, each in its own process; controller
failover; a finished run's log replayed at the robot. Runs inside the LCM
sandbox (it enters it by itself).

Prints one JSON object as its last line:
- fuzz_messages: malformed messages sent in all;
- robot_survived / planner_survived / operator_survived: 1 when that side
  stayed up, counted every refusal (robot, operator) and then answered a
  valid request (a plan carried out; a posture planned; a state taken);
- controller_failover_ms: median wall time from SIGKILL of the controller's
  process to the plan status saying it is lost (goal <= 50), over --trials;
  controller_silent_failover_ms: the same for SIGSTOP (a silent process);
- stale_replays_executed: plans of a finished run's log, replayed with
  lcm-logplayer at the robot, that it executed again (goal 0);
- max_tick_ms_under_fuzz: the controller tick's worst wall time while the
  storms ran (sim_status_t.controller_tick_max_ms; goal <= 5).
"""

from __future__ import annotations

import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from contextlib import ExitStack
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))  # (the tests' walking and LCM helpers)


def _start(stack: ExitStack, *args: str) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-m", "drake_director", *args], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)

    def end():
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
    stack.callback(end)
    return proc


def robot_phase(side, storms) -> dict:
    from drake_director.comms.lcmtypes import plan_status_t
    from drake_director.experiments.reliability import send_paced

    during: list[float] = []
    fuzz_from = side.status.last.utime
    for s in storms:
        send_paced(side.lcm, s.channel, s.messages)
    expected = {s.channel: s.refusals_expected for s in storms}
    counted = side.wait(lambda: all(side.refusals().get(c, 0) >= n for c, n in expected.items()), 60)
    during = [m.controller_tick_max_ms for m in side.status.messages if m.utime >= fuzz_from]
    done = side.run_plan(side.neck_plan(5, 0.3))
    survived = (counted and side.refusals() == expected and side.proc.poll() is None
                and side.status.last.controller_ok and side.base_height() > 0.8
                and done.status == plan_status_t.SUCCEEDED)
    return {"robot_survived": int(survived), "max_tick_ms_under_fuzz": round(max(during), 3),
            "robot_fuzz_messages": sum(len(s.messages) for s in storms)}


def planner_phase(side, count: int) -> dict:
    from drake_director.comms.fuzzing import storm
    from drake_director.config.robot_config import load_robot_config
    from drake_director.experiments.reliability import send_paced
    from drake_director.planning.client import PlannerClient
    from lcm_helpers import pump_until

    robot = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
    client = PlannerClient(side.lcm, robot.channels, pump=False)
    request = client.request_from_state(side.state, "posture")
    request.posture = "hands_ready"
    send_paced(side.lcm, robot.channels.planner_request, storm(request, count, seed=5))
    future = client.posture(side.state, "hands_ready")
    answered = pump_until([side.lcm], future.done, 180)
    ok = answered and future.result().ok
    return {"planner_survived": int(bool(ok)), "planner_fuzz_messages": count}


def operator_phase(count: int) -> dict:
    """An App in a process of its own (as the UI holds one) under storms on every operator channel."""
    argv = [sys.executable, str(Path(__file__).resolve()), "--operator-child", str(count)]
    out = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    try:
        return json.loads(out.stdout.strip().splitlines()[-1])
    except (IndexError, json.JSONDecodeError):
        return {"operator_survived": 0, "operator_fuzz_messages": 0, "operator_error": out.stderr[-2000:]}


def operator_child(count: int) -> int:
    """The operator-side storms against this process's App (the sim's real state arrives meanwhile)."""
    from drake_director.app.compose import operator_app
    from drake_director.comms.fuzzing import storm
    from drake_director.comms.lcm_handle import make_lcm
    from drake_director.comms.lcmtypes import (affordance_request_t, affordance_set_t, image_t, plan_status_t,
                                               planner_response_t, point_cloud_t, robot_state_t, sim_status_t)
    from drake_director.config.robot_config import load_robot_config

    robot = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
    ch = robot.channels
    app = operator_app(robot, make_lcm())
    sender = make_lcm()
    try:
        deadline = time.monotonic() + 60
        while app.robot_link.state() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        valid = {ch.state: app.robot_link.state() or robot_state_t(), ch.plan_status: plan_status_t(),
                 ch.sim_status: sim_status_t(), ch.planner_response: planner_response_t(),
                 ch.camera_prefix + "HEAD_CAMERA": image_t(), ch.camera_prefix + "HEAD_CAMERA_DEPTH": image_t(),
                 ch.lidar_sweep: point_cloud_t(), ch.affordances: affordance_set_t(),
                 ch.affordance_request: affordance_request_t()}
        pump = next(t for t in threading.enumerate() if t.name.startswith("lcm "))
        sent = 0
        from drake_director.experiments.reliability import send_paced
        for k, (channel, msg) in enumerate(valid.items()):
            send_paced(sender, channel, storm(msg, count, seed=20 + k))
            sent += count
        time.sleep(0.5)
        before = app.robot_link.state().utime if app.robot_link.state() is not None else -1
        deadline = time.monotonic() + 30
        while (app.robot_link.state() is None or app.robot_link.state().utime <= before) and \
                time.monotonic() < deadline:
            time.sleep(0.05)
        refusals = getattr(app, "refusals", None)
        counted = refusals.count() if refusals is not None else 0
        alive = pump.is_alive() and app.robot_link.state() is not None and app.robot_link.state().utime > before
        print(json.dumps({"operator_survived": int(alive and counted > 0), "operator_fuzz_messages": sent,
                          "operator_refusals": counted}))
    finally:
        app.close()
    return 0


def failover_phase(side, trials: int) -> dict:
    from drake_director.comms.lcmtypes import controller_command_t, plan_status_t
    from drake_director.experiments.reliability import controller_child

    restart = controller_command_t()
    restart.command = "restart"
    result = {}
    for name, how in (("controller_failover_ms", signal.SIGKILL), ("controller_silent_failover_ms", signal.SIGSTOP)):
        times = []
        for _ in range(trials):
            side.wait(lambda: False, 0.5)  # (what came meanwhile is not this trial's)
            try:
                child = controller_child(side.proc.pid)
            except LookupError:
                print(f"no controller to fail over: {side.status.last.controller_problem}\n{side.output()[-4000:]}",
                      file=sys.stderr)
                raise
            seen = len(side.plans.messages)
            killed = time.monotonic()
            os.kill(child, how)
            arrived = []

            def lost():
                for s in side.plans.messages[seen:]:
                    if s.reason_code == plan_status_t.REASON_CONTROLLER_LOST and f"pid {child})" in s.reason:
                        arrived.append(time.monotonic())
                        return True
                return False
            if not side.wait(lost, 10):
                times.append(float("inf"))
                break
            times.append(1e3 * (arrived[0] - killed))
            result["restarts_needed"] = result.get("restarts_needed", 0) + _restart(side, restart)
        result[name] = round(statistics.median(times), 1)
        result[name.replace("_ms", "_all_ms")] = [round(t, 1) for t in times]
    return result


def _restart(side, restart, attempts: int = 3) -> int:
    """Restarts the controller until it runs 2 s (a restarted controller on a fallen robot can be lost again);
    returns the restarts it took."""
    for attempt in range(1, attempts + 1):
        restarts = side.status.last.controller_restarts
        side.lcm.publish("CONTROLLER_COMMAND", restart.encode())
        side.wait(lambda: side.status.last.controller_restarts > restarts and side.status.last.controller_ok, 120)
        side.wait(lambda: False, 2.0)  # the new controller stands the robot up again
        if side.status.last.controller_ok:
            return attempt
    raise RuntimeError(f"the controller did not come back: {side.status.last.controller_problem}")


def replay_phase(side) -> dict:
    from drake_director.comms.lcmtypes import plan_status_t
    from drake_director.core.run_log import RunLog
    from test_run_log_replay import logplayer

    with tempfile.TemporaryDirectory() as tmp:
        log = RunLog(side.lcm, Path(tmp) / "run.lcmlog")
        side.wait(lambda: log.count > 0, 10)  # (a new subscription may miss what comes at once)
        start = side.joint("neck_ay")
        ids = (31, 32, 33, 34)
        for k, plan_id in enumerate(ids):
            side.run_plan(side.neck_plan(plan_id, start + (0.3 if k % 2 == 0 else 0.0)))
        path = log.close()
        mark = len(side.plans.messages)
        subprocess.run([logplayer(), "--speed=2", "--regexp=COMMITTED_.*|STOP_COMMAND",
                        f"--lcm-url={os.environ['LCM_DEFAULT_URL']}", str(path)], capture_output=True, timeout=120)
        t = side.state.utime
        side.wait(lambda: side.state.utime > t + 2_000_000, 30)
        executed = {s.plan_id for s in side.plans.messages[mark:]
                    if s.plan_id in ids and s.status == plan_status_t.EXECUTING}
    return {"stale_replays_executed": len(executed), "replayed_plans": len(ids)}


def main() -> int:
    if len(sys.argv) > 2 and sys.argv[1] == "--operator-child":
        return operator_child(int(sys.argv[2]))
    if os.environ.get("DRAKE_DIRECTOR_LCM_SANDBOX") != "1":
        sandbox = ROOT / "tools" / "lcm_sandbox.py"
        return subprocess.call([sys.executable, str(sandbox), sys.executable, str(Path(__file__).resolve()),
                                *sys.argv[1:]])
    import argparse
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=1000, help="malformed messages per channel (default 1000)")
    parser.add_argument("--trials", type=int, default=5, help="failovers of each kind (default 5)")
    args = parser.parse_args()
    from drake_director.config.robot_config import load_robot_config
    from drake_director.experiments.reliability import robot_storms
    from test_robot_reliability import RobotSide

    robot = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
    out: dict = {}
    with ExitStack() as stack:
        def end(*_) -> None:
            """SIGTERM: the processes end here and now (an exception raised from a signal handler can land
            inside an LCM callback, whose C caller would exit the process without any cleanup)."""
            stack.close()
            os._exit(128 + signal.SIGTERM)
        signal.signal(signal.SIGTERM, end)
        planner = _start(stack, "planner", "--scenario", "empty")
        side = RobotSide()
        stack.callback(side.close)
        out.update(robot_phase(side, robot_storms(robot, args.count, seed=1)))
        out.update(planner_phase(side, args.count))
        out["planner_survived"] = int(out["planner_survived"] and planner.poll() is None)
        out.update(operator_phase(args.count))
        out.update(replay_phase(side))
        out.update(failover_phase(side, args.trials))
    out["fuzz_messages"] = out.pop("robot_fuzz_messages") + out.pop("planner_fuzz_messages") + \
        out.pop("operator_fuzz_messages", 0)
    out["notes"] = ("robot: 7 channels x --count, each storm made of a message the robot must refuse anyway (a plan "
                    "of another session...), so every one must be counted; planner: --count malformed requests, "
                    "then a posture; operator: 9 channels x --count against an App in its own process; "
                    "failover: kill (or stop) -> the plan status saying the controller is lost, then a restart")
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
