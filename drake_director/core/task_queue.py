"""The asynchronous task queue (the paper's section 3.3).

Only the head task is active. A failure (False, TaskFailed or any
exception) pauses the queue with a message; continuing re-runs the failed
task from its start (or the earlier task its failure names, ``retry_from``),
unless the operator selected another task first.
Pausing during a task interrupts it (it re-runs from its start too). Step
runs one task; skip passes over the head; a breakpoint pauses before its
task. Events go to listeners for the UI, and every run of a task leaves a
record (start, end, outcome, the prompts it asked and who answered when):
the raw data of task-time analytics.

Control calls are thread-safe: from another thread they are handed to the
queue's TaskLoop. Listeners run on the loop's thread and may call controls
too: each event goes out once the queue's state, head and records say what
the event does (a task is under way from its task_started on, so a pause or
skip from that listener stops that task), and a listener that raises is
logged, never left to stop the queue's runner.
"""

from __future__ import annotations

import asyncio
import itertools
import logging
import time
import traceback
from dataclasses import dataclass, field
from typing import Any, Callable, Literal

from drake_director.core.clock import Clock, WallClock
from drake_director.core.properties import PropertySet
from drake_director.core.task_context import TaskContext
from drake_director.core.task_loop import TaskLoop
from drake_director.core.tasks import Task, TaskFailed, TaskGroup, execute

_log = logging.getLogger(__name__)

QueueState = Literal["idle", "running", "paused", "finished"]
TaskStatus = Literal["pending", "running", "succeeded", "failed", "skipped"]


class QueueError(RuntimeError):
    """A control the queue cannot take now; the message says what to do."""


@dataclass
class PromptRecord:
    message: str
    choices: tuple[str, ...]
    asked_at: float
    answer: str | None = None
    resolved_by: str = ""      # "operator", a script's name, "timeout" or "cancelled"
    resolved_at: float | None = None


@dataclass
class TaskRecord:
    """One run of one task."""

    index: int
    path: str
    started: float
    ended: float | None = None
    outcome: str = "running"   # succeeded, failed, interrupted, skipped
    message: str = ""
    prompts: list[PromptRecord] = field(default_factory=list)


@dataclass(frozen=True)
class QueueEvent:
    """kind: state, task_started, task_ended, prompt, prompt_resolved, log,
    selected, breakpoint."""

    kind: str
    queue: str
    index: int = -1
    path: str = ""
    message: str = ""
    state: str = ""
    time: float = 0.0


@dataclass
class Entry:
    path: str
    task: Task
    status: TaskStatus = "pending"
    breakpoint: bool = False
    message: str = ""


class Prompt:
    """A question to the operator; the task waits until it is answered."""

    _ids = itertools.count(1)

    def __init__(self, record: PromptRecord, future: asyncio.Future, default: str | None):
        self.id = next(self._ids)
        self.record = record
        self.future = future
        self.default = default

    @property
    def message(self) -> str:
        return self.record.message

    @property
    def choices(self) -> tuple[str, ...]:
        return self.record.choices


