"""Dispatches received LCM messages from inside a Drake simulation.

Drake's LcmInterfaceSystem calls subscription handlers while the Simulator
holds no Python GIL, which crashes when a handler is written in Python. This
system pumps the LCM handle from a Python event instead, so Python handlers
run with the GIL held, at a bounded rate of sim time.
"""

from pydrake.lcm import DrakeLcmInterface
from pydrake.systems.framework import Context, EventStatus, LeafSystem


class LcmPump(LeafSystem):
    """Calls ``lcm.HandleSubscriptions(0)`` every ``period`` seconds of sim time."""

    def __init__(self, lcm: DrakeLcmInterface, period: float):
        super().__init__()
        self._lcm = lcm
        self.DeclarePeriodicPublishEvent(period, 0.0, self._pump)

    def _pump(self, context: Context) -> EventStatus:
        handled = self._lcm.HandleSubscriptions(0)
        return EventStatus.Succeeded() if handled else EventStatus.DidNothing()
