"""The world's mechanisms a scenario lists (``mechanisms:``), as data: the
sim builder makes them (sim/mechanisms.py)."""

from __future__ import annotations

from dataclasses import dataclass, field

from drake_director.config.typed_yaml import field_problem


@dataclass
class Latch:
    """A latched door: its model, hinge and handle joints (revolute)."""

    model: str = "door"
    hinge: str = "hinge"
    handle: str = "handle_joint"
    unlatch_deg: float = 45.0
    """The handle's turn from rest that draws the bolt clear of the strike."""
    throw_deg: float = 1.5
    """How far the door opens (about its hinge) before a drawn bolt is past the strike; within it a bolt
    that is out holds the door."""
    closed_deg: float = 0.0
    """The hinge angle with the door shut."""
    opens: int = -1
    """The hinge's opening direction: -1, its angle decreases as the door opens; +1, increases."""
    stiffness: float = 20000.0
    """The bolt's hold [N m / rad]: a 100 N push at the handle's 0.8 m from the hinge opens a latched door
    0.2 degrees."""
    damping: float = 200.0
    """[N m s / rad], so that the held door does not ring."""

    def validate(self) -> None:
        if not 0.0 < self.unlatch_deg < 90.0:
            raise field_problem("unlatch_deg", f"{self.unlatch_deg} is outside (0, 90) degrees")
        if not 0.0 < self.throw_deg < 10.0:
            raise field_problem("throw_deg", f"{self.throw_deg} is outside (0, 10) degrees")
        if self.opens not in (-1, 1):
            raise field_problem("opens", f"must be -1 or +1, not {self.opens}")
        if self.stiffness <= 0.0 or self.damping < 0.0:
            raise field_problem("stiffness", "the bolt's stiffness must be > 0 and its damping >= 0")





@dataclass
class Tether:
    """A cable from a body to a fixed point: slack within ``length``, a stiff
    spring beyond it (a plug's cable: the plug hangs from it when dropped)."""

    model: str = "plug"
    body: str = "plug"
    point: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    """Where the cable leaves the body, in its frame [m]."""
    anchor: str = ""
    """The frame the cable's other end is fixed to (``model::frame``; a welded one)."""
    anchor_point: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    length: float = 0.8
    stiffness: float = 2000.0
    """[N/m] once taut."""
    damping: float = 20.0
    """[N s/m] on stretching, once taut."""

    def validate(self) -> None:
        if not self.anchor:
            raise field_problem("anchor", "name the frame the cable is fixed to (model::frame)")
        for name in ("point", "anchor_point"):
            if len(getattr(self, name)) != 3:
                raise field_problem(name, f"expected [x, y, z], got {getattr(self, name)}")
        if self.length <= 0.0 or self.stiffness <= 0.0 or self.damping < 0.0:
            raise field_problem("length", "length and stiffness must be > 0, damping >= 0")


@dataclass
class MechanismSettings:
    latches: list[Latch] = field(default_factory=list)
    tethers: list[Tether] = field(default_factory=list)

    def __bool__(self) -> bool:
        return bool(self.latches or self.tethers)
__all__ = ["Latch", "MechanismSettings", "Tether"]
