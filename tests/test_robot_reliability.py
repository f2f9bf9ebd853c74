"""The robot side as its own processes survives whatever reaches it: storms
of malformed messages on every channel it takes, a controller process that
dies or is stopped mid-walk, and a finished run's log replayed at it."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np
import pytest

from conftest import ROOT
from drake_director.comms.lcm_handle import make_lcm
from drake_director.comms.lcmtypes import (controller_command_t, joint_trajectory_t, plan_status_t, robot_state_t,
                                           sim_status_t)
from drake_director.config.robot_config import load_robot_config
from drake_director.experiments.reliability import controller_child, robot_storms, send_paced
from lcm_helpers import Collector, pump_until
from walking_helpers import footstep_message

ATLAS = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
STANDING = 0.8
"""m: Atlas's pelvis is above this while it stands."""


class RobotSide:
    """``drake-director sim`` of Atlas standing in the empty world, and what it publishes."""

    def __init__(self):
        self._log = tempfile.TemporaryFile(mode="w+")  # (a pipe nobody reads would fill, and block the sim)
        self.proc = subprocess.Popen([sys.executable, "-m", "drake_director", "sim", "--scenario", "empty"],
                                     stdout=self._log, stderr=subprocess.STDOUT, text=True)
        self.lcm = make_lcm()
        self.states = Collector(self.lcm, "EST_ROBOT_STATE", robot_state_t)
        self.status = Collector(self.lcm, "SIM_STATUS", sim_status_t)
        self.plans = Collector(self.lcm, "PLAN_STATUS", plan_status_t)
        assert self.wait(lambda: self.states.last is not None and self.states.last.utime > 1_000_000, 180)

    def wait(self, condition, timeout: float) -> bool:
        return pump_until([self.lcm], condition, timeout)

    @property
    def state(self) -> robot_state_t:
        return self.states.last

    def base_height(self) -> float:
        return self.state.base_position[2]

    def joint(self, name: str) -> float:
        return self.state.joint_position[self.state.joint_name.index(name)]

    def stamp(self, msg):
        """As the operator side commits a plan: planned from the latest state."""
        msg.session_id, msg.state_utime = self.state.session_id, self.state.utime
        return msg

    def neck_plan(self, plan_id: int, goal: float, duration: float = 1.0) -> joint_trajectory_t:
        msg = joint_trajectory_t()
        msg.plan_id, msg.num_joints, msg.joint_name = plan_id, 1, ["neck_ay"]
        msg.num_knots, msg.times = 2, [0.0, duration]
        msg.positions = [[self.joint("neck_ay")], [goal]]
        return self.stamp(msg)

    def run_plan(self, msg, channel: str = "COMMITTED_ROBOT_PLAN") -> plan_status_t:
        self.lcm.publish(channel, msg.encode())
        assert self.wait(lambda: self.ended(msg.plan_id) is not None, 60)
        return self.ended(msg.plan_id)

    def ended(self, plan_id: int) -> plan_status_t | None:
        return next((s for s in reversed(self.plans.messages) if s.plan_id == plan_id and
                     s.status not in (plan_status_t.EXECUTING, plan_status_t.IDLE)), None)

    def refusals(self) -> dict[str, int]:
        s = self.status.last
        return dict(zip(s.refusal_channel, s.refusal_count)) if s is not None else {}

    def walk(self, plan_id: int, steps: int = 6):
        """A walk forward from where the feet are (the soles from the state's kinematics)."""
        from drake_director.planning.ik import IkSolver
        ik = IkSolver(ATLAS)
        q = ik.q_from_state(self.state)
        soles = {side: ik.frame_pose(q, foot.sole_frame).translation() for side, foot in ATLAS.feet.items()}
        sequence = [("left", "right")[k % 2] for k in range(steps)]
        taken = [(side, soles[side] + [0.12 * (k + 1), 0.0, 0.0], 0.0) for k, side in enumerate(sequence)]
        return self.stamp(footstep_message(plan_id, [(s, list(p), y) for s, p, y in taken]))

    def terminate(self, within: float = 5.0) -> int:
        """SIGTERM; the exit code, which must come within ``within`` s."""
        self.proc.send_signal(signal.SIGTERM)
        started = time.monotonic()
        code = self.proc.wait(timeout=30)
        took = time.monotonic() - started
        assert took < within, f"{took:.1f} s: {self.output()}"
        return code

    def output(self) -> str:
        """What the sim printed (it is ended first, if it runs)."""
        if self.proc.poll() is None:
            self.proc.terminate()
            self.proc.wait(timeout=30)
        self._log.seek(0)
        return self._log.read()

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        self._log.close()


