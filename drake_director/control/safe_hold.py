"""The joints' last resort when the controller is gone: a damped hold.

When the controller's process dies or stops answering, the sim cannot wait
for torques that will not come, and zero torques drop the robot at once.
Until the operator restarts the controller, each actuated joint gets a
soft spring to where it was when the controller was lost and a damper (the
damping the balance controller itself falls back to when its QP fails),
within its effort limit: the robot sinks slowly instead of thrashing or
falling hard. The servo-driven joints (the grippers) keep their servos.
"""

from __future__ import annotations

import numpy as np

from drake_director.robot.joint_map import JointMap

HOLD_STIFFNESS = 50.0
"""N m/rad (or N/m): soft, so that no joint is stiff enough to be unstable at any plant step."""
HOLD_DAMPING = 5.0
"""N m s/rad (or N s/m): the balance controller's damping after a QP failure."""


class DampedHold:
    """Torques in the sim instance's actuator order from its state [q; v]:
    ``start(x)`` holds the joints where ``x`` has them; ``torques(x)``."""

    def __init__(self, sim_joints: JointMap, servo_joints: set[str] | frozenset[str]):
        act = sim_joints.actuated_to_joint
        self._q = sim_joints.q_index[act]
        self._v = sim_joints.v_index[act]
        self._nq = sim_joints.num_positions
        self._limit = sim_joints.effort_limit[act]
        self._driven = np.array([name not in servo_joints for name in sim_joints.actuated])
        self._hold: np.ndarray | None = None

    @property
    def holding(self) -> bool:
        return self._hold is not None

    def start(self, x: np.ndarray) -> None:
        self._hold = np.asarray(x[:self._nq], dtype=float)[self._q].copy()

    def stop(self) -> None:
        self._hold = None

    def torques(self, x: np.ndarray) -> np.ndarray:
        if self._hold is None:
            self.start(x)
        q, v = x[:self._nq][self._q], x[self._nq:][self._v]
        tau = HOLD_STIFFNESS * (self._hold - q) - HOLD_DAMPING * v
        return np.where(self._driven, np.clip(tau, -self._limit, self._limit), 0.0)