class TaskQueue:
    """A queue of tasks from a list or a TaskGroup tree."""

    def __init__(self, name: str, tasks: TaskGroup | list, loop: TaskLoop, *, app: Any = None,
                 params: PropertySet | None = None, clock: Clock | None = None):
        self.name = name
        root = tasks if isinstance(tasks, TaskGroup) else TaskGroup("", list(tasks))
        self.entries = [Entry(path, task) for path, task in root.leaves()]
        self.loop = loop
        self.clock: Clock = clock if clock is not None else WallClock()
        self.context = TaskContext(self, app, params)
        self.state: QueueState = "idle"
        self.head = 0
        self.message = ""
        self.records: list[TaskRecord] = []
        self.prompt: Prompt | None = None
        self.last_prompt: PromptRecord | None = None
        self._listeners: list[Callable[[QueueEvent], None]] = []
        self._runner: asyncio.Task | None = None
        self._current: asyncio.Task | None = None
        self._past_breakpoint = -1
        self._step_only = False
        self._skip_running = False
        self._pause_message: str | None = None  # a pause waiting for the running task to stop
        self._retry_from: int | None = None  # where a failure asked continuing to start
        self._record: TaskRecord | None = None

    # -- observation -----------------------------------------------------------
    def connect(self, listener: Callable[[QueueEvent], None]) -> Callable[[], None]:
        self._listeners.append(listener)
        return lambda: self._listeners.remove(listener) if listener in self._listeners else None

    def _emit(self, kind: str, index: int = -1, message: str = "") -> None:
        path = self.entries[index].path if 0 <= index < len(self.entries) else ""
        event = QueueEvent(kind, self.name, index, path, message, self.state, self.clock.now())
        for listener in list(self._listeners):
            try:
                listener(event)
            except Exception:  # a listener's bug must not stop the runner mid-transition
                _log.exception("queue '%s': a listener of %s events raised (the queue goes on)", self.name, kind)

    def statuses(self) -> list[TaskStatus]:
        return [e.status for e in self.entries]

    def index_of(self, path_or_name: str) -> int:
        for k, e in enumerate(self.entries):
            if e.path == path_or_name or e.task.name == path_or_name:
                return k
        raise QueueError(f"queue '{self.name}' has no task '{path_or_name}'; it has: "
                         f"{', '.join(e.path for e in self.entries)}")

    @property
    def running(self) -> bool:
        return self.state == "running"

    # -- control (thread-safe) ---------------------------------------------------
    def start(self) -> None:
        """Runs from the head (``continue``): after a failure the failed task
        again, after a selection the selected task."""
        self.loop.call(self._start, False)

    resume = start

    def step(self) -> None:
        """Runs the head task only, then pauses."""
        self.loop.call(self._start, True)

    def pause(self, message: str = "paused by the operator") -> None:
        self.loop.call(self._pause, message)

    def skip(self) -> None:
        """Passes over the head task (interrupting it when it runs)."""
        self.loop.call(self._skip)

    def select(self, index_or_path: int | str) -> None:
        """Makes a task the head; the next start runs from there."""
        self.loop.call(self._select, index_or_path)

    def set_breakpoint(self, index_or_path: int | str, on: bool = True) -> None:
        self.loop.call(self._set_breakpoint, index_or_path, on)

    def answer(self, choice: str, by: str = "operator", prompt_id: int | None = None) -> None:
        """Answers the active prompt (``prompt_id`` guards against answering
        a newer prompt than the one the operator saw)."""
        self.loop.call(self._answer, choice, by, prompt_id)

    def reset(self) -> None:
        """Back to the first task, everything pending."""
        self.loop.call(self._reset)

    def wait(self, timeout: float | None = None) -> QueueState:
        """Blocks (off the loop) until the queue is not running."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while self.state == "running":
            if deadline is not None and time.monotonic() > deadline:
                raise TimeoutError(f"queue '{self.name}' still running after {timeout} s")
            time.sleep(0.002)
        return self.state

    # -- control (on the loop) ---------------------------------------------------
    def _index(self, index_or_path: int | str) -> int:
        if isinstance(index_or_path, str):
            return self.index_of(index_or_path)
        if not 0 <= index_or_path < len(self.entries):
            raise QueueError(f"queue '{self.name}' has tasks 0..{len(self.entries) - 1}, not {index_or_path}")
        return index_or_path

    def _set_state(self, state: QueueState, message: str = "") -> None:
        self.state = state
        self.message = message
        self._emit("state", self.head, message)

    def _start(self, step_only: bool) -> None:
        if self.state == "running":
            raise QueueError(f"queue '{self.name}' is already running")
        if self.head >= len(self.entries):
            raise QueueError(f"queue '{self.name}' has no task left; select one or reset it")
        self._step_only = step_only
        self._set_state("running")
        self._runner = self.loop.loop.create_task(self._drive())

    def _pause(self, message: str) -> None:
        if self.state != "running":
            return
        if self._current is None:  # between tasks: nothing to interrupt
            self._set_state("paused", message)
            return
        # The queue reads "paused" only once the task has really stopped, so
        # whoever waits on the pause sees the task back to pending.
        self._pause_message = message
        self._current.cancel()

    def _skip(self) -> None:
        if self.head >= len(self.entries):
            raise QueueError(f"queue '{self.name}' has no task left to skip")
        if self._current is not None:
            if self._current.done():  # it ended; the runner has yet to move on: skip what is head then
                self.loop.loop.call_soon(self._skip_soon)
                return
            self._skip_running = True
            self._current.cancel()
            return
        self._mark_skipped(self.head)

    def _skip_soon(self) -> None:
        try:
            self._skip()
        except QueueError as error:
            _log.warning("%s", error)

    def _mark_skipped(self, index: int) -> None:
        entry = self.entries[index]
        entry.status, entry.message = "skipped", ""
        now = self.clock.now()
        self.records.append(TaskRecord(index, entry.path, now, now, "skipped"))
        self._emit("task_ended", index, "skipped")
        self.head = index + 1
        if self.head >= len(self.entries) and self.state != "running":
            self._set_state("finished")

    def _select(self, index_or_path: int | str) -> None:
        if self.state == "running":
            raise QueueError(f"pause queue '{self.name}' before selecting a task")
        self.head = self._index(index_or_path)
        self._past_breakpoint = -1
        self._emit("selected", self.head)
        if self.state == "finished":
            self._set_state("paused", "")

    def _set_breakpoint(self, index_or_path: int | str, on: bool) -> None:
        self.entries[self._index(index_or_path)].breakpoint = on

    def _reset(self) -> None:
        if self.state == "running":
            raise QueueError(f"pause queue '{self.name}' before resetting it")
        for e in self.entries:
            e.status, e.message = "pending", ""
        self.head = 0
        self._set_state("idle")

    def _answer(self, choice: str, by: str, prompt_id: int | None) -> None:
        prompt = self.prompt
        if prompt is None:
            raise QueueError(f"queue '{self.name}' is not asking anything now")
        if prompt_id is not None and prompt_id != prompt.id:
            raise QueueError(f"that prompt was already answered; the question now is: {prompt.message}")
        if choice not in prompt.choices:
            raise QueueError(f"answer one of {', '.join(prompt.choices)}, not '{choice}'")
        self._resolve(prompt, choice, by)

    def _resolve(self, prompt: Prompt, choice: str | None, by: str) -> None:
        prompt.record.answer = choice
        prompt.record.resolved_by = by
        prompt.record.resolved_at = self.clock.now()
        if self.prompt is prompt:
            self.prompt = None
        if not prompt.future.done():
            prompt.future.set_result(choice)
        self._emit("prompt_resolved", self.head, f"{choice} ({by})")

    def log(self, message: str) -> None:
        """A line of the queue's log (a task's ``ctx.log``)."""
        self._emit("log", message=message)

    async def ask(self, message: str, choices: tuple[str, ...], timeout: float | None,
                   default: str | None) -> str:
        if default is not None and default not in choices:
            raise TaskFailed(f"the prompt's default '{default}' is not one of {', '.join(choices)}")
        record = PromptRecord(message, choices, self.clock.now())
        self.last_prompt = record
        if self._record is not None:
            self._record.prompts.append(record)
        prompt = Prompt(record, self.loop.loop.create_future(), default)
        self.prompt = prompt
        self._emit("prompt", self.head, message)
        try:
            if timeout is None:
                return await asyncio.shield(prompt.future)
            if await self.clock.until_done(prompt.future, self.clock.now() + timeout):
                return prompt.future.result()
            if default is None:
                self._resolve(prompt, None, "timeout")
                raise TaskFailed(f"no answer to '{message}' within {timeout:g} s")
            self._resolve(prompt, default, "timeout")
            return default
        except asyncio.CancelledError:
            if not prompt.future.done():
                self._resolve(prompt, None, "cancelled")
            raise

    async def _drive(self) -> None:
        self._skip_running = False
        while self.state == "running":
            if self.head >= len(self.entries):
                self._set_state("finished")
                return
            index, entry = self.head, self.entries[self.head]
            if entry.breakpoint and self._past_breakpoint != index:
                self._past_breakpoint = index
                self._emit("breakpoint", index)
                self._set_state("paused", f"breakpoint before {entry.path}")
                return
            outcome, message = await self._run_entry(index, entry)
            pause, self._pause_message = self._pause_message, None
            if outcome in ("succeeded", "skipped"):
                self.head = index + 1
                self._past_breakpoint = -1
            # Head, status and record are final before the event: a listener's
            # control acts on the queue as the event describes it.
            self._emit("task_ended", index, outcome if not message else f"{outcome}: {message}")
            if self.state != "running":  # a listener paused (or reset) the queue
                return
            if outcome == "failed":
                if self._retry_from is not None:
                    self.head = self._retry_from
                    self._emit("selected", self.head)
                self._set_state("paused", message)
                return
            if outcome == "interrupted":  # by pause: the head stays and re-runs
                self._set_state("paused", pause or "paused by the operator")
                return
            if pause is not None:  # it finished before it could stop
                self._set_state("paused", pause)
                return
            if outcome == "succeeded" and self._step_only:
                if self.head >= len(self.entries):
                    self._set_state("finished")
                else:
                    self._set_state("paused", f"stepped over {entry.path}")
                return

    async def _run_entry(self, index: int, entry: Entry) -> tuple[str, str]:
        """Runs one task and records it; the caller emits its task_ended."""
        entry.status, entry.message = "running", ""
        record = TaskRecord(index, entry.path, self.clock.now())
        self.records.append(record)
        self._record = record
        # The task exists before its task_started goes out, so a pause or a
        # skip from that event's listener stops this task (before its first
        # step) instead of taking the between-tasks path while it runs on.
        self._current = asyncio.current_task().get_loop().create_task(execute(entry.task, self.context))
        self._emit("task_started", index)
        outcome, message = "succeeded", ""
        self._retry_from = None
        try:
            await self._current
        except asyncio.CancelledError:
            if self._skip_running:
                outcome = "skipped"
            else:
                outcome, message = "interrupted", self._pause_message or "interrupted"
            if asyncio.current_task().cancelling():  # the loop itself is closing
                raise
        except TaskFailed as error:
            outcome, message = "failed", str(error) or f"{entry.path} failed"
            if error.retry_from:
                try:
                    self._retry_from = self.index_of(error.retry_from)
                except QueueError as bad:
                    message += f" (and it names no task to go back to: {bad})"
        except Exception as error:  # a bug in a task pauses the queue; it never kills it
            lines = traceback.format_exception(error)
            outcome = "failed"
            message = f"{entry.path} raised {type(error).__name__}: {error}\n{''.join(lines[-3:])}"
        finally:
            self._current = None
            self._record = None
            self._skip_running = False  # a task that swallowed the skip's cancel must not pass it on
        # A skipped run keeps its record (start, prompts, answers): the
        # operator's time in it is real.
        record.ended, record.outcome, record.message = self.clock.now(), outcome, message
        entry.status = {"succeeded": "succeeded", "failed": "failed", "skipped": "skipped"}.get(outcome, "pending")
        entry.message = message
        return outcome, message


class QueueSet:
    """The queues of one task panel: several may be loaded, one runs."""

    def __init__(self):
        self.queues: dict[str, TaskQueue] = {}

    def add(self, queue: TaskQueue) -> TaskQueue:
        if queue.name in self.queues:
            raise QueueError(f"a queue named '{queue.name}' is already loaded")
        self.queues[queue.name] = queue
        return queue

    def running(self) -> TaskQueue | None:
        return next((q for q in self.queues.values() if q.running), None)

    def start(self, name: str, *, step: bool = False) -> TaskQueue:
        queue = self.queues[name]
        other = self.running()
        if other is not None and other is not queue:
            raise QueueError(f"queue '{other.name}' is running; pause it before starting '{name}'")
        queue.step() if step else queue.start()
        return queue


__all__ = ["Entry", "Prompt", "PromptRecord", "QueueError", "QueueEvent", "QueueSet",
           "TaskQueue", "TaskRecord"]
