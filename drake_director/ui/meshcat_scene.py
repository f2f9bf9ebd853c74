"""Affordances and their frames drawn in Drake's Meshcat, following the
object model: created, moved, resized, recoloured, hidden or removed
anywhere (the properties panel, a fit, another instance through the sync),
the drawing changes with it.

Meshcat takes calls only on its own thread: the listeners hand each
drawing to ``run`` (a MeshcatHost's ``post``), or draw at once when the
model is only changed on Meshcat's thread (the default); nothing waits on Qt.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
from pydrake.geometry import Convex, Meshcat, Rgba
from scipy.spatial import ConvexHull

from drake_director.core.affordances import Affordance, FrameItem
from drake_director.core.object_model import Item, ObjectModel

PREFIX = "/drake_director/affordances"
TRIAD_LENGTH = 0.08
_POSE = {"position", "rpy"}
_AXES = ((0, Rgba(0.9, 0.1, 0.1, 1.0)), (1, Rgba(0.1, 0.8, 0.1, 1.0)), (2, Rgba(0.1, 0.3, 0.9, 1.0)))


class AffordanceDrawing:
    def __init__(self, model: ObjectModel, meshcat: Meshcat, prefix: str = PREFIX,
                 run: Callable[..., None] | None = None):
        self.model, self.meshcat, self.prefix = model, meshcat, prefix
        self._run = run or (lambda fn, *args, key=None: fn(*args))
        self._disconnects = [model.connect("added", lambda item: self._run(self._on_added, item)),
                             model.connect("removed", lambda item: self._run(self._on_removed, item, item.parent)),
                             model.connect("changed", lambda item, name, old, new:
                                           self._run(self._on_changed, item, name, new))]
        for item in model.items(Affordance):
            self._run(self.draw, item)

    def close(self) -> None:
        for disconnect in self._disconnects:
            disconnect()
        self._run(self.meshcat.Delete, self.prefix)

    def path(self, affordance: Affordance) -> str:
        return f"{self.prefix}/{affordance.id}"

    # -- drawing ---------------------------------------------------------------------------
    def draw(self, affordance: Affordance) -> None:
        path = self.path(affordance)
        self.meshcat.Delete(f"{path}/geometry")
        color = affordance.properties.get("color")
        rgba = Rgba(*color, affordance.properties.get("alpha")) if "alpha" in affordance.properties \
            else Rgba(*color, 1.0)
        for k, (X_BG, shape) in enumerate(affordance.geometries()):
            part = f"{path}/geometry/{k}"
            if isinstance(shape, Convex) and affordance.type_name == "convex_hull":
                points = np.array(affordance.dim("points"))
                hull = ConvexHull(points)
                self.meshcat.SetTriangleMesh(part, points.T, hull.simplices.T, rgba)
            else:
                self.meshcat.SetObject(part, shape, rgba)
            self.meshcat.SetTransform(part, X_BG)
        self.draw_frames(affordance)
        self.meshcat.SetTransform(path, affordance.pose())
        self.meshcat.SetProperty(path, "visible", bool(affordance.properties.get("visible")))

    def draw_frames(self, affordance: Affordance) -> None:
        path = self.path(affordance)
        self.meshcat.Delete(f"{path}/frames")
        for name, frame in affordance.frames().items():
            X = frame.local_pose()
            for axis, rgba in _AXES:
                end = X.translation() + TRIAD_LENGTH * X.rotation().col(axis)
                self.meshcat.SetLineSegments(f"{path}/frames/{name}/{'xyz'[axis]}",
                                             X.translation().reshape(3, 1), end.reshape(3, 1), 2.0, rgba)

    # -- model events (on Meshcat's thread) ------------------------------------------------
    def _on_added(self, item: Item) -> None:
        if isinstance(item, Affordance):
            self.draw(item)
        elif isinstance(item, FrameItem) and isinstance(item.parent, Affordance):
            self.draw_frames(item.parent)

    def _on_removed(self, item: Item, parent: Item | None) -> None:
        """``parent``: where the item was when it was removed (taken at the event:
        this runs later, on Meshcat's thread)."""
        if isinstance(item, Affordance):
            self.meshcat.Delete(self.path(item))
        elif isinstance(item, FrameItem) and isinstance(parent, Affordance) and parent.model is not None:
            self.draw_frames(parent)

    def _on_changed(self, item: Item, name: str, new) -> None:
        if isinstance(item, FrameItem):
            if isinstance(item.parent, Affordance):
                self.draw_frames(item.parent)
            return
        if not isinstance(item, Affordance):
            return
        path = self.path(item)
        if name in _POSE:
            self.meshcat.SetTransform(path, item.pose())
        elif name == "visible":
            self.meshcat.SetProperty(path, "visible", bool(new))
        elif name != "name":
            self.draw(item)


__all__ = ["AffordanceDrawing", "PREFIX"]
