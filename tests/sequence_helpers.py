"""What the manipulation sequences' structure tests share: the steps a
sequence's one ``hand`` toggle switches, and what they read with it set."""

from __future__ import annotations

from types import SimpleNamespace

from drake_director.core.task_sequence import TaskSequence


def plain_and_planned_steps(sequence: TaskSequence) -> list:
    """Every leaf task, and the planner inside each approved plan (PlanApproveCommit)."""
    leaves = [task for _, task in sequence.tasks.leaves()]
    return leaves + [task.planner for task in leaves if getattr(task, "planner", None) is not None]


def handed_steps(sequence: TaskSequence) -> list:
    """The steps that name a hand (their ``side``)."""
    return [task for task in plain_and_planned_steps(sequence) if hasattr(task, "side")]


def read_with(sequence: TaskSequence, hand: str, task, name: str):
    """``task``'s ``name`` with the sequence's ``hand`` set to ``hand`` (the one toggle)."""
    sequence.params.set("hand", hand)
    return task.value(SimpleNamespace(params=sequence.params), name)
