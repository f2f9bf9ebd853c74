"""The commands the robot-side controllers take, as typed values.

The controllers never see message bytes: the system around them
(command_screen.py, called by controller_system.py) decodes them into
these and refuses what is malformed, stale or out of bounds before it
reaches a controller, so the control logic can be driven and tested
without LCM. Whether the robot will execute a plan is then the
controller's to check (a refusal goes back on the plan-status channel).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class HandPush:
    """A plan's hand pushing along a direction with at most a force (a door
    pushed open): the controller holds that arm compliant along the push and
    balances against the force."""

    side: str
    direction: np.ndarray
    """World, unit."""
    force: float
    """N, the most the hand pushes with."""
    guard: float = 0.0
    """m; > 0: a guarded move: the arm stays stiff on its plan, and the plan
    stops once the hand lags this far behind its path along the direction."""
    hold_orientation: bool = False
    """A compliant push that holds the hand's orientation to the plan's (an
    object in hand pulled or pushed in along a line: a plug); else the
    wrist is free (a palm on a door turns with it)."""

    @classmethod
    def checked(cls, side: str, direction, force: float, guard: float = 0.0,
                hold_orientation: bool = False) -> HandPush:
        """Raises ValueError on a direction that is not a finite non-zero
        vector, a force that is not finite and positive or a guard that is
        not finite and >= 0."""
        d = np.asarray(direction, dtype=float).reshape(3)
        n = float(np.linalg.norm(d))
        if not (np.all(np.isfinite(d)) and n > 1e-9):
            raise ValueError(f"the push direction {d.tolist()} is not a finite non-zero vector")
        if not (np.isfinite(force) and force > 0.0):
            raise ValueError(f"the push force must be finite and > 0 N, got {force}")
        if not (np.isfinite(guard) and guard >= 0.0):
            raise ValueError(f"the push guard must be finite and >= 0 m, got {guard}")
        return cls(side, d / n, float(force), float(guard), bool(hold_orientation))


@dataclass(frozen=True, eq=False)
class JointTrajectoryCommand:
    """A committed joint-space plan, not yet checked."""

    plan_id: int
    joint_names: tuple[str, ...]
    times: np.ndarray
    """Knot times [s from the start of execution], one per knot."""
    positions: np.ndarray
    """knots x joints, joints in ``joint_names``' order."""
    push: HandPush | None = None
    """Set when the plan pushes with a hand."""


@dataclass(frozen=True, eq=False)
class FootstepCommand:
    """A committed walking plan, steps in the order taken, not yet checked."""

    plan_id: int
    sides: tuple[str, ...]
    """The foot each step moves."""
    positions: np.ndarray
    """steps x 3: where each step's sole frame lands (world, m)."""
    yaws: tuple[float, ...]
    normals: np.ndarray
    """steps x 3: the unit normal of the surface each sole lands on (world)."""
    swing_heights: tuple[float, ...]
    step_durations: tuple[float, ...]
    transfer_durations: tuple[float, ...]


@dataclass(frozen=True)
class StopCommand:
    """Halt the running plan smoothly and hold the current posture."""

    reason: str = ""
    stop_id: int = 0
    """The sender's id for this stop, echoed on the plan status once obeyed (0: none)."""


@dataclass(frozen=True)
class LoadChange:
    """A gripper opened or closed: what the arms carry changes."""


@dataclass(frozen=True)
class RefusedPlan:
    """A plan the robot's command screen refused (malformed, stale, out of
    bounds): the controller reports it on the plan status like its own refusals."""

    plan_id: int
    """-1: bytes that named no plan."""
    reason: str
    code: int
    """A plan_status_t REASON_*."""


Command = JointTrajectoryCommand | FootstepCommand | StopCommand | LoadChange | RefusedPlan
COMMAND_TYPES = (JointTrajectoryCommand, FootstepCommand, StopCommand, LoadChange, RefusedPlan)


def check_command(command: object) -> Command:
    """The command itself; raises TypeError, naming the valid kinds, for
    anything else (before it reaches the controller's queue)."""
    if not isinstance(command, COMMAND_TYPES):
        kinds = ", ".join(t.__name__ for t in COMMAND_TYPES)
        raise TypeError(f"not a controller command: {command!r}; expected one of {kinds}")
    return command
