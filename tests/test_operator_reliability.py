"""The operator side survives any input, its stops are sure and its commits
fresh (issue 20): storms of malformed messages on every channel an App
listens to leave its LCM thread alive, counted per channel, and the next
good message taken; a stop repeats until the robot echoes its id (or gives
up and says why); a commit on an old robot state is refused, and a
committed plan names the state it was planned from."""

from __future__ import annotations

import os
import threading
import time
import zlib
from pathlib import Path

import numpy as np
import pytest

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from pydrake.math import RigidTransform  # noqa: E402

from drake_director.comms.fuzzing import storm  # noqa: E402
from drake_director.comms.lcm_handle import Collector, handle_pending, make_lcm, subscribe  # noqa: E402
from drake_director.comms.lcmtypes import (affordance_request_t, affordance_set_t, controller_command_t,  # noqa: E402
                                           image_t, joint_trajectory_t, plan_status_t, planner_response_t,
                                           point_cloud_t, robot_state_t, robot_stop_t, sim_status_t)
from drake_director.comms.sensor_messages import cloud_message  # noqa: E402
from drake_director.config.robot_config import load_robot_config  # noqa: E402
from drake_director.core.affordance_manager import AffordanceManager  # noqa: E402
from drake_director.core.affordance_sync import encode_affordance  # noqa: E402
from drake_director.core.affordances import to_data  # noqa: E402
from drake_director.core.app import App  # noqa: E402
from drake_director.core.clock import PolledClock  # noqa: E402
from drake_director.core.object_model import ObjectModel  # noqa: E402
from drake_director.core.plan_lifecycle import PlanCommitRefused, PlanState  # noqa: E402
from drake_director.core.robot_link import RobotLink, StopUnconfirmed  # noqa: E402
from drake_director.core.sensor_link import SensorUnavailable  # noqa: E402

ROBOT = load_robot_config(Path(__file__).resolve().parents[1] / "models" / "atlas" / "robot.yaml")
CHANNELS = ROBOT.channels
CAMERA = CHANNELS.camera_prefix + next(iter(ROBOT.sensors_of_type("camera"))).upper()
STORM = 1000
WAIT = 10.0
"""Seconds a condition may take on a loaded machine (a bound, not a measure)."""


def wait_until(condition, what: str, timeout: float = WAIT) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, f"no {what} within {timeout:g} s"
        time.sleep(0.005)  # (polling a condition, not a synchronisation)


def publish_until(handle, channel: str, data: bytes, condition, what: str, timeout: float = WAIT) -> None:
    """Publishes ``data`` every half second until ``condition`` holds, as a
    live publisher would: a datagram sent just after a storm can be lost in
    a full socket buffer like the storm's own (seen under a loaded CI run)."""
    deadline = time.monotonic() + timeout
    while True:
        handle.publish(channel, data)
        resend = time.monotonic() + 0.5
        while time.monotonic() < resend:
            if condition():
                return
            assert time.monotonic() < deadline, f"no {what} within {timeout:g} s"
            time.sleep(0.005)


# -- valid messages of each channel's type ------------------------------------------------------------
def state(utime: int = 1_000_000, session: int = 42, positions=None) -> robot_state_t:
    msg = robot_state_t()
    msg.utime, msg.session_id, msg.robot_name, msg.floating_base = utime, session, "atlas", True
    msg.base_position, msg.base_quaternion = [0.0, 0.0, 0.9], [1.0, 0.0, 0.0, 0.0]
    msg.base_linear_velocity, msg.base_angular_velocity = [0.0] * 3, [0.0] * 3
    names = ["back_bkz", "l_arm_shz", "l_arm_elx"]
    msg.num_joints, msg.joint_name = len(names), names
    msg.joint_position = list(positions) if positions is not None else [0.0, 0.1, 0.5]
    msg.joint_velocity, msg.joint_effort = [0.0] * 3, [0.0] * 3
    return msg


