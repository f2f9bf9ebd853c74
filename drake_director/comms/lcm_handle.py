"""LCM handles for drake-director's own messages, and their use in Drake.

Our messages travel on the ``lcm`` package's handle rather than on Drake's
DrakeLcm: a DrakeLcm subscription keeps only the newest message (queue of
one), which would hide refused commands in a burst, and DrakeLcm's
LcmInterfaceSystem calls handlers without the Python GIL held. Drake's own
viewer messages still go out through a DrakeLcm on the same URL.
"""

from __future__ import annotations

import os
import time
from typing import Callable

import lcm
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import Context, EventStatus, LeafSystem

from drake_director.comms.refusals import Refusals

QUEUE_CAPACITY = 1000
"""Messages kept per subscription between two pumps."""


def lcm_url(url: str | None = None) -> str:
    """The URL to use: the one given, else LCM_DEFAULT_URL, else LCM's default."""
    return url or os.environ.get("LCM_DEFAULT_URL") or "udpm://239.255.76.67:7667?ttl=0"


def make_lcm(url: str | None = None) -> lcm.LCM:
    return lcm.LCM(lcm_url(url))


def subscribe(handle: lcm.LCM, channel: str, handler: Callable[[bytes], None],
              refusals: Refusals | None = None) -> lcm.LCMSubscription:
    """Subscribes with a deep queue, so that no message of a burst is lost.
    With ``refusals``, whatever the handler raises (``Refused`` with a
    reason, or anything the bytes break) is counted there instead of
    leaving the pump: every handler of a process that runs on its own does so."""
    if refusals is not None:
        handler = refusals.guard(channel, handler)
    subscription = handle.subscribe(channel, lambda _channel, data: handler(data))
    subscription.set_queue_capacity(QUEUE_CAPACITY)
    return subscription


class Collector:
    """Keeps every message of one channel, decoded (on an lcm.LCM or a
    DrakeLcm); bytes that do not decode are counted in ``refusals`` (a storm
    on the channel is no error of the listener's)."""

    def __init__(self, handle, channel: str, lcm_type):
        self.messages: list = []
        self.refusals = Refusals()
        self._channel = channel
        self._type = lcm_type
        if isinstance(handle, lcm.LCM):
            subscribe(handle, channel, self._on)
        else:
            handle.Subscribe(channel, self._on)

    def _on(self, data: bytes) -> None:
        try:
            self.messages.append(self._type.decode(data))
        except Exception as e:  # noqa: BLE001 - whatever the decoder raises on bytes of another kind
            self.refusals.refuse(self._channel, f"undecodable ({type(e).__name__}: {e})")

    @property
    def last(self):
        return self.messages[-1] if self.messages else None


def handle_pending(handle: lcm.LCM, limit: int = QUEUE_CAPACITY) -> int:
    """Dispatches every message already received (at most ``limit``)."""
    count = 0
    while count < limit:
        try:
            if handle.handle_timeout(0) <= 0:
                break
        except OSError:  # a signal interrupted the poll (EINTR): try again next time
            break
        count += 1
    return count


class LcmPump(LeafSystem):
    """Dispatches received messages every ``period`` seconds of sim time, from
    a Python event so that Python handlers run with the GIL held."""

    def __init__(self, handle: lcm.LCM, period: float):
        super().__init__()
        self._handle = handle
        self.DeclarePeriodicPublishEvent(period, 0.0, self._pump)

    def _pump(self, context: Context) -> EventStatus:
        return EventStatus.Succeeded() if handle_pending(self._handle) else EventStatus.DidNothing()


class LcmMessagePublisher(LeafSystem):
    """Publishes the lcm message on its abstract input every ``period`` s;
    ``account`` (with an ``add(part, seconds)``), when given, is told the wall
    time of each, as ``publish``."""

    def __init__(self, handle: lcm.LCM, channel: str, message_type: type, period: float, account=None):
        super().__init__()
        self._account = account
        self._handle = handle
        self._channel = channel
        self._input = self.DeclareAbstractInputPort("message", AbstractValue.Make(message_type()))
        self.DeclarePeriodicPublishEvent(period, 0.0, self._publish)

    def _publish(self, context: Context) -> EventStatus:
        started = time.perf_counter()
        self._handle.publish(self._channel, self._input.Eval(context).encode())
        if self._account is not None:
            self._account.add("publish", time.perf_counter() - started)
        return EventStatus.Succeeded()
