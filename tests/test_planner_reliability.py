"""The planner under stress (issue 20, item 2): malformed and absurd
requests, a burst past its queue, two clients at once, and a planner killed
while a task waits for its answer."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from conftest import ROOT, SANDBOX_MARKER
from drake_director.comms.fuzzing import storm
from drake_director.comms.lcm_handle import handle_pending, make_lcm, subscribe
from drake_director.comms.refusals import Refusals
from drake_director.comms.lcmtypes import planner_request_t, planner_response_t
from drake_director.config.robot_config import load_robot_config
from drake_director.planning.client import PlannerClient
from drake_director.planning.joint_plans import load_postures
from drake_director.planning.service import PlannerService
from ik_helpers import standing_state
from lcm_helpers import pump_until

ROBOT = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
CHANNEL = ROBOT.channels.planner_request


@pytest.fixture(scope="module")
def state():
    return standing_state()[0]


def posture_request(state, name: str = "nominal") -> planner_request_t:
    msg = PlannerClient.request_from_state(state, "posture")
    msg.posture = name
    return msg


def absurd_requests(state) -> list[tuple[planner_request_t, str]]:
    """Requests that decode but make no sense, and the error each must get."""
    zero_box = PlannerClient.request_from_state(state, "reach")
    zero_box.side, zero_box.goal_position = "left", [0.4, 0.2, 1.0]
    zero_box.avoid_collisions, zero_box.min_distance, zero_box.num_boxes = True, 0.03, 1
    zero_box.box_pose, zero_box.box_size = [[0.5, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]], [[0.1, 0.1, 0.1]]
    nan_goal = PlannerClient.request_from_state(state, "reach")
    nan_goal.side, nan_goal.goal_position = "left", [float("nan"), 0.0, 1.0]
    nan_walk = PlannerClient.request_from_state(state, "footsteps")
    nan_walk.goal_position, nan_walk.goal_yaw = [1.0, 0.0, 0.0], float("inf")
    unknown = posture_request(state)
    unknown.kind = "moonwalk"
    return [(zero_box, "quaternion is zero"), (nan_goal, "not finite"), (nan_walk, "not finite"),
            (unknown, "unknown request kind 'moonwalk'")]


def malformed_requests(state, count: int, seed: int) -> list[bytes]:
    """The fuzzer's four kinds of malformation of a valid posture request
    (of a client no test listens as)."""
    valid = posture_request(state)
    valid.client_id, valid.request_id = "fuzzer", 7
    return storm(valid, count, seed)


def wait_until(condition, timeout: float) -> bool:
    """Polls ``condition`` (set by another thread) until it holds or ``timeout`` s pass."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.005)
    return True


def past_busy(handle, ask, timeout: float = 60.0) -> planner_response_t:
    """The answer to ``ask()`` (a request's future), asked again, as the busy
    answer says, while the planner is still working through a burst."""
    deadline = time.monotonic() + timeout
    while True:
        future = ask()
        assert pump_until([handle], future.done, timeout)
        response = future.result()
        if not response.error.startswith("planner busy") or time.monotonic() > deadline:
            return response
        handle.handle_timeout(100)  # a moment for the planner to answer some


# --- in one process -------------------------------------------------------------------------------


class Desk:
    """A PlannerService and a client on one memq handle, stepped by the test:
    ``deliver`` plays the LCM thread, ``work`` the worker."""

    def __init__(self, max_pending: int = 32):
        self.handle = make_lcm("memq://")
        self.service = PlannerService(ROBOT, self.handle, max_pending=max_pending)
        self.client = PlannerClient(self.handle, ROBOT.channels, pump=False)
        self.responses: list[planner_response_t] = []
        subscribe(self.handle, ROBOT.channels.planner_response,
                  lambda data: self.responses.append(planner_response_t.decode(data)), Refusals())

    def deliver(self) -> None:
        while handle_pending(self.handle):
            pass

    def work(self) -> int:
        """Answers every queued request; how many it answered."""
        answered = 0
        while self.service.process_one(0.0):
            answered += 1
        self.deliver()
        return answered