def plan_status(plan_id: int = 7, stop_id: int = 0) -> plan_status_t:
    msg = plan_status_t()
    msg.utime, msg.plan_id, msg.status, msg.progress = 1, plan_id, plan_status_t.EXECUTING, 0.5
    msg.plan_type, msg.reason, msg.controller_ok, msg.stop_id = "joint_trajectory", "", True, stop_id
    return msg


def sim_status(scenario: str = "valve") -> sim_status_t:
    msg = sim_status_t()
    msg.utime, msg.scenario, msg.base_mode, msg.realtime_rate = 1, scenario, "floating", 1.0
    msg.num_refusal_channels = 1
    msg.refusal_channel, msg.refusal_count, msg.refusal_reason = ["COMMITTED_ROBOT_PLAN"], [3], ["stale"]
    msg.controller_ok = True
    return msg


def planner_response(request_id: int = 1, client_id: str = "") -> planner_response_t:
    msg = planner_response_t()
    msg.request_id, msg.client_id, msg.kind, msg.ok, msg.feasible = request_id, client_id, "reach", True, True
    msg.summary, msg.error = "2 knots over 1 s", ""
    msg.num_checks, msg.check_name, msg.check_violation, msg.check_tolerance = 1, ["balance"], [0.0], [0.01]
    traj = msg.trajectory
    traj.num_joints, traj.joint_name = 3, ["back_bkz", "l_arm_shz", "l_arm_elx"]
    traj.num_knots, traj.times = 2, [0.0, 1.0]
    traj.positions = [[0.0, 0.1, 0.5], [0.1, 0.3, 0.7]]
    return msg


def image(utime: int = 5, depth: bool = False) -> image_t:
    msg = image_t()
    msg.utime, msg.camera, msg.width, msg.height = utime, "head_camera", 4, 3
    msg.format = image_t.FORMAT_DEPTH32F if depth else image_t.FORMAT_RGB8
    msg.fx = msg.fy = 2.0
    msg.cx, msg.cy = 2.0, 1.5
    msg.position, msg.quaternion = [0.0, 0.0, 1.5], [1.0, 0.0, 0.0, 0.0]
    msg.data = np.ones(12, "<f4").tobytes() if depth else bytes(range(36))
    msg.num_bytes = len(msg.data)
    return msg


def sweep(utime: int = 9) -> point_cloud_t:
    points = np.array([[1.0, 0.0, 0.5], [1.0, 0.1, 0.5], [1.0, 0.2, 0.5]])
    return cloud_message(points, "lidar", 3, utime / 1e6 - 0.1, utime / 1e6, np.array([0.0, 0.0, 1.6]))


def affordance_update(name: str = "peer box", version: int = 1) -> affordance_set_t:
    item = AffordanceManager(ObjectModel()).create("box", name, RigidTransform([1.0, 0.0, 0.5]), size=(0.2, 0.2, 0.2))
    msg = affordance_set_t()
    msg.utime, msg.origin, msg.reply_to = 1, "peer", ""
    msg.affordances = [encode_affordance(to_data(item), (version, "peer"), item.pose())]
    msg.num_affordances = 1
    return msg


def affordance_request(request_id: str = "r1") -> affordance_request_t:
    msg = affordance_request_t()
    msg.utime, msg.origin, msg.request_id = 1, "peer", request_id
    return msg


# -- the App on the sandbox's LCM, with its own pump thread ------------------------------------------
@pytest.fixture
def peer(lcm_sandbox):
    """The other end: a handle of its own on the sandbox URL, pumped by a thread."""
    handle = make_lcm(lcm_sandbox)
    stop = threading.Event()

    def pump():
        while not stop.is_set():
            handle.handle_timeout(10)

    thread = threading.Thread(target=pump, daemon=True)
    thread.start()
    yield handle
    stop.set()
    thread.join(timeout=5)


@pytest.fixture
def app(lcm_sandbox):
    with App(ROBOT, handle=make_lcm(lcm_sandbox), request_affordances=False) as a:
        yield a


