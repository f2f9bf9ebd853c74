"""The API every task is written against: ``TaskContext``.

A task sees the app, its sequence's parameters, what the tasks before it
left in the queue's ``TaskStore`` (plans, fits, the operator's hints), and
the host that runs it: prompts, waits on the host's clock and the log. The
host is a small interface (``TaskHost``) that the task queue implements;
tests or other runners may implement it too.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, Protocol

from drake_director.core.clock import Clock
from drake_director.core.tasks import Task, TaskFailed, execute

if TYPE_CHECKING:
    import numpy as np
    from pydrake.math import RigidTransform

    from drake_director.core.fitting import FitResult
    from drake_director.core.plan_lifecycle import Plan
    from drake_director.core.properties import PropertySet


class PromptAnswer(Protocol):
    """What the host remembers of the last prompt: who resolved it."""

    resolved_by: str


class TaskHost(Protocol):
    """What runs a task: the task queue."""

    clock: Clock

    @property
    def last_prompt(self) -> PromptAnswer | None: ...

    async def ask(self, message: str, choices: tuple[str, ...], timeout: float | None,
                  default: str | None) -> str: ...

    def log(self, message: str) -> None: ...


@dataclass
class TaskStore:
    """What the tasks of one queue hand one another, each kind by its own key.

    ``plans``: by the tasks' ``plan`` parameter (a planning task writes, an
    approval, commit or wait reads); ``fits``: the last fit of each
    affordance; ``hints``: the operator's hints (clicks) for an affordance's
    next fit, used once; ``turn_starts``: where a hand was about an
    affordance's axis when its turn was planned (unit vector);
    ``turn_rests``: where the hand was about an affordance's axis (by
    affordance and axis frame) when it first turned it since the gripper
    last closed: the object's rest, which a turn ``from_rest`` is measured
    from; ``turns_done``: how far an affordance's last finished turn went (rad,
    measured from the hand); ``turn_progress``: how far a turn made in
    several grasps has gone so far (rad), so that a resumed one goes on
    from there; ``held``: the objects a hand holds, by affordance (the hand,
    and the object's pose in its grasp frame)."""

    plans: dict[str, "Plan"] = field(default_factory=dict)
    fits: dict[str, "FitResult"] = field(default_factory=dict)
    hints: dict[str, dict[str, Any]] = field(default_factory=dict)
    turn_starts: dict[str, "np.ndarray"] = field(default_factory=dict)
    turn_rests: dict[tuple[str, str], "np.ndarray"] = field(default_factory=dict)
    turns_done: dict[str, float] = field(default_factory=dict)
    turn_progress: dict[str, float] = field(default_factory=dict)
    held: dict[str, tuple[str, "RigidTransform"]] = field(default_factory=dict)

    def plan(self, key: str) -> "Plan":
        """The plan under ``key``; a task failure the operator can act on if none."""
        plan = self.plans.get(key)
        if plan is None:
            raise TaskFailed(f"there is no '{key}' plan yet: run its planning task first")
        return plan

    def take_hints(self, affordance: str) -> dict[str, Any]:
        """The hints for ``affordance``'s fit (empty if none), used up."""
        return self.hints.pop(affordance, {})


class TaskContext:
    """What a running task sees: the app, the sequence parameters, the
    store shared by the tasks of its queue, prompts, waiting and logging."""

    def __init__(self, host: TaskHost, app: Any = None, params: "PropertySet | None" = None,
                 store: TaskStore | None = None):
        self.host = host
        self.app = app
        self.params = params
        self.store = store if store is not None else TaskStore()

    @property
    def clock(self) -> Clock:
        return self.host.clock

    async def prompt(self, message: str, choices: tuple[str, ...] = ("accept", "reject"), *,
                     timeout: float | None = None, default: str | None = None) -> str:
        """Asks the operator; returns the chosen answer. With a timeout, the
        default answers when no one does (no default: the task fails)."""
        return await self.host.ask(message, tuple(choices), timeout, default)

    async def sleep(self, seconds: float) -> None:
        await self.clock.sleep_until(self.clock.now() + seconds)

    async def wait_for(self, condition: Callable[[], bool], timeout: float, *, poll: float = 0.01,
                       what: str = "the condition") -> None:
        deadline = self.clock.now() + timeout
        while not condition():
            if self.clock.now() > deadline:
                raise TaskFailed(f"timed out after {timeout:g} s waiting for {what}")
            await self.clock.next_tick(poll)

    async def result(self, future: concurrent.futures.Future | asyncio.Future, timeout: float | None = None,
                     *, what: str = "the answer") -> Any:
        wrapped = asyncio.wrap_future(future) if isinstance(future, concurrent.futures.Future) else future
        if timeout is None:
            return await asyncio.shield(wrapped)
        if not await self.clock.until_done(wrapped, self.clock.now() + timeout):
            future.cancel()  # (whoever would answer it stops waiting for the answer too)
            raise TaskFailed(f"no {what} within {timeout:g} s")
        return wrapped.result()

    async def run(self, task: Task) -> Any:
        """Runs a sub-task inline."""
        return await execute(task, self)

    def child(self, params: "PropertySet | None") -> "TaskContext":
        """A context for a nested sequence: its own parameters, the same
        host, app and store."""
        return TaskContext(self.host, self.app, params, self.store)

    @property
    def answered_by(self) -> str:
        """Who resolved the last prompt (for approvals)."""
        last = self.host.last_prompt
        return last.resolved_by if last is not None else ""

    def log(self, message: str) -> None:
        self.host.log(message)


__all__ = ["TaskContext", "TaskHost", "TaskStore"]
