"""The world's mechanisms that joints, springs and dampers alone do not make:
a door's latch, a plug's cable.

A latch holds a door shut until its handle is turned past the unlatch
angle: while the handle is short of it and the door within the bolt's
throw of closed, a stiff spring-damper on the hinge resists opening (the
bolt against the strike plate); past it, or with the door opened beyond
the throw, the hinge is free. A door swung back to closed with the handle
released latches again (the bolt's bevel rides over the strike). The
handle's own return spring and the hinge's damping are the door model's
(SDF ``spring_stiffness``, ``damping``). Scenarios list their latches
(``mechanisms: latches:`` in diagrams/door.scenario.yaml); the sim builder
adds one system that applies them all through the plant's generalized-force
input.

A tether is a cable from a body to a fixed point: slack within its length,
a stiff spring beyond it, so a plug let go hangs from its cable instead of
falling to the floor (``mechanisms: tethers:``).

A detent is a socket's spring contacts: they hold a seated plug in and
draw one pushed to within a few millimetres of the bottom the rest of the
way (``mechanisms: detents:``). Without them a plug seated in a bore of
low friction crept out under its grip's weight (0.2 mm/s: the contact
model's regularized friction; measured).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from drake_director.config.mechanism_settings import Detent, Latch, MechanismSettings, Tether


@dataclass(frozen=True)
class _Bound:
    latch: Latch
    hinge_q: int
    hinge_v: int
    handle_q: int


def latched(latch: Latch, hinge: float, handle: float) -> bool:
    """Whether the bolt holds the door: the handle short of unlatching and the
    door within the throw of closed (angles in rad, the joints' own)."""
    opened = latch.opens * (hinge - math.radians(latch.closed_deg))
    return abs(handle) < math.radians(latch.unlatch_deg) and opened < math.radians(latch.throw_deg)


def latch_torque(latch: Latch, hinge: float, hinge_rate: float, handle: float) -> float:
    """The bolt's torque on the hinge: only against opening, only while latched."""
    if not latched(latch, hinge, handle):
        return 0.0
    opened = latch.opens * (hinge - math.radians(latch.closed_deg))
    opening_rate = latch.opens * hinge_rate
    resist = latch.stiffness * max(opened, 0.0) + latch.damping * max(opening_rate, 0.0) * (opened > 0.0)
    return -latch.opens * resist


def tether_force(tether: Tether, p_WP: np.ndarray, v_WP: np.ndarray, p_WA: np.ndarray) -> np.ndarray:
    """The cable's pull on the body at P toward the anchor A [N, world]: none while slack."""
    d = p_WA - p_WP
    distance = float(np.linalg.norm(d))
    if distance <= tether.length:
        return np.zeros(3)
    u = d / distance
    stretch_rate = -float(v_WP @ u)  # moving away from the anchor stretches it
    return (tether.stiffness * (distance - tether.length) + tether.damping * max(stretch_rate, 0.0)) * u


def detent_force(detent: Detent, p_SP: np.ndarray, v_SP: np.ndarray) -> float:
    """The contacts' pull on the tip P along the bore, into it [N], from the
    tip's position and velocity in the mouth's frame S (x out of the mouth):
    none beyond their reach of the bottom or off the axis."""
    short = float(p_SP[0]) + detent.depth  # how far the tip is short of the bottom
    if not -0.002 <= short <= detent.reach or math.hypot(p_SP[1], p_SP[2]) > detent.capture:
        return 0.0
    outward = float(v_SP[0])
    return max(0.0, min(detent.force, detent.stiffness * max(short, 0.0)) + detent.damping * outward)


@dataclass(frozen=True)
class _Held:
    detent: Detent
    frame: object
    """The plug's body frame."""
    X_WS: list
    """The sockets' mouth frames in the world."""


@dataclass(frozen=True)
class _Tied:
    tether: Tether
    frame: object
    """The body's frame."""
    p_WA: np.ndarray


class Mechanisms(LeafSystem):
    """Input ``state`` (the plant's), output ``generalized_force`` (the
    plant's applied generalized force): every latch's bolt on its hinge,
    every taut cable's pull on its body, every socket's contacts on a plug
    near its bottom."""

    def __init__(self, plant: MultibodyPlant, settings: MechanismSettings):
        super().__init__()
        self._plant = plant
        self._bound = []
        for latch in settings.latches:
            if not plant.HasModelInstanceNamed(latch.model):
                raise ValueError(f"a latch names model '{latch.model}', which the scenario does not add")
            instance = plant.GetModelInstanceByName(latch.model)
            joints = {}
            for role in ("hinge", "handle"):
                name = getattr(latch, role)
                if not plant.HasJointNamed(name, instance):
                    raise ValueError(f"the latch's {role} '{name}' is no joint of model '{latch.model}'")
                joints[role] = plant.GetJointByName(name, instance)
            self._bound.append(_Bound(latch, joints["hinge"].position_start(), joints["hinge"].velocity_start(),
                                      joints["handle"].position_start()))
        self._context = plant.CreateDefaultContext()  # the plant evaluated at the input state, for the cables
        self._tied = []
        for tether in settings.tethers:
            body = self._body(plant, tether.model, tether.body, "tether")
            anchor = self._fixed_frame(plant, tether.anchor, "tether's anchor")
            p_WA = anchor.CalcPoseInWorld(self._context) @ np.asarray(tether.anchor_point, dtype=float)
            self._tied.append(_Tied(tether, body.body_frame(), p_WA))
        self._held = []
        for detent in settings.detents:
            body = self._body(plant, detent.model, detent.body, "detent")
            mouths = [self._fixed_frame(plant, name, "detent's socket").CalcPoseInWorld(self._context)
                      for name in detent.sockets]
            self._held.append(_Held(detent, body.body_frame(), mouths))
        self._nq, self._nv = plant.num_positions(), plant.num_velocities()
        self.DeclareVectorInputPort("state", self._nq + self._nv)
        self.DeclareVectorOutputPort("generalized_force", self._nv, self._calc)

    @staticmethod
    def _body(plant: MultibodyPlant, model: str, body: str, what: str):
        if not plant.HasModelInstanceNamed(model):
            raise ValueError(f"a {what} names model '{model}', which the scenario does not add")
        instance = plant.GetModelInstanceByName(model)
        if not plant.HasBodyNamed(body, instance):
            raise ValueError(f"the {what}'s body '{body}' is no body of model '{model}'")
        return plant.GetBodyByName(body, instance)

    @staticmethod
    def _fixed_frame(plant: MultibodyPlant, name: str, what: str):
        model, _, frame = name.rpartition("::")
        if not (model and plant.HasModelInstanceNamed(model)
                and plant.HasFrameNamed(frame, plant.GetModelInstanceByName(model))):
            raise ValueError(f"the {what} '{name}' is no frame of the scenario (model::frame)")
        return plant.GetFrameByName(frame, plant.GetModelInstanceByName(model))

    def _calc(self, context: Context, output: BasicVector) -> None:
        x = self.get_input_port(0).Eval(context)
        tau = np.zeros(self._nv)
        for b in self._bound:
            tau[b.hinge_v] += latch_torque(b.latch, x[b.hinge_q], x[self._nq + b.hinge_v], x[b.handle_q])
        if self._tied or self._held:
            plant, ctx = self._plant, self._context
            plant.SetPositionsAndVelocities(ctx, x)
            world = plant.world_frame()
            for h in self._held:
                p_BP = np.asarray(h.detent.tip, dtype=float)
                p_WP = h.frame.CalcPoseInWorld(ctx) @ p_BP
                J = plant.CalcJacobianTranslationalVelocity(ctx, JacobianWrtVariable.kV, h.frame, p_BP, world, world)
                v_WP = J @ x[self._nq:]
                for X_WS in h.X_WS:
                    R_SW = X_WS.rotation().inverse()
                    pull = detent_force(h.detent, X_WS.inverse() @ p_WP, R_SW @ v_WP)
                    if pull > 0.0:
                        tau -= pull * (J.T @ X_WS.rotation().col(0))
            for t in self._tied:
                p_BP = np.asarray(t.tether.point, dtype=float)
                p_WP = t.frame.CalcPoseInWorld(ctx) @ p_BP
                J = plant.CalcJacobianTranslationalVelocity(ctx, JacobianWrtVariable.kV, t.frame, p_BP, world, world)
                f = tether_force(t.tether, p_WP, J @ x[self._nq:], t.p_WA)
                if f.any():
                    tau += J.T @ f
        output.SetFromVector(tau)


__all__ = ["Detent", "Latch", "Mechanisms", "Tether", "detent_force", "latch_torque", "latched", "tether_force"]