def _depth_utime(app) -> int | None:
    try:
        return app.sensors.camera_frame(depth=True, timeout=0.0)[1].utime
    except SensorUnavailable:
        return None


def _taken(app, channel: str):
    """(a valid message for ``channel``, then: was it taken by the App?) per channel."""
    if channel == CHANNELS.state:
        return state(utime=777_000), lambda: getattr(app.robot_link.state(), "utime", None) == 777_000
    if channel == CHANNELS.plan_status:
        return plan_status(plan_id=777), lambda: getattr(app.robot_link.plan_status(), "plan_id", None) == 777
    if channel == CHANNELS.sim_status:
        return sim_status("after the storm"), lambda: getattr(app.robot_link.sim_status(), "scenario", "") == \
            "after the storm"
    if channel == CHANNELS.planner_response:
        request = app.planner.request_from_state(state(), "posture")
        future = app.planner.request(request)
        return planner_response(request.request_id, app.instance_id), future.done
    if channel == CAMERA:
        return image(utime=777), lambda: getattr(app.sensors.latest_image(), "utime", None) == 777
    if channel == CAMERA + "_DEPTH":
        return image(utime=777, depth=True), lambda: _depth_utime(app) == 777
    if channel == CHANNELS.lidar_sweep:
        return sweep(utime=777), lambda: getattr(app.sensors.latest_cloud(), "utime", None) == 777
    if channel == CHANNELS.affordances:
        return affordance_update("after the storm", version=10_000), \
            lambda: any(a.name == "after the storm" for a in app.affordances.affordances())
    raise AssertionError(channel)


STORMED = {CHANNELS.state: state(), CHANNELS.plan_status: plan_status(), CHANNELS.sim_status: sim_status(),
           CHANNELS.planner_response: planner_response(), CAMERA: image(), CAMERA + "_DEPTH": image(depth=True),
           CHANNELS.lidar_sweep: sweep(), CHANNELS.affordances: affordance_update(),
           CHANNELS.affordance_request: affordance_request()}


@pytest.mark.parametrize("channel", list(STORMED))
def test_a_storm_of_malformed_messages_is_refused_counted_and_survived(app, peer, channel):
    for data in storm(STORMED[channel], STORM, seed=zlib.crc32(channel.encode())):
        peer.publish(channel, data)
    if channel == CHANNELS.affordance_request:
        replies = []
        subscribe(peer, CHANNELS.affordances, lambda data: replies.append(affordance_set_t.decode(data)))
        publish_until(peer, channel, affordance_request("after the storm").encode(),
                      lambda: any(r.reply_to == "after the storm" for r in replies), "answer to a valid request")
    else:
        valid, taken = _taken(app, channel)
        publish_until(peer, channel, valid.encode(), taken, f"valid message on {channel} taken after the storm")
    assert app.pumping, "the App's LCM thread died"
    # Random bytes and cut payloads (half the storm) never decode; a few may be lost on the way.
    assert app.refusals.count(channel) >= STORM // 4, app.refusals.snapshot()
    assert app.refusals.count("(LCM pump)") == 0, app.refusals.snapshot()
    assert {r.channel for r in app.refusals.snapshot()} == {channel}


@pytest.mark.parametrize("channel, bad, reason", [
    (CHANNELS.state, state(positions=[0.0, float("nan"), 0.5]), "joint_position is not finite"),
    (CHANNELS.state, (lambda m: (setattr(m, "base_quaternion", [0.0] * 4), m)[1])(state()),
     "base_quaternion has norm 0, not 1"),
    (CHANNELS.plan_status, (lambda m: (setattr(m, "status", 42), m)[1])(plan_status()), "unknown plan status code 42"),
    (CAMERA, (lambda m: (setattr(m, "width", 5), m)[1])(image()), "a 5 x 3 image needs 45 bytes, the message has 36"),
])
def test_messages_that_decode_but_make_no_sense_are_refused_with_the_reason(app, peer, channel, bad, reason):
    peer.publish(channel, bad.encode())
    wait_until(lambda: app.refusals.count(channel) == 1, f"refusal on {channel}")
    assert reason in app.refusals.snapshot()[0].last_reason
    assert app.robot_link.state() is None and app.robot_link.plan_status() is None


