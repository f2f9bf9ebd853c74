"""A scripted operator for headless runs: what it answers, clicks and nudges,
read from a YAML file (``drake-director run SEQUENCE --operator FILE``).

Each action has a stated cost in operator seconds (OPERATOR_COSTS): the
run holds the answer that long on the robot's clock, so the task record's
"waiting for the operator" is the operator model's time, and the robot's
time is simulated. The file::

    name: approve everything        # who the record says answered
    params: {side: right, standoff: 0.1}
    default: accept                 # prompts no rule matches (null: leave them open)
    prompts:                        # tried in order; a rule may fire `times` times
      - match: "Click just outside" # a regular expression on the prompt's text
        clicks: door                # click on either side of this affordance's object
        answer: accept
      - {match: "Is the door fit", answer: reject, times: 1}
    pauses:                         # when the queue stops on a failed task
      - match: "rejected: Is the door fit"
        nudge: {affordance: door, xyz: [0.0, 0.0, 0.005]}
        params: {handle_turn: 65}   # set sequence parameters (a slider each) before continuing
        resume: true                # continue the queue (retries the failed task)
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from drake_director.core.scripted_operator import Rule, match_rule
from drake_director.config.typed_yaml import ConfigError, load_yaml_file

OPERATOR_COSTS = {
    "answer": 2.0,   # read a prompt and press accept or reject
    "click": 3.0,    # one click on the camera image
    "nudge": 5.0,    # move an affordance with the keyboard or a slider
    "resume": 5.0,   # read a failure and press continue
    "place": 20.0,   # place an affordance by hand (drag it onto the cloud)
    "teleop": 8.0,   # set one teleop goal (drag a frame, pick modes)
    "command": 6.0,  # pick the next planner or fit in the UI, set its options, press it
}
"""Modelled operator seconds per action (stated constants, not measured)."""


@dataclass
class OperatorRule(Rule):
    """A scripted operator's rule (core/scripted_operator.Rule: a pattern, the
    answer, how often) with what a headless run's operator does besides."""

    clicks: str = ""
    """Click on either side of this object in the camera image first."""
    nudge: dict | None = None
    """Move an affordance: {affordance: NAME, xyz: [dx, dy, dz], rpy_deg: [...]}."""
    params: dict[str, Any] = field(default_factory=dict)
    """Set these sequence parameters (each a nudge of a slider in the panel)."""
    resume: bool = False
    """On a pause: continue the queue (it re-runs the failed task)."""
    place: str = ""
    """The operator places this (an affordance, a goal) by hand first (experiments)."""
    cost: str = "answer"
    """The kind of action answering is (OPERATOR_COSTS), e.g. command or teleop."""


@dataclass
class OperatorScript:
    name: str = "scripted operator"
    params: dict[str, Any] = field(default_factory=dict)
    default: str | None = "accept"
    prompts: list[OperatorRule] = field(default_factory=list)
    pauses: list[OperatorRule] = field(default_factory=list)

    def rule_for_prompt(self, message: str) -> OperatorRule | None:
        return match_rule(self.prompts, message)

    def rule_for_pause(self, message: str) -> OperatorRule | None:
        return match_rule(self.pauses, message)


_RULE_KEYS = {"match", "answer", "times", "clicks", "nudge", "params", "resume"}


def _rules(path, where: str, items) -> list[OperatorRule]:
    if items is None:
        return []
    if not isinstance(items, list):
        raise ConfigError(path, where, "expected a list of rules (each with a 'match')")
    out = []
    for k, item in enumerate(items):
        at = f"{where}[{k}]"
        if not isinstance(item, dict) or "match" not in item:
            raise ConfigError(path, at, "expected a mapping with a 'match' (a regular expression)")
        unknown = set(item) - _RULE_KEYS
        if unknown:
            raise ConfigError(path, at, f"unknown key(s) {', '.join(sorted(unknown))}; "
                              f"a rule has {', '.join(sorted(_RULE_KEYS))}")
        try:
            re.compile(str(item["match"]))
        except re.error as error:
            raise ConfigError(path, f"{at}.match", f"is not a regular expression ({error})") from None
        times = item.get("times")
        if times is not None and (isinstance(times, bool) or not isinstance(times, int) or times < 1):
            raise ConfigError(path, f"{at}.times", f"expected a whole number >= 1, got {times!r}")
        nudge = item.get("nudge")
        if nudge is not None:
            if not isinstance(nudge, dict) or "affordance" not in nudge:
                raise ConfigError(path, f"{at}.nudge", "expected {affordance: NAME, xyz: [dx, dy, dz]}")
            xyz = nudge.get("xyz", [0.0, 0.0, 0.0])
            if not (isinstance(xyz, list) and len(xyz) == 3 and all(isinstance(v, (int, float)) for v in xyz)):
                raise ConfigError(path, f"{at}.nudge.xyz", f"expected three numbers (m), got {xyz!r}")
        params = item.get("params") or {}
        if not isinstance(params, dict):
            raise ConfigError(path, f"{at}.params", f"expected a mapping of sequence parameters to values, got "
                              f"{params!r}")
        out.append(OperatorRule(pattern=str(item["match"]), answer=item.get("answer", "accept"), times=times,
                                clicks=str(item.get("clicks", "") or ""), nudge=nudge, params=dict(params),
                                resume=bool(item.get("resume", False))))
    return out


def load_operator_script(path: str | Path) -> OperatorScript:
    """Reads an operator file; ConfigError names the line's key that is wrong."""
    data = load_yaml_file(path)
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(path, "", "expected a mapping (name, params, default, prompts, pauses)")
    unknown = set(data) - {"name", "params", "default", "prompts", "pauses"}
    if unknown:
        raise ConfigError(path, ", ".join(sorted(unknown)), "unknown key; an operator file has name, params, "
                          "default, prompts and pauses")
    params = data.get("params") or {}
    if not isinstance(params, dict):
        raise ConfigError(path, "params", "expected a mapping of sequence parameters to values")
    return OperatorScript(name=str(data.get("name", "scripted operator")), params=dict(params),
                          default=data.get("default", "accept"), prompts=_rules(path, "prompts", data.get("prompts")),
                          pauses=_rules(path, "pauses", data.get("pauses")))


__all__ = ["OPERATOR_COSTS", "OperatorRule", "OperatorScript", "load_operator_script"]
