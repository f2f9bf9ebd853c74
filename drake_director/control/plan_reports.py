"""A controller's plan-status channel: how a new plan is refused or started,
and the plan_status_t messages that say so.

The whole-body controller (controller.py) and the joint controller
(joint_controller.py) answer plans alike: a mode's refusal or a failed
check is a FAILED status with its reason code, a plan that starts is
EXECUTING, a mode's end is its Report, and the status goes out again every
STATUS_PERIOD when nothing changes. The status kept is a ControllerStatus,
whose fields are plan_status_t's.
"""

from __future__ import annotations

import collections
import logging
from dataclasses import dataclass, field
from typing import Callable, TypeVar

from drake_director.comms.lcmtypes import plan_status_t
from drake_director.control.modes import PlanKind, Refusal, Report
from drake_director.control.plans import PlanRefused
from drake_director.control.whole_body_qp import TIMINGS_KEPT

_log = logging.getLogger(__name__)

_M = TypeVar("_M")

STATUS_PERIOD = 0.05
"""How often [s of sim time] the plan status goes out when nothing changes."""

Publish = Callable[[str, bytes], None]
"""Sends bytes on an LCM channel: (channel, data)."""


@dataclass
class ControllerStatus:
    """A controller's plan status, in plan_status_t's fields, and its tick times."""

    plan_id: int = -1
    status: int = plan_status_t.IDLE
    plan_type: str = ""
    progress: float = 0.0
    reason: str = ""
    reason_code: int = plan_status_t.REASON_NONE
    """A plan_status_t REASON_*: what ``reason`` says."""
    controller_ok: bool = True
    stop_id: int = 0
    """The last stop command obeyed (its sender's id; 0: none)."""
    tick_ms: collections.deque[float] = field(default_factory=lambda: collections.deque(maxlen=TIMINGS_KEPT))
    """Wall time [ms] of the last TIMINGS_KEPT control ticks (the balance
    controller's: QP assembly and solve), for benchmarks."""


class PlanReporter:
    """The plan status as of the last report, published on ``channel``
    through ``publish`` (channel, bytes; None: no LCM) with each report and
    every STATUS_PERIOD of robot time."""

    def __init__(self, channel: str, publish: Publish | None):
        self.status = ControllerStatus()
        self._channel = channel
        self._publish = publish
        self._t = 0.0
        self._next_status = 0.0

    def start(self, t: float, kind: PlanKind, plan_id: int, refusal: Refusal | None,
              start: Callable[[], _M]) -> _M | None:
        """A new plan: refused (``refusal``, or PlanRefused from ``start``,
        its checks) and reported FAILED, returning None; or started, reported
        EXECUTING, returning what ``start`` made (the plan's mode)."""
        try:
            if refusal is not None:
                raise PlanRefused(f"plan {plan_id}: {refusal.why}")
            mode = start()
        except PlanRefused as e:
            _log.warning("refused %s plan: %s", kind.value, e)
            code = plan_status_t.REASON_REFUSED if refusal is None else refusal.code
            self.report(t, Report(plan_id, plan_status_t.FAILED, str(e), code), kind)
            return None
        self.report(t, Report(plan_id, plan_status_t.EXECUTING), kind)
        return mode

    def report(self, t: float, report: Report, kind: PlanKind | None = None) -> None:
        """Sets the status to ``report`` (and the plan type, when a plan
        starts or is refused) and publishes it now."""
        st = self.status
        st.plan_id, st.status, st.reason, st.reason_code = report.plan_id, report.status, report.reason, report.code
        if kind is not None:
            st.plan_type = kind.value
        if report.status == plan_status_t.EXECUTING:
            st.progress = 0.0
        self._t = t
        self._send()

    def tick(self, t: float, progress: float | None) -> None:
        """Once per control tick: the running plan's progress (None: none to
        set, no plan to report on or set already), and the status again when
        STATUS_PERIOD has passed."""
        self._t = t
        if progress is not None:
            self.status.progress = progress
        if t >= self._next_status:
            self._next_status = t + STATUS_PERIOD - 1e-9
            self._send()

    def _send(self) -> None:
        if self._publish is None:
            return
        st = self.status
        msg = plan_status_t()
        msg.utime = int(round(self._t * 1e6))
        msg.plan_id = st.plan_id
        msg.status = st.status
        msg.progress = st.progress
        msg.plan_type = st.plan_type
        msg.reason = st.reason
        msg.reason_code = st.reason_code
        msg.controller_ok = st.controller_ok
        msg.stop_id = st.stop_id
        self._publish(self._channel, msg.encode())
