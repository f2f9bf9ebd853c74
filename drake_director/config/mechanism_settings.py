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
class Detent:
    """A socket's spring contacts on a plug's prong: within ``reach`` of the
    bore's bottom and ``capture`` of its axis, they pull the plug's tip to
    the bottom with at most ``force``. A seated plug stays seated (pulling
    it out takes more than ``force``); one pushed within reach clicks in."""

    model: str = "plug"
    body: str = "plug"
    tip: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    """The prong's tip in the body's frame [m]."""
    sockets: list[str] = field(default_factory=list)
    """The sockets' mouth frames (``model::frame``, welded; x out of the mouth along the bore's axis)."""
    depth: float = 0.05
    """The bore's depth from its mouth [m]."""
    reach: float = 0.008
    capture: float = 0.004
    """How far [m] off the bore's axis the tip may be for the contacts to hold it."""
    stiffness: float = 10000.0
    """[N/m] toward the bottom, up to ``force`` (reached 1.5 mm short of it)."""
    force: float = 15.0
    """The contacts' hold [N] (a mains plug's: 10 to 40)."""
    damping: float = 20.0
    """[N s/m] along the bore."""

    def validate(self) -> None:
        if not self.sockets:
            raise field_problem("sockets", "name the sockets' mouth frames (model::frame)")
        if len(self.tip) != 3:
            raise field_problem("tip", f"expected [x, y, z], got {self.tip}")
        if min(self.depth, self.reach, self.capture, self.stiffness, self.force) <= 0.0 or self.damping < 0.0:
            raise field_problem("reach", "depth, reach, capture, stiffness and force must be > 0, damping >= 0")


@dataclass
class MechanismSettings:
    latches: list[Latch] = field(default_factory=list)
    tethers: list[Tether] = field(default_factory=list)
    detents: list[Detent] = field(default_factory=list)

    def __bool__(self) -> bool:
        return bool(self.latches or self.tethers or self.detents)


__all__ = ["Detent", "Latch", "MechanismSettings", "Tether"]