def test_every_malformed_request_is_answered_or_counted(state):
    desk = Desk()
    absurd = absurd_requests(state)
    sent = 0
    for k in range(0, 400, 50):  # in batches, so none is turned away busy
        for data in malformed_requests(state, 50, seed=k):
            desk.handle.publish(CHANNEL, data)
        sent += 50
        desk.deliver()
        desk.work()
    futures = [desk.client.request(msg) for msg, _ in absurd]
    desk.deliver()
    desk.work()
    sent += len(absurd)
    assert len(desk.responses) + desk.service.undecodable == sent
    assert desk.service.undecodable > 0
    assert desk.service.refusals.snapshot()[0].channel == CHANNEL
    for future, (_, error) in zip(futures, absurd):
        response = future.result(timeout=0)
        assert not response.ok and error in response.error, response.error
        assert response.client_id == desk.client.client_id
    after = desk.client.request(posture_request(state))
    desk.deliver()
    desk.work()
    assert after.result(timeout=0).ok


def test_a_planner_bug_becomes_an_error_response_and_the_worker_goes_on(state, monkeypatch):
    desk = Desk()
    stop = threading.Event()
    worker = threading.Thread(target=desk.service.answer_requests, args=(stop,), daemon=True)
    worker.start()
    try:
        with monkeypatch.context() as m:
            m.setattr(desk.service.planner, "posture", lambda *a, **k: 1 / 0)
            broken = desk.client.posture(state, "nominal")
            assert pump_until([desk.handle], broken.done, 30)
        response = broken.result()
        assert not response.ok
        assert "ZeroDivisionError" in response.error and "send it again" in response.error
        fine = desk.client.posture(state, "nominal")
        assert pump_until([desk.handle], fine.done, 30)
        assert fine.result().ok and worker.is_alive()
    finally:
        stop.set()
        worker.join(timeout=10)


def test_a_burst_past_the_queue_is_told_busy_and_the_rest_are_answered(state):
    desk = Desk(max_pending=2)
    futures = [desk.client.posture(state, name) for name in ("nominal", "hands_ready", "look_down", "nominal",
                                                              "hands_ready")]
    desk.deliver()  # all five arrive before the worker takes one
    busy = [f.result(timeout=0) for f in futures[2:]]
    assert all(not r.ok and r.error.startswith("planner busy: 2 requests waiting; try again") for r in busy)
    assert not any(f.done() for f in futures[:2])
    assert desk.work() == 2
    assert all(f.result(timeout=0).ok for f in futures[:2])
    assert desk.service.busy_answers == 3
    again = desk.client.posture(state, "look_down")  # room again: planned, not turned away
    desk.deliver()
    desk.work()
    assert again.result(timeout=0).ok


def test_a_client_takes_only_its_own_answers(state):
    desk = Desk()
    other = PlannerClient(desk.handle, ROBOT.channels, pump=False, client_id="other")
    mine, theirs = desk.client.posture(state, "nominal"), other.posture(state, "moonwalk")
    desk.handle.publish(ROBOT.channels.planner_response, b"\x00not a response")
    desk.deliver()
    desk.work()
    assert mine.result(timeout=0).ok
    assert "no posture 'moonwalk'" in theirs.result(timeout=0).error
    assert desk.client.refusals.count(ROBOT.channels.planner_response) == 1
    assert desk.client.pending == other.pending == 0


# --- the planner as its own process (in the LCM sandbox) ----------------------------------------------


