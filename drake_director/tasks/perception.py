"""Perception tasks: fitting an affordance to the sensor data, with the
operator's hints, and placing it in the scene."""

from __future__ import annotations

import asyncio
from dataclasses import dataclass, field
from typing import Any

from drake_director.core.object_model import ObjectModelError
from drake_director.core.task_context import TaskContext
from drake_director.core.tasks import Task, TaskFailed, number
from drake_director.tasks.common import robot_state


@dataclass(kw_only=True)
class FitAffordance(Task):
    """Runs a registered fitter (off the loop's thread) and puts its
    affordance in the scene, replacing the pose and dimensions of an
    affordance of that name. A fit below its quality threshold fails.

    The operator's hints (clicks) are the queue's ``hints:<affordance>``,
    used once. With ``ask`` and no hints yet, the operator is asked for them
    first; with ``automatic`` the fitter's ``<fitter>_auto`` form runs
    without hints. ``sweep_after`` >= 0 waits for a LIDAR sweep that ends
    that long after the task starts (one taken from where the robot now is)."""

    fitter: str = ""
    affordance: str = ""
    hints: dict[str, Any] = field(default_factory=dict)
    automatic: bool = False
    ask: str = ""
    sweep_after: float = number(-1.0, minimum=-1.0, unit="s", doc="-1: the latest sweep will do")
    timeout: float = number(60.0, minimum=0.1, unit="s", doc="longest wait for the sweep")

    def default_name(self) -> str:
        return f"fit {self.affordance}"

    async def run(self, ctx: TaskContext) -> None:
        app = ctx.app
        name = self.value(ctx, "fitter")
        affordance = self.value(ctx, "affordance")
        if self.value(ctx, "automatic"):
            name = f"{name}_auto"
        if name not in app.fitters:
            raise TaskFailed(f"no fitter '{name}'; registered: {', '.join(app.fitters) or 'none'}")
        ask = self.value(ctx, "ask")
        if ask and not self.value(ctx, "automatic") and affordance not in ctx.store.hints:
            if await ctx.prompt(ask) != "accept":
                raise TaskFailed(f"no hints for the fit of {affordance}: {ask}")
        hints = {**self.hints, **ctx.store.take_hints(affordance)}
        after = float(self.value(ctx, "sweep_after"))
        if getattr(app.fitters[name], "uses_sensors", False):
            hints.setdefault("newer_than", await _sensor_data(ctx, after, float(self.value(ctx, "timeout")),
                                                              camera="camera" not in hints))
        with app.busy:
            result = await asyncio.to_thread(app.fitters[name], app, hints)
        if result.affordance is None:
            raise TaskFailed(f"fit of {affordance} failed: {result.message or 'nothing found'}")
        if not result.ok:
            raise TaskFailed(f"fit of {affordance} failed: quality {result.quality:.3g} below "
                             f"{result.threshold:.3g}. {result.message}".strip())
        place_fit(app, affordance, result.affordance)
        for k, other in enumerate(result.others, start=2):
            place_fit(app, f"{affordance} {k}", other)
        _remove_stale(app, affordance, len(result.others) + 2)
        ctx.store.fits[affordance] = result
        ctx.log(f"fitted {affordance}: quality {result.quality:.3g}. {result.message}".strip())


async def _sensor_data(ctx: TaskContext, after: float, timeout: float, camera: bool) -> int:
    """Waits, on the robot's time, for a LIDAR sweep (one ending ``after``
    seconds from now when >= 0) and a camera frame; returns the sweep utime
    a fit must be newer than."""
    sensors = ctx.app.sensors
    newer = robot_state(ctx).utime + int(after * 1e6) if after >= 0.0 else -1
    if sensors.latest_cloud() is None:
        sensors.request_sweep()
    await ctx.wait_for(lambda: (c := sensors.latest_cloud()) is not None and c.utime > newer, timeout,
                       what="a LIDAR sweep from here" if after >= 0.0 else "a LIDAR sweep")
    if camera:
        if sensors.latest_image() is None:
            sensors.request_camera()
        await ctx.wait_for(lambda: sensors.latest_image() is not None, timeout, what="a head camera frame")
    return newer


def _remove_stale(app, name: str, first: int) -> None:
    """A refit that found fewer objects than the last one: the numbered ones
    past its count (``name first``, ...) are gone from the scene."""
    k = first
    while True:
        try:
            app.affordances.remove(f"{name} {k}")
        except ObjectModelError:
            return
        k += 1


def place_fit(app, name: str, fitted) -> None:
    """Puts a fitted affordance in the scene under ``name``: an affordance of
    that name and type takes the fit's pose and dimensions (its id, and so
    its sync history, stays); otherwise the fit replaces it."""
    try:
        existing = app.affordances.get(name)
    except ObjectModelError:
        existing = None
    if existing is not None and existing.properties.get("type") == fitted.properties.get("type"):
        values = {k: v for k, v in fitted.properties.values().items() if k not in ("name", "type", "visible")}
        existing.properties.update(values)
        return
    if existing is not None:
        app.model.remove(existing)
    fitted.properties.set("name", name)
    app.affordances.add(fitted)


__all__ = ["FitAffordance", "place_fit"]
