"""Tasks: the steps of a task queue, and how one is run.

A task is a ``Task`` subclass (a dataclass whose fields are its parameters
and whose ``run(ctx)`` does the work), or any callable, generator function
or coroutine function wrapped by ``as_task``. It succeeds by returning
(anything but False) and fails by returning False or raising; ``TaskFailed``
carries the message the operator reads. A generator gives the loop a turn at
each ``yield``; what it yields is awaited: None (one turn), a number of
seconds, another task (run as a sub-task), a future or an awaitable.
Parameters may be literals or ``Param("side")``, read from the task
sequence's parameters when the task runs, so the panel can change them.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import dataclasses
import inspect
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, ClassVar

from drake_director.core.properties import PropertyError, PropertySet

if TYPE_CHECKING:
    from drake_director.core.task_context import TaskContext


class TaskFailed(Exception):
    """A task's failure; its message is shown to the operator in red.
    ``retry_from``: the task (its name or path) that continuing runs from,
    when the cure is to do an earlier step again (the door's press, when the
    swing found it still latched); empty, the failed task itself."""

    def __init__(self, message: str = "", *, retry_from: str = ""):
        super().__init__(message)
        self.retry_from = retry_from


@dataclass(frozen=True)
class Param:
    """A reference to a task-sequence parameter, resolved at run time."""

    name: str

    def __str__(self) -> str:
        return "{" + self.name + "}"


@dataclass(frozen=True)
class Template:
    """Text built from task-sequence parameters at run time, e.g.
    ``Template("stance_{hand}")``: a frame name that follows the chosen hand."""

    text: str

    def __str__(self) -> str:
        return self.text


@dataclass(frozen=True)
class Other:
    """The other choice of a two-choice parameter, resolved at run time:
    ``Other("hand")`` is the second hand of a two-handed task (one hand on
    the handle, the other pushing), so the one ``hand`` toggle switches both."""

    name: str

    def __str__(self) -> str:
        return "{not " + self.name + "}"


_PLACEHOLDER = re.compile(r"\{(\w+)\}")


def fill_in(text: str, values: Mapping[str, Any]) -> str:
    """``text`` with each ``{name}`` of a known parameter replaced by its
    value (numbers as %g), unknown ones left as they are: how a task's name
    built from ``Param`` or ``Template`` fields reads for the operator
    ("plan footsteps to wheel stance_left")."""

    def value(match: re.Match) -> str:
        if match.group(1) not in values:
            return match.group(0)
        v = values[match.group(1)]
        return f"{v:g}" if isinstance(v, float) else str(v)
    return _PLACEHOLDER.sub(value, text)


@dataclass(kw_only=True)
class Task:
    """Base of the task library. Class flags tell the sequence checker what a
    kind of task does: ``commits_motion`` moves the robot (an approval must
    come before it, unless the task is flagged ``autonomous``);
    ``plans_motion`` makes the plan its ``plan`` field names; ``asks_operator``
    is a prompt; ``approves_plan`` asks for the approval of its ``plan``;
    ``commits_plan`` sends its ``plan`` to the robot."""

    name: str = ""
    autonomous: bool = False
    commits_motion: ClassVar[bool] = False
    plans_motion: ClassVar[bool] = False
    asks_operator: ClassVar[bool] = False
    approves_plan: ClassVar[bool] = False
    commits_plan: ClassVar[bool] = False

    def __post_init__(self) -> None:
        if not self.name:
            self.name = self.default_name()

    def default_name(self) -> str:
        return type(self).__name__

    def run(self, ctx: "TaskContext") -> Any:
        raise NotImplementedError(f"{type(self).__name__} does not implement run(ctx)")

    def value(self, ctx: "TaskContext", field_name: str) -> Any:
        """A parameter's value, with ``Param`` references resolved."""
        value = getattr(self, field_name)
        if isinstance(value, Param):
            if ctx.params is None or value.name not in ctx.params:
                raise TaskFailed(f"{self.name}: the sequence has no parameter '{value.name}'")
            return ctx.params.get(value.name)
        if isinstance(value, Other):
            if ctx.params is None or value.name not in ctx.params:
                raise TaskFailed(f"{self.name}: the sequence has no parameter '{value.name}'")
            choices = ctx.params.property(value.name).choices or ()
            if len(choices) != 2:
                raise TaskFailed(f"{self.name}: '{value.name}' has {len(choices)} choices; the other of "
                                 "them is defined for two")
            return choices[1] if ctx.params.get(value.name) == choices[0] else choices[0]
        if isinstance(value, Template):
            try:
                return value.text.format_map(ctx.params.values() if ctx.params is not None else {})
            except (KeyError, IndexError, ValueError) as error:
                raise TaskFailed(f"{self.name}: '{value.text}' names a parameter the sequence does not "
                                 f"have ({error})") from None
        return value

    def parameters(self) -> PropertySet:
        """The task's parameters as properties (for the panel). Literal
        values are editable and write back; references show as read-only."""
        props = PropertySet(owner=self.name)
        for f in dataclasses.fields(self):
            if f.name in ("name",) or not f.init:
                continue
            value = getattr(self, f.name)
            if isinstance(value, (Param, Template, Other)):
                props.add(f.name, str(value), kind="str", read_only=True)
            elif isinstance(value, (bool, int, float, str)):
                props.add(f.name, value, **f.metadata.get("property", {}))
        props.connect(lambda _p, name, _old, new: setattr(self, name, new))
        return props