class PlannerProcess:
    """The planner as ``drake-director planner`` runs it, shared by a module's
    tests (it starts in about a second); ``start`` again after a test killed it."""

    def __init__(self):
        if os.environ.get(SANDBOX_MARKER) != "1":
            pytest.fail("these tests send LCM multicast between processes: run them inside the sandbox, "
                        "e.g. python3 tools/lcm_sandbox.py .venv/bin/python -m pytest")
        self.proc: subprocess.Popen | None = None
        self.start()

    def start(self) -> None:
        self.stop()
        self.proc = subprocess.Popen([sys.executable, "-m", "drake_director", "planner"],
                                     stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        line = self.proc.stdout.readline()
        assert "requests on PLANNER_REQUEST" in line, line

    @property
    def alive(self) -> bool:
        return self.proc is not None and self.proc.poll() is None

    def signal(self, signum: int) -> None:
        os.kill(self.proc.pid, signum)

    def stop(self) -> None:
        if self.proc is None:
            return
        if self.alive:
            self.signal(signal.SIGCONT)  # a stopped process takes SIGTERM only once it runs again
            self.proc.terminate()
        try:
            self.proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.communicate()
        self.proc = None


@pytest.fixture(scope="module")
def planner_process():
    planner = PlannerProcess()
    yield planner
    planner.stop()


def test_the_planner_process_outlives_a_storm_of_malformed_requests(planner_process, state):
    handle = make_lcm()
    client = PlannerClient(handle, ROBOT.channels, pump=False)
    to_fuzzer: list[planner_response_t] = []

    def on_response(data: bytes) -> None:
        response = planner_response_t.decode(data)
        if response.client_id == "fuzzer":
            to_fuzzer.append(response)

    subscribe(handle, ROBOT.channels.planner_response, on_response)
    for k in range(0, 1000, 100):
        for data in malformed_requests(state, 100, seed=1000 + k):
            handle.publish(CHANNEL, data)
        handle_pending(handle)  # drains what the planner answered the fuzzer so far
    absurd = absurd_requests(state)
    futures = [client.request(msg) for msg, _ in absurd]
    assert pump_until([handle], lambda: all(f.done() for f in futures), 60)
    for future, (_, error) in zip(futures, absurd):
        response = future.result()
        assert not response.ok and (error in response.error or "planner busy" in response.error), response.error
    after = past_busy(handle, lambda: client.posture(state, "hands_ready"))
    assert after.ok, after.error
    assert to_fuzzer  # the storm reached it: what decoded was answered (the rest it counted)
    assert planner_process.alive


def test_two_clients_asking_at_once_each_get_their_own_plan(planner_process, state):
    handle = make_lcm()
    clients = [PlannerClient(handle, ROBOT.channels, pump=False, client_id=name) for name in ("alice", "bob")]
    names = ("hands_ready", "nominal")  # the same arm joints, far apart
    futures = [c.posture(state, name) for c, name in zip(clients, names)]
    assert pump_until([handle], lambda: all(f.done() for f in futures), 60)
    postures = load_postures(ROBOT.postures_path(), ROBOT.joint_names)
    for client, future, name in zip(clients, futures, names):
        response = future.result()
        assert response.ok and response.client_id == client.client_id, response.error
        last = dict(zip(response.trajectory.joint_name, response.trajectory.positions[-1]))
        target = {j: v for j, v in postures[name].items() if j in last}
        assert target, name
        np.testing.assert_allclose([last[j] for j in target], list(target.values()), atol=1e-3, err_msg=name)
    assert max(abs(postures["hands_ready"][j] - postures["nominal"][j]) for j in postures["nominal"]) > 0.5


def test_a_planner_killed_mid_request_fails_the_task_and_a_new_one_serves_continue(planner_process, state):
    from drake_director.core.app import App
    from drake_director.core.task_queue import TaskQueue
    from drake_director.tasks import PlanPosture

    app = App(ROBOT, handle=make_lcm(), request_affordances=False)
    try:
        app.lcm.publish(ROBOT.channels.state, state.encode())
        app.robot_link.wait_for_state(10)
        queue = TaskQueue("plan", [PlanPosture(posture="hands_ready", plan="p", timeout=5.0)], app.task_loop,
                          app=app)
        planner_process.signal(signal.SIGSTOP)  # it takes the request but never answers: then it dies
        queue.start()
        assert wait_until(lambda: app.planner.pending == 1, 10)
        planner_process.signal(signal.SIGKILL)
        planner_process.proc.wait(timeout=10)
        assert queue.wait(30) == "paused"
        assert "posture hands_ready plan from the planner within 5 s" in queue.message, queue.message
        assert queue.statuses() == ["failed"]
        planner_process.start()
        queue.start()  # continue: the failed task runs again
        assert queue.wait(30) == "finished", queue.message
        assert queue.context.store.plans["p"].feasible
    finally:
        app.close()