# -- stops --------------------------------------------------------------------------------------------
class EchoingRobot:
    """A robot side that obeys a stop on its ``obey_after``-th sight and then
    echoes its id on plan status (as the sim does)."""

    def __init__(self, handle, obey_after: int):
        self.handle, self.obey_after = handle, obey_after
        self.stops: list[robot_stop_t] = []
        subscribe(handle, CHANNELS.stop, self._on_stop)

    def _on_stop(self, data: bytes) -> None:
        self.stops.append(robot_stop_t.decode(data))
        if len(self.stops) >= self.obey_after:
            self.handle.publish(CHANNELS.plan_status, plan_status(plan_id=-1, stop_id=self.stops[-1].stop_id).encode())


def test_a_stop_repeats_until_the_robot_echoes_its_id(app, peer):
    robot = EchoingRobot(peer, obey_after=3)
    done = app.robot_link.stop("operator stop", timeout=WAIT)
    confirmed = done.result(timeout=WAIT)
    ids = {s.stop_id for s in robot.stops}
    assert len(robot.stops) >= 3 and len(ids) == 1 and confirmed.stop_id == ids.pop() != 0
    assert robot.stops[0].reason == "operator stop"


def test_a_newer_stop_takes_over_and_answers_both(app, peer):
    first = app.robot_link.stop("first", timeout=WAIT)
    robot = EchoingRobot(peer, obey_after=1)
    second = app.robot_link.stop("second", timeout=WAIT)
    confirmed = second.result(timeout=WAIT).stop_id
    assert first.result(timeout=WAIT).stop_id == confirmed
    assert next(s.reason for s in robot.stops if s.stop_id == confirmed) == "second"


def test_an_unconfirmed_stop_is_repeated_then_given_up_saying_why():
    handle, now = make_lcm("memq://"), [0.0]
    sent = Collector(handle, CHANNELS.stop, robot_stop_t)
    link = RobotLink(handle, ROBOT, clock=lambda: now[0])
    done = link.stop("operator stop")
    for k, t in enumerate((0.15, 0.3, 0.45), start=2):
        now[0] = t
        wait_until(lambda: handle_pending(handle) >= 0 and len(sent.messages) >= k, f"repeat {k}")
    assert not done.done() and len({m.stop_id for m in sent.messages}) == 1
    now[0] = 2.5
    with pytest.raises(StopUnconfirmed, match=r"no plan status confirmed the stop within 2 s: is the robot side "
                                              r"running\?"):
        done.result(timeout=WAIT)
    link.close()


def test_restart_controller_asks_the_robot_side(app, peer):
    commands = []
    subscribe(peer, CHANNELS.controller_command, lambda data: commands.append(controller_command_t.decode(data)))
    app.robot_link.restart_controller()
    wait_until(lambda: commands, "controller command")
    assert commands[0].command == "restart"


# -- commits ------------------------------------------------------------------------------------------
@pytest.fixture
def stepped(lcm_sandbox):
    """An App on a clock the test moves (as a lock-step run's robot time)."""
    now = [100.0]
    with App(ROBOT, handle=make_lcm(lcm_sandbox), request_affordances=False, clock=PolledClock(lambda: now[0])) as a:
        a.now = now
        yield a


