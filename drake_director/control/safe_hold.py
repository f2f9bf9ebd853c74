"""The joints' last resort when the controller is gone: a damped hold.

When the controller's process dies or stops answering, the sim cannot wait
for torques that will not come, and zero torques drop the robot at once.
Until the operator restarts the controller, each actuated joint gets a
spring to where it was when the controller was lost and a damper, within
its effort limit: a robot standing still stays up, one caught mid-step
sinks instead of thrashing. The servo-driven joints (the grippers) keep
their servos.

The torques are explicit (applied for a whole plant step), so each joint's
gains are bounded by what its inertia allows at the plant's time step: the
spring gives the full effort limit FULL_EFFORT_AT from the hold, the damper
is critical, and neither is stiffer than STIFFNESS_STEP / DAMPING_STEP of
what makes one step of the joint unstable.
"""

from __future__ import annotations

import numpy as np

from drake_director.robot.joint_map import JointMap

FULL_EFFORT_AT = 0.1
"""rad (or m) from the held position at which a joint's spring gives its full effort limit."""
STIFFNESS_STEP = 0.25
"""kp dt^2 / I at most (explicit springs go unstable near 4)."""
DAMPING_STEP = 0.25
"""kd dt / I at most (explicit dampers go unstable near 2)."""


class DampedHold:
    """Torques in the sim instance's actuator order from its state [q; v]:
    ``start(x)`` holds the joints where ``x`` has them; ``torques(x)``.
    ``inertia``: each actuated joint's inertia with the other joints free
    (actuator order) and ``time_step`` the plant's, which bound the gains."""

    def __init__(self, sim_joints: JointMap, servo_joints: set[str] | frozenset[str], inertia: np.ndarray,
                 time_step: float):
        act = sim_joints.actuated_to_joint
        self._q = sim_joints.q_index[act]
        self._v = sim_joints.v_index[act]
        self._nq = sim_joints.num_positions
        self._limit = sim_joints.effort_limit[act]
        inertia = np.asarray(inertia, dtype=float)
        self.kp = np.minimum(self._limit / FULL_EFFORT_AT, STIFFNESS_STEP * inertia / time_step**2)
        self.kd = np.minimum(2.0 * np.sqrt(self.kp * inertia), DAMPING_STEP * inertia / time_step)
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
        tau = self.kp * (self._hold - q) - self.kd * v
        return np.where(self._driven, np.clip(tau, -self._limit, self._limit), 0.0)
