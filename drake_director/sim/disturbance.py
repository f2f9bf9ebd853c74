"""Pushes on the simulated robot: timed external forces on a body.

Used by tests of the balance controller and by the operator, who can shove
the robot in simulation to see how it recovers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import Context, LeafSystem


@dataclass
class Push:
    body: BodyIndex
    force: np.ndarray
    """World-frame force [N] at the body origin."""
    start: float
    duration: float


class PushDisturbance(LeafSystem):
    """Output ``forces``: the pushes active at the context's time, for the
    plant's applied-spatial-force input. Schedule pushes with push()."""

    def __init__(self):
        super().__init__()
        self._pushes: list[Push] = []
        self.DeclareAbstractOutputPort(
            "forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]), self._calc
        )

    def push(self, body: BodyIndex, force, start: float, duration: float) -> None:
        force = np.asarray(force, dtype=float)
        if force.shape != (3,) or not np.all(np.isfinite(force)) or duration <= 0.0:
            raise ValueError(f"a push needs a finite 3D force and a positive duration, got {force}, {duration}")
        self._pushes.append(Push(body, force, start, duration))

    def _calc(self, context: Context, output: AbstractValue) -> None:
        t = context.get_time()
        forces = []
        for p in self._pushes:
            if p.start <= t < p.start + p.duration:
                f = ExternallyAppliedSpatialForce()
                f.body_index = p.body
                f.p_BoBq_B = np.zeros(3)
                f.F_Bq_W = SpatialForce(np.zeros(3), p.force)
                forces.append(f)
        output.set_value(forces)