def test_commit_is_refused_on_a_stale_state_and_names_the_state_it_was_planned_from(stepped, peer):
    app = stepped
    sent = []
    subscribe(peer, CHANNELS.plan, lambda data: sent.append(joint_trajectory_t.decode(data)))
    peer.publish(CHANNELS.state, state(utime=2_000_000, session=987654321).encode())
    wait_until(lambda: app.robot_link.state() is not None, "state")
    plan = app.plans.approve(app.plans.add_response(planner_response(), app.robot_link.state(), "reach"), "alice")
    app.now[0] += 1.5
    assert app.robot_link.state_age() == pytest.approx(1.5)
    with pytest.raises(PlanCommitRefused, match=r"the latest robot state is 1.5 s old: is the robot side running\? "
                                                r"commit again when it updates"):
        app.plans.commit(plan, "alice")
    assert plan.state is PlanState.APPROVED
    peer.publish(CHANNELS.state, state(utime=3_500_000, session=987654321).encode())
    wait_until(lambda: app.robot_link.state_age() < 1.0, "fresh state")
    app.plans.commit(plan, "alice")
    wait_until(lambda: sent, "committed plan")
    assert (sent[0].plan_id, sent[0].session_id, sent[0].state_utime) == (plan.plan_id, 987654321, 2_000_000)


def test_the_status_bar_shows_refusals_and_the_state_age(stepped, peer, qtbot):
    from drake_director.ui.main_window import MainWindow

    class Scene:
        url = "http://127.0.0.1:7000"

        def __getattr__(self, name):
            return lambda *args, **kwargs: None

    app = stepped
    window = MainWindow(app, Scene())
    qtbot.addWidget(window)
    window.refresh_status()
    assert window.age_label.text() == "state: none yet" and "c0392b" in window.age_label.styleSheet()
    assert window.refusals_label.text() == ""
    for data in storm(sweep(), 12, seed=1)[1::4]:  # the cut ones: never decodable
        peer.publish(CHANNELS.lidar_sweep, data)
    peer.publish(CHANNELS.state, state(positions=[float("nan")] * 3).encode())
    peer.publish(CHANNELS.state, state().encode())
    wait_until(lambda: app.robot_link.state() is not None and app.refusals.count() == 4, "refusals and a state")
    app.now[0] += 0.2
    window.refresh_status()
    assert window.age_label.text() == "state 200 ms old" and "c0392b" not in window.age_label.styleSheet()
    assert window.refusals_label.text().startswith(f"refused: {CHANNELS.lidar_sweep} 3 (last: ")
    tooltip = window.refusals_label.toolTip()
    assert f"{CHANNELS.state}: 1 (last: joint_position is not finite" in tooltip
    assert "robot side" not in tooltip
    peer.publish(CHANNELS.sim_status, sim_status().encode())
    wait_until(lambda: app.robot_link.sim_status() is not None, "sim status")
    app.now[0] += 0.4
    window.refresh_status()
    assert window.age_label.text() == "state 600 ms old" and "c0392b" in window.age_label.styleSheet()
    assert "robot side, COMMITTED_ROBOT_PLAN: 3 (last: stale)" in window.refusals_label.toolTip()
    window.close()


def test_the_lcm_thread_outlives_an_error_outside_any_handler(app, peer, monkeypatch):
    flush = app.sync.process_pending
    calls = []

    def failing_once():
        calls.append(1)
        if len(calls) == 1:
            raise RuntimeError("a flush that broke")
        return flush()

    monkeypatch.setattr(app.sync, "process_pending", failing_once)
    wait_until(lambda: len(calls) > 1, "the LCM thread going on")
    peer.publish(CHANNELS.state, state(utime=5).encode())
    wait_until(lambda: app.robot_link.state() is not None, "state after the error")
    assert app.pumping and app.refusals.snapshot()[0].channel == "(LCM pump)"
    assert app.refusals.snapshot()[0].last_reason == "RuntimeError: a flush that broke"


def test_the_simulated_robot_confirms_a_stop_in_robot_time():
    from drake_director.app.in_process import InProcessSystem

    system = InProcessSystem("empty", lockstep=True, planner=False)
    try:
        system.advance(0.1)
        done = system.app.robot_link.stop("operator stop")
        for _ in range(50):  # (1 s of robot time: the stop's timeout is 2)
            if done.done():
                break
            system.advance(0.02, 0.02)
        status = done.result(timeout=0)
        assert status.status == plan_status_t.STOPPED and status.stop_id != 0
        assert system.messages.plan_status.last.stop_id == status.stop_id
    finally:
        system.close()