@pytest.fixture
def robot_side(lcm_sandbox):
    side = RobotSide()
    yield side
    side.close()


def test_a_storm_on_every_robot_channel_is_refused_and_counted_and_the_robot_stands(robot_side):
    storms = robot_storms(ATLAS, 1000, seed=1)
    for s in storms:
        send_paced(robot_side.lcm, s.channel, s.messages)
    expected = {s.channel: s.refusals_expected for s in storms}
    assert robot_side.wait(lambda: all(robot_side.refusals().get(c, 0) >= n for c, n in expected.items()), 60), \
        (robot_side.refusals(), expected)
    assert robot_side.refusals() == expected  # every one counted, on its own channel
    last = robot_side.status.last
    assert last.controller_ok and not last.controller_problem
    assert dict(zip(last.refusal_channel, last.refusal_reason))["SENSOR_REQUEST"]
    assert robot_side.proc.poll() is None and robot_side.base_height() > STANDING
    # A good plan after the storm is taken and carried out.
    done = robot_side.run_plan(robot_side.neck_plan(5, 0.3))
    assert done.status == plan_status_t.SUCCEEDED, done.reason
    assert robot_side.joint("neck_ay") == pytest.approx(0.3, abs=0.02)


@pytest.mark.parametrize("how", [signal.SIGKILL, signal.SIGSTOP], ids=["killed", "stopped"])
def test_a_controller_lost_mid_walk_is_a_damped_hold_and_the_sim_stays_up(robot_side, how):
    walk = robot_side.walk(11)
    robot_side.lcm.publish("COMMITTED_FOOTSTEP_PLAN", walk.encode())
    assert robot_side.wait(lambda: (s := robot_side.plans.last) is not None and s.plan_id == 11
                           and s.status == plan_status_t.EXECUTING and s.progress > 0.2, 60)
    child = controller_child(robot_side.proc.pid)
    os.kill(child, how)
    assert robot_side.wait(lambda: robot_side.ended(11) is not None, 10)
    failed = robot_side.ended(11)
    assert failed.status == plan_status_t.FAILED and failed.reason_code == plan_status_t.REASON_CONTROLLER_LOST
    assert f"pid {child}" in failed.reason and not failed.controller_ok
    assert robot_side.wait(lambda: not robot_side.status.last.controller_ok, 5)
    assert str(child) in robot_side.status.last.controller_problem
    # The sim goes on (its state keeps coming), the lost process is gone.
    t = robot_side.state.utime
    assert robot_side.wait(lambda: robot_side.state.utime > t + 500_000, 30)
    assert robot_side.proc.poll() is None
    assert robot_side.wait(lambda: not os.path.exists(f"/proc/{child}") or _zombie(child), 5)
    # A plan now is refused with the reason; a restart brings a controller back.
    robot_side.lcm.publish("COMMITTED_ROBOT_PLAN", robot_side.neck_plan(12, 0.2).encode())
    assert robot_side.wait(lambda: robot_side.ended(12) is not None, 10)
    assert robot_side.ended(12).reason_code == plan_status_t.REASON_CONTROLLER_LOST
    restart = controller_command_t()
    restart.command = "restart"
    robot_side.lcm.publish("CONTROLLER_COMMAND", restart.encode())
    assert robot_side.wait(lambda: robot_side.status.last.controller_restarts == 1
                           and robot_side.status.last.controller_ok, 120), \
        (robot_side.status.last.controller_restarts, robot_side.status.last.controller_problem, robot_side.output())
    assert controller_child(robot_side.proc.pid) != child
    assert robot_side.terminate(within=5.0) == 0


