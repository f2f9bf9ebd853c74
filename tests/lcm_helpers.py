"""Test helpers: collect decoded LCM messages and pump until a condition holds."""

from __future__ import annotations

import time
from typing import Callable

from pydrake.lcm import DrakeLcm


class Collector:
    """Keeps every message of one channel, decoded."""

    def __init__(self, lcm: DrakeLcm, channel: str, lcm_type):
        self.messages: list = []
        self._type = lcm_type
        lcm.Subscribe(channel, self._on)

    def _on(self, data: bytes) -> None:
        self.messages.append(self._type.decode(data))

    @property
    def last(self):
        return self.messages[-1] if self.messages else None


def pump_until(lcms: list, condition: Callable[[], bool], timeout: float) -> bool:
    """Handles LCM traffic on every handle until condition() or timeout."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for lcm in lcms:
            lcm.HandleSubscriptions(10)
        if condition():
            return True
    return False
