"""Saves a scene (affordances, frames, parameters) to a YAML file and back.

A load validates the whole file before touching the model, so a file with
a mistake is refused with a message naming the entry and the model keeps
what it had.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import yaml

from drake_director.core.affordances import Affordance, FrameItem, from_data, to_data
from drake_director.core.object_model import Item, ObjectModel
from drake_director.core.properties import Property, PropertyError

FORMAT = "drake-director-scene"
VERSION = 1
FOLDERS = ("affordances", "frames", "parameters")

_Dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class SceneFileError(ValueError):
    """A scene file that cannot be read; the message names file and entry."""


class ParameterItem(Item):
    """A named group of parameters (a task sequence's, for example) whose
    properties are declared at run time, so the file keeps declarations."""

    item_type = "parameters"

    def declare(self, prop: Property) -> None:
        attributes = {f.name: getattr(prop, f.name) for f in dataclasses.fields(Property)
                      if f.name not in ("name", "value", "kind")}
        self.properties.add(prop.name, prop.value, kind=prop.kind, **attributes)


def _plain(value: Any) -> Any:
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value


def item_to_data(item: Item) -> dict[str, Any]:
    if isinstance(item, ParameterItem):
        declared = [{**{f.name: _plain(getattr(p, f.name)) for f in dataclasses.fields(Property)}}
                    for p in item.properties if p.name not in ("name", "visible")]
        return {"id": item.id, "item_type": item.item_type, "name": item.name, "declared": declared}
    return to_data(item)


def item_from_data(data: dict[str, Any]) -> Item:
    if data.get("item_type") == "parameters":
        item = ParameterItem(data["name"], item_id=data["id"])
        for entry in data["declared"]:
            entry = dict(entry)
            kind = entry.pop("kind")
            name, value = entry.pop("name"), entry.pop("value")
            entry["choices"] = tuple(entry.get("choices", ()))
            if kind == "points":
                value = [tuple(p) for p in value]
            item.properties.add(name, value, kind=kind, **entry)
        return item
    return from_data(data)


def scene_data(model: ObjectModel) -> dict[str, Any]:
    data: dict[str, Any] = {"format": FORMAT, "version": VERSION}
    for folder in FOLDERS:
        container = model.container(folder)
        data[folder] = [item_to_data(c) for c in container.children
                        if isinstance(c, (Affordance, FrameItem, ParameterItem))]
    return data


def save_scene(model: ObjectModel, path: str | Path) -> Path:
    path = Path(path)
    text = yaml.dump(scene_data(model), Dumper=_Dumper, sort_keys=False, default_flow_style=None)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    tmp.replace(path)  # never a half-written scene
    return path


def read_scene(path: str | Path) -> dict[str, list[Item]]:
    """The items of a scene file, per folder, not yet in any model."""
    path = Path(path)
    try:
        data = yaml.load(path.read_text(), Loader=_Loader)
    except (OSError, yaml.YAMLError) as error:
        raise SceneFileError(f"{path}: cannot read the scene ({error})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise SceneFileError(f"{path}: not a drake-director scene (expected 'format: {FORMAT}')")
    if data.get("version") != VERSION:
        raise SceneFileError(f"{path}: scene version {data.get('version')} is not supported "
                             f"(this drake-director reads version {VERSION})")
    items: dict[str, list[Item]] = {}
    for folder in FOLDERS:
        items[folder] = []
        for k, entry in enumerate(data.get(folder) or []):
            try:
                items[folder].append(item_from_data(entry))
            except (PropertyError, KeyError, TypeError, ValueError) as error:
                raise SceneFileError(f"{path}: {folder}[{k}]: {error}") from None
    return items


def load_scene(model: ObjectModel, path: str | Path) -> dict[str, list[Item]]:
    """Replaces the model's affordances, frames and parameters by the file's.

    Parameter groups already in the model (a loaded sequence's) keep their
    item and take the file's values, so the queues using them see the change.
    """
    items = read_scene(path)
    kept = {c.id: c for c in model.container("parameters").children if isinstance(c, ParameterItem)}
    updates: dict[str, dict] = {}
    for item in items["parameters"]:
        if item.id in kept:
            target = kept[item.id].properties
            values = {k: v for k, v in item.properties.values().items() if k in target}
            try:
                for k, v in values.items():
                    target.validate(k, v)
            except PropertyError as error:
                raise SceneFileError(f"{path}: parameters '{item.name}': {error}") from None
            updates[item.id] = values
    for item_id, values in updates.items():
        kept[item_id].properties.update(values, force=True)
    for folder, entries in items.items():
        container = model.container(folder)
        for child in list(container.children):
            if child.id not in updates:
                model.remove(child)
        for item in entries:
            if item.id not in updates:
                model.add(item, container)
    return items


__all__ = ["ParameterItem", "SceneFileError", "load_scene", "read_scene", "save_scene", "scene_data"]
