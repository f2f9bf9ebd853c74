"""The operator's loop across processes: state from the sim, a plan from the
planner, committed to the robot, executed and reported (all on real LCM in
the sandbox)."""

from __future__ import annotations

import subprocess
import sys

from conftest import ROOT
from drake_director.comms.lcm_handle import make_lcm
from drake_director.comms.lcmtypes import plan_status_t, robot_state_t
from drake_director.planning.client import PlannerClient
from drake_director.planning.joint_plans import load_postures
from drake_director.config.robot_config import load_robot_config
from lcm_helpers import Collector, pump_until


def test_plan_from_the_planner_process_runs_on_the_sim_process(lcm_sandbox):
    robot = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
    procs = [subprocess.Popen([sys.executable, "-m", "drake_director", *args],
                              stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
             for args in (["sim", "--scenario", "empty", "--realtime-rate", "0"], ["planner"])]
    try:
        handle = make_lcm()
        states = Collector(handle, robot.channels.state, robot_state_t)
        status = Collector(handle, robot.channels.plan_status, plan_status_t)
        assert pump_until([handle], lambda: states.last is not None and states.last.utime > 500_000, 120)
        client = PlannerClient(handle, robot.channels, pump=False)
        future = client.posture(states.last, "hands_ready")
        assert pump_until([handle], future.done, 120)
        response = future.result()
        assert response.ok and response.feasible, response.summary
        # The operator approves; the plan is committed under its own id.
        plan = response.trajectory
        plan.plan_id = 77
        plan.session_id, plan.state_utime = states.last.session_id, states.last.utime  # planned from this state
        handle.publish(robot.channels.plan, plan.encode())

        def finished():
            s = status.last
            return s is not None and s.plan_id == 77 and s.status in (plan_status_t.SUCCEEDED, plan_status_t.FAILED)

        assert pump_until([handle], finished, 180)
        assert status.last.status == plan_status_t.SUCCEEDED, status.last.reason
        done_at = states.last.utime
        assert pump_until([handle], lambda: states.last.utime > done_at + 1_000_000, 60)
        target = load_postures(robot.postures_path(), robot.joint_names)["hands_ready"]
        msg = states.last
        for name, value in target.items():
            assert abs(msg.joint_position[msg.joint_name.index(name)] - value) < 0.03
        assert msg.base_position[2] > 0.8  # still standing
    finally:
        for proc in procs:
            proc.terminate()
        for proc in procs:
            proc.wait(timeout=30)