def _zombie(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True


def test_a_robot_standing_still_when_its_controller_dies_stays_up_in_the_hold(robot_side):
    os.kill(controller_child(robot_side.proc.pid), signal.SIGKILL)
    assert robot_side.wait(lambda: not robot_side.status.last.controller_ok, 10)
    t = robot_side.state.utime
    assert robot_side.wait(lambda: robot_side.state.utime > t + 3_000_000, 60)
    held = [s for s in robot_side.states.messages if s.utime > t]
    assert min(s.base_position[2] for s in held) > STANDING
    assert max(abs(v) for v in held[-1].joint_velocity) < 0.1  # still, not shaking


def test_sigterm_ends_the_sim_within_5_s_while_its_controller_is_stopped(robot_side):
    os.kill(controller_child(robot_side.proc.pid), signal.SIGSTOP)
    assert robot_side.terminate(within=5.0) == 0


def test_a_finished_runs_log_replayed_at_the_robot_does_not_move_it(robot_side, tmp_path):
    from drake_director.core.run_log import RunLog, read_log
    from test_run_log_replay import logplayer

    log = RunLog(robot_side.lcm, tmp_path / "run.lcmlog")
    assert robot_side.wait(lambda: log.count > 0, 10)  # (a new subscription may miss what comes at once)
    start = robot_side.joint("neck_ay")
    out = robot_side.run_plan(robot_side.neck_plan(21, start + 0.4))
    back = robot_side.run_plan(robot_side.neck_plan(22, start))
    assert (out.status, back.status) == (plan_status_t.SUCCEEDED, plan_status_t.SUCCEEDED)
    path = log.close()
    logged = [joint_trajectory_t.decode(d).plan_id for _, c, d in read_log(path) if c == "COMMITTED_ROBOT_PLAN"]
    assert logged == [21, 22]
    settled = robot_side.state.utime + 2_000_000
    assert robot_side.wait(lambda: robot_side.state.utime > settled, 30)  # the neck settles on its goal
    before_neck, before_base = robot_side.joint("neck_ay"), np.array(robot_side.state.base_position)
    replay_from = robot_side.state.utime
    player = subprocess.run([logplayer(), "--speed=2", "--regexp=COMMITTED_.*|STOP_COMMAND",
                             f"--lcm-url={os.environ['LCM_DEFAULT_URL']}", str(path)],
                            capture_output=True, text=True, timeout=60)
    assert player.returncode == 0, player.stderr
    assert robot_side.wait(lambda: sum(1 for s in robot_side.plans.messages if s.plan_id in (21, 22)
                                       and s.reason_code == plan_status_t.REASON_STALE) >= 2, 30)
    t = robot_side.state.utime
    assert robot_side.wait(lambda: robot_side.state.utime > t + 1_000_000, 30)  # time to have moved, had it
    after = [s for s in robot_side.states.messages if s.utime > replay_from]
    neck = [abs(s.joint_position[s.joint_name.index("neck_ay")] - before_neck) for s in after]
    base = [np.linalg.norm(np.subtract(s.base_position, before_base)) for s in after]
    assert max(neck) < 1e-3 and max(base) < 1e-3  # rad, m: the plans' joint and the robot stay
    robot_side.wait(lambda: robot_side.refusals().get("COMMITTED_ROBOT_PLAN", 0) >= 2, 5)
    assert robot_side.refusals() == {"COMMITTED_ROBOT_PLAN": 2}, robot_side.status.last.refusal_reason  # both
