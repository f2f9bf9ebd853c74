"""The task queue's semantics, as traces: after each control, every task's
status and the queue's state are asserted."""

from __future__ import annotations

import asyncio
import threading
import time

import pytest

from drake_director.core.task_loop import TaskLoop
from drake_director.core.task_queue import QueueError, QueueSet, TaskQueue
from drake_director.core.tasks import Task, TaskFailed, TaskGroup, as_task


@pytest.fixture
def loop():
    task_loop = TaskLoop()
    yield task_loop
    task_loop.close()


class Script:
    """Tasks whose outcomes the test scripts; ``runs`` counts starts."""

    def __init__(self):
        self.runs: dict[str, int] = {}
        self.order: list[str] = []
        self.fail_times: dict[str, int] = {}
        self.gates: dict[str, threading.Event] = {}

    def task(self, name: str, kind: str = "plain"):
        def body():
            self.runs[name] = self.runs.get(name, 0) + 1
            self.order.append(name)
            if self.fail_times.get(name, 0) > 0:
                self.fail_times[name] -= 1
                raise TaskFailed(f"{name} could not do it")

        if kind == "plain":
            fn = body
        elif kind == "generator":
            def fn():
                body()
                for _ in range(3):
                    yield
        elif kind == "coroutine":
            async def fn():
                body()
                await asyncio.sleep(0)
        elif kind == "gated":  # runs until the test opens its gate
            gate = self.gates.setdefault(name, threading.Event())

            def fn():
                body()
                while not gate.is_set():
                    yield 0.005
        fn.__name__ = name
        return as_task(fn)


def statuses(queue: TaskQueue) -> str:
    letters = {"pending": ".", "running": "R", "succeeded": "S", "failed": "F", "skipped": "K"}
    return "".join(letters[s] for s in queue.statuses())


def wait_until(condition, timeout=5.0):
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.002)


def make(loop, script, names, kinds=None):
    kinds = kinds or {}
    return TaskQueue("q", [script.task(n, kinds.get(n, "plain")) for n in names], loop)


@pytest.mark.parametrize("kind", ["plain", "generator", "coroutine"])
def test_runs_every_kind_of_task_in_order(loop, kind):
    script = Script()
    queue = make(loop, script, "abc", {n: kind for n in "abc"})
    queue.start()
    assert queue.wait(5) == "finished"
    assert statuses(queue) == "SSS" and script.order == list("abc")
    assert [r.outcome for r in queue.records] == ["succeeded"] * 3
    assert all(r.ended >= r.started for r in queue.records)


def test_failure_pauses_and_resume_reruns_the_failed_task(loop):
    script = Script()
    script.fail_times["b"] = 1
    queue = make(loop, script, "abc")
    queue.start()
    assert queue.wait(5) == "paused"
    assert statuses(queue) == "SF." and queue.head == 1
    assert "b could not do it" in queue.message
    queue.resume()
    assert queue.wait(5) == "finished"
    assert statuses(queue) == "SSS" and script.runs == {"a": 1, "b": 2, "c": 1}
    assert [r.outcome for r in queue.records] == ["succeeded", "failed", "succeeded", "succeeded"]


def test_selecting_another_task_after_a_failure_resumes_there(loop):
    script = Script()
    script.fail_times["b"] = 1
    queue = make(loop, script, "abcd")
    queue.start()
    queue.wait(5)
    queue.select("d")
    queue.resume()
    assert queue.wait(5) == "finished"
    assert statuses(queue) == "SF.S" and script.order == ["a", "b", "d"]


def test_skip_passes_over_the_head(loop):
    script = Script()
    queue = make(loop, script, "abc")
    queue.skip()
    assert statuses(queue) == "K.." and queue.head == 1
    queue.start()
    assert queue.wait(5) == "finished"
    assert statuses(queue) == "KSS" and "a" not in script.runs
    assert queue.records[0].outcome == "skipped"


def test_skip_while_running_interrupts_and_goes_on(loop):
    script = Script()
    queue = make(loop, script, "abc", {"a": "gated"})
    queue.start()
    wait_until(lambda: script.runs.get("a") == 1)
    queue.skip()
    assert queue.wait(5) == "finished"
    assert statuses(queue) == "KSS"


def test_step_runs_one_task_then_pauses(loop):
    script = Script()
    queue = make(loop, script, "abc")
    queue.step()
    assert queue.wait(5) == "paused" and statuses(queue) == "S.."
    queue.step()
    assert queue.wait(5) == "paused" and statuses(queue) == "SS."
    queue.step()
    assert queue.wait(5) == "finished" and statuses(queue) == "SSS"


def test_breakpoint_pauses_before_its_task_and_continue_runs_it(loop):
    script = Script()
    queue = make(loop, script, "abc")
    queue.set_breakpoint("b")
    queue.start()
    assert queue.wait(5) == "paused" and statuses(queue) == "S.." and "breakpoint" in queue.message
    queue.start()
    assert queue.wait(5) == "finished" and statuses(queue) == "SSS"
    assert script.runs["b"] == 1


