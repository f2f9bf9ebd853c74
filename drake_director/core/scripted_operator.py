"""A scripted operator: answers a queue's prompts by rules, for headless
runs, tests and experiments. Each answer is recorded like a person's."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from drake_director.core.task_queue import QueueEvent, TaskQueue


@dataclass
class Rule:
    """Answer ``answer`` to prompts whose message matches ``pattern``, at
    most ``times`` times (None: always)."""

    pattern: str
    answer: str | None = "accept"
    times: int | None = None
    used: int = 0

    def matches(self, message: str) -> bool:
        return (self.times is None or self.used < self.times) and re.search(self.pattern, message) is not None


@dataclass
class ScriptedOperator:
    """Rules are tried in order; with no match the ``default`` answers. A
    prompt nothing fits (or whose choices lack the answer) waits, as it would
    for a person who is away."""

    rules: list[Rule] = field(default_factory=list)
    default: str | None = "accept"
    name: str = "scripted operator"
    answered: list[tuple[str, str]] = field(default_factory=list)

    def attach(self, queue: TaskQueue) -> "ScriptedOperator":
        queue.connect(lambda event: self._on_event(queue, event))
        return self

    def _on_event(self, queue: TaskQueue, event: QueueEvent) -> None:
        if event.kind != "prompt" or queue.prompt is None:
            return
        prompt = queue.prompt
        answer = self.default
        for rule in self.rules:
            if rule.matches(prompt.message):
                rule.used += 1
                answer = rule.answer
                break
        if answer is None or answer not in prompt.choices:
            return  # no rule fits: the prompt waits, as for a person who is away
        self.answered.append((prompt.message, answer))
        queue.answer(answer, by=self.name, prompt_id=prompt.id)


__all__ = ["Rule", "ScriptedOperator"]