def choice(default: str, choices: tuple[str, ...]) -> Any:
    """A dataclass field edited as a choice in the panel."""
    return field(default=default, metadata={"property": {"choices": choices}})


def number(default: float, **attributes: Any) -> Any:
    return field(default=default, metadata={"property": attributes})


class FunctionTask(Task):
    """A plain callable, generator function or coroutine function as a task;
    it is given the context when it takes an argument."""

    def __init__(self, fn: Callable[..., Any], name: str = "", *, autonomous: bool = False):
        self.fn = fn
        super().__init__(name=name or getattr(fn, "__name__", "task"), autonomous=autonomous)

    def run(self, ctx: "TaskContext") -> Any:
        try:
            takes_context = len(inspect.signature(self.fn).parameters) > 0
        except (TypeError, ValueError):
            takes_context = False
        return self.fn(ctx) if takes_context else self.fn()

    def __repr__(self) -> str:
        return f"FunctionTask({self.name!r})"


def as_task(work: Task | Callable[..., Any], name: str = "") -> Task:
    if isinstance(work, Task):
        return work
    if callable(work):
        return FunctionTask(work, name)
    raise PropertyError(f"{work!r} is not a task: give a Task, a function, a generator function "
                        f"or a coroutine function")


@dataclass
class TaskGroup:
    """A folder of the task tree; the queue runs its leaves in order."""

    name: str
    children: list[Any] = field(default_factory=list)

    def leaves(self, prefix: str = "") -> list[tuple[str, Task]]:
        """(path, task) for every task below, in order."""
        path = f"{prefix}{self.name}/" if self.name else prefix
        out: list[tuple[str, Task]] = []
        for child in self.children:
            if isinstance(child, TaskGroup):
                out += child.leaves(path)
            else:
                task = as_task(child)
                out.append((f"{path}{task.name}", task))
        return out


async def execute(task: Task, ctx: "TaskContext") -> Any:
    """Runs one task to its end; raises TaskFailed when it fails."""
    result = await _drive(task.run(ctx), ctx)
    if result is False:
        raise TaskFailed(f"{task.name} failed")
    return result


async def _drive(result: Any, ctx: "TaskContext") -> Any:
    if inspect.isawaitable(result):
        return await _drive(await result, ctx)
    if inspect.isgenerator(result):
        sent: Any = None
        try:
            while True:
                try:
                    yielded = result.send(sent)
                except StopIteration as stop:
                    return stop.value
                sent = await _await(yielded, ctx)
        finally:
            result.close()
    return result


async def _await(yielded: Any, ctx: "TaskContext") -> Any:
    if yielded is None:
        await asyncio.sleep(0)
        return None
    if isinstance(yielded, bool):
        raise TaskFailed(f"a task yielded {yielded!r}; yield None, seconds, a task or a future")
    if isinstance(yielded, (int, float)):
        await asyncio.sleep(float(yielded))
        return None
    if isinstance(yielded, Task):
        return await execute(yielded, ctx)
    if isinstance(yielded, concurrent.futures.Future):
        return await asyncio.wrap_future(yielded)
    if inspect.isawaitable(yielded):
        return await yielded
    raise TaskFailed(f"a task yielded {yielded!r}; yield None, seconds, a task or a future")


__all__ = ["FunctionTask", "Other", "Param", "Task", "TaskFailed", "TaskGroup", "Template", "as_task", "choice", "execute",
           "fill_in", "number"]