def test_an_exception_pauses_with_its_type_and_message(loop):
    def broken():
        return {}["missing"]

    queue = TaskQueue("q", [as_task(broken)], loop)
    queue.start()
    assert queue.wait(5) == "paused"
    assert statuses(queue) == "F" and "KeyError" in queue.message and "missing" in queue.message


def test_returning_false_fails(loop):
    queue = TaskQueue("q", [as_task(lambda: False, "refuses")], loop)
    queue.start()
    assert queue.wait(5) == "paused" and statuses(queue) == "F" and "refuses failed" in queue.message


def test_pause_during_a_long_task_interrupts_it_and_resume_restarts_it(loop):
    script = Script()
    queue = make(loop, script, "ab", {"a": "gated"})
    queue.start()
    wait_until(lambda: script.runs.get("a") == 1)
    queue.pause()
    assert queue.wait(5) == "paused" and statuses(queue) == ".."
    assert queue.records[-1].outcome == "interrupted"
    script.gates["a"].set()
    queue.resume()
    assert queue.wait(5) == "finished"
    assert script.runs == {"a": 2, "b": 1}


def test_task_tree_runs_leaves_in_order_with_paths(loop):
    script = Script()
    tree = TaskGroup("valve", [script.task("fit"), TaskGroup("walk", [script.task("plan"), script.task("go")]),
                               script.task("turn")])
    queue = TaskQueue("q", tree, loop)
    assert [e.path for e in queue.entries] == ["valve/fit", "valve/walk/plan", "valve/walk/go", "valve/turn"]
    queue.start()
    assert queue.wait(5) == "finished" and script.order == ["fit", "plan", "go", "turn"]


def test_generators_run_sub_tasks_and_await_futures(loop):
    seen = []

    class Child(Task):
        def run(self, ctx):
            seen.append("child")
            return 42

    def parent():
        value = yield Child()
        seen.append(value)
        import concurrent.futures
        future = concurrent.futures.Future()
        threading.Timer(0.01, future.set_result, ["done"]).start()
        seen.append((yield future))

    queue = TaskQueue("q", [as_task(parent)], loop)
    queue.start()
    assert queue.wait(5) == "finished" and seen == ["child", 42, "done"]


def test_events_trace_a_run(loop):
    script = Script()
    script.fail_times["b"] = 1
    queue = make(loop, script, "ab")
    events = []
    queue.connect(lambda e: events.append((e.kind, e.index, e.state)))
    queue.start()
    queue.wait(5)
    assert events == [("state", 0, "running"), ("task_started", 0, "running"), ("task_ended", 0, "running"),
                      ("task_started", 1, "running"), ("task_ended", 1, "running"), ("state", 1, "paused")]


def test_controls_that_do_not_apply_say_what_to_do(loop):
    script = Script()
    queue = make(loop, script, "a", {"a": "gated"})
    queue.start()
    wait_until(lambda: script.runs.get("a") == 1)
    with pytest.raises(QueueError, match="already running"):
        queue.start()
    with pytest.raises(QueueError, match="pause queue 'q' before selecting"):
        queue.select(0)
    with pytest.raises(QueueError, match="not asking anything"):
        queue.answer("accept")
    script.gates["a"].set()
    assert queue.wait(5) == "finished"
    with pytest.raises(QueueError, match="no task left"):
        queue.start()
    with pytest.raises(QueueError, match="has no task 'zz'"):
        queue.select("zz")


def test_a_panel_runs_one_queue_at_a_time(loop):
    script = Script()
    panel = QueueSet()
    first = panel.add(make(loop, script, "a", {"a": "gated"}))
    second = panel.add(TaskQueue("other", [script.task("b")], loop))
    panel.start("q")
    wait_until(lambda: script.runs.get("a") == 1)
    with pytest.raises(QueueError, match="queue 'q' is running; pause it"):
        panel.start("other")
    first.pause()
    first.wait(5)
    panel.start("other")
    assert second.wait(5) == "finished"


# -- prompts ---------------------------------------------------------------------------
def prompt_queue(loop, **kwargs):
    answers = []

    async def ask(ctx):
        answers.append(await ctx.prompt("Is the fit good?", **kwargs))

    return TaskQueue("q", [as_task(ask, "ask")], loop), answers


def test_prompt_accept_records_who_and_when(loop):
    queue, answers = prompt_queue(loop)
    queue.start()
    wait_until(lambda: queue.prompt is not None)
    assert queue.prompt.message == "Is the fit good?" and queue.prompt.choices == ("accept", "reject")
    queue.answer("accept", by="alice", prompt_id=queue.prompt.id)
    assert queue.wait(5) == "finished" and answers == ["accept"]
    record = queue.records[0].prompts[0]
    assert record.answer == "accept" and record.resolved_by == "alice"
    assert record.asked_at <= record.resolved_at <= queue.records[0].ended


def test_prompt_reject_is_the_tasks_to_interpret(loop):
    async def approve(ctx):
        if await ctx.prompt("Approve?") != "accept":
            raise TaskFailed("the operator rejected the plan")

    queue = TaskQueue("q", [as_task(approve, "approve")], loop)
    queue.start()
    wait_until(lambda: queue.prompt is not None)
    with pytest.raises(QueueError, match="answer one of accept, reject"):
        queue.answer("maybe")
    queue.answer("reject")
    assert queue.wait(5) == "paused" and "rejected" in queue.message


def test_prompt_timeout_answers_the_default(loop):
    queue, answers = prompt_queue(loop, timeout=0.05, default="reject")
    queue.start()
    assert queue.wait(5) == "finished" and answers == ["reject"]
    assert queue.records[0].prompts[0].resolved_by == "timeout"


def test_prompt_timeout_without_default_fails(loop):
    queue, answers = prompt_queue(loop, timeout=0.05)
    queue.start()
    assert queue.wait(5) == "paused" and "no answer" in queue.message and answers == []


def test_pausing_cancels_the_prompt(loop):
    queue, answers = prompt_queue(loop)
    queue.start()
    wait_until(lambda: queue.prompt is not None)
    queue.pause()
    assert queue.wait(5) == "paused" and queue.prompt is None
    assert queue.records[0].prompts[0].resolved_by == "cancelled"


# -- skips keep their record; controls from listeners --------------------------------------
def test_skip_while_running_keeps_the_runs_record(loop):
    async def ask_twice(ctx):
        await ctx.prompt("Fit ok?")
        await ctx.prompt("Walk?")

    queue = TaskQueue("q", [as_task(ask_twice, "ask"), as_task(lambda: None, "next")], loop)
    queue.start()
    wait_until(lambda: queue.prompt is not None)
    queue.answer("accept", by="alice", prompt_id=queue.prompt.id)
    wait_until(lambda: queue.prompt is not None and queue.prompt.message == "Walk?")
    queue.skip()
    assert queue.wait(5) == "finished" and statuses(queue) == "KS"
    skipped, after = queue.records
    assert (skipped.path, skipped.outcome, after.outcome) == ("ask", "skipped", "succeeded")
    assert skipped.ended >= skipped.prompts[0].resolved_at >= skipped.prompts[0].asked_at >= skipped.started
    assert [(p.answer, p.resolved_by) for p in skipped.prompts] == [("accept", "alice"), (None, "cancelled")]


def on_event(queue, kind, index, control):
    """Calls ``control()`` from the listener of the first ``kind`` event at ``index``."""
    done = []

    def listener(event):
        if event.kind == kind and event.index == index and not done:
            done.append(event)
            control()

    queue.connect(listener)
    return done


def test_a_pause_from_a_task_started_listener_stops_that_task(loop):
    script = Script()
    queue = make(loop, script, "abc", {"b": "gated"})
    on_event(queue, "task_started", 1, lambda: queue.pause("seen b start"))
    queue.start()
    # The queue reads paused only once b has stopped: b never ran, it is pending again.
    assert queue.wait(5) == "paused" and statuses(queue) == "S.." and queue.message == "seen b start"
    assert "b" not in script.runs and queue.records[-1].outcome == "interrupted"
    script.gates["b"].set()
    queue.resume()
    assert queue.wait(5) == "finished" and script.order == ["a", "b", "c"]


def test_a_skip_from_a_task_started_listener_skips_that_task(loop):
    script = Script()
    queue = make(loop, script, "abc", {"b": "gated"})
    on_event(queue, "task_started", 1, queue.skip)
    queue.start()
    assert queue.wait(5) == "finished" and statuses(queue) == "SKS" and script.order == ["a", "c"]
    assert [r.outcome for r in queue.records] == ["succeeded", "skipped", "succeeded"]


def test_controls_from_a_task_ended_listener_act_on_the_next_task(loop):
    script = Script()
    queue = make(loop, script, "abcd")
    on_event(queue, "task_ended", 0, queue.skip)
    on_event(queue, "task_ended", 2, queue.pause)
    queue.start()
    assert queue.wait(5) == "paused" and statuses(queue) == "SKS." and queue.head == 3
    queue.resume()
    assert queue.wait(5) == "finished" and script.order == ["a", "c", "d"]


def test_a_continue_from_a_state_listener_runs_one_runner(loop):
    script = Script()
    script.fail_times["b"] = 1
    queue = make(loop, script, "abc")
    on_event(queue, "state", 1, queue.start)  # the failure's pause: the listener continues at once
    queue.start()
    assert queue.wait(5) == "finished" and script.order == ["a", "b", "b", "c"]
    assert [r.outcome for r in queue.records] == ["succeeded", "failed", "succeeded", "succeeded"]


def test_a_listener_that_raises_does_not_stop_the_queue(loop):
    script = Script()
    queue = make(loop, script, "abc")

    def broken(event):
        raise RuntimeError("listener bug")

    queue.connect(broken)
    queue.start()
    assert queue.wait(5) == "finished" and statuses(queue) == "SSS"
