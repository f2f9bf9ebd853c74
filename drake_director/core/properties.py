"""Typed, ordered property sets: the state of every object-model item.

The UI generates its editors from the attributes (range, step, decimals,
choices, read-only, hidden), scripts set the same values, and both go
through one validation, so a bad value is refused with a message that names
the property, the value and what would be accepted, and nothing changes.
"""

from __future__ import annotations

import math
import numbers
import threading
from dataclasses import dataclass, replace
from typing import Any, Callable, Iterator, Literal, Sequence

Kind = Literal["bool", "int", "float", "str", "enum", "vector", "color", "points"]

Listener = Callable[["PropertySet", str, Any, Any], None]
"""Called as listener(property_set, name, old_value, new_value) after a change."""


class PropertyError(ValueError):
    """A value a property cannot take; the message says what it accepts."""


@dataclass(frozen=True)
class Property:
    """One property: its value and how it may be edited.

    ``vector`` values are tuples of ``length`` floats (``minimum``/``maximum``
    bound each element); ``color`` is an RGB tuple in [0, 1]; ``points`` is a
    tuple of 3-float tuples (a convex hull's vertices, for example).
    """

    name: str
    value: Any
    kind: Kind
    minimum: float | None = None
    maximum: float | None = None
    step: float | None = None
    decimals: int | None = None
    choices: tuple[str, ...] = ()
    length: int | None = None
    read_only: bool = False
    hidden: bool = False
    unit: str = ""
    doc: str = ""


def _kind_of(value: Any, choices: Sequence[str]) -> Kind:
    if choices:
        return "enum"
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int):
        return "int"
    if isinstance(value, float):
        return "float"
    if isinstance(value, str):
        return "str"
    if isinstance(value, (tuple, list)):
        return "vector"
    raise PropertyError(f"cannot infer a property kind from {value!r}; pass kind=")


class PropertySet:
    """Ordered properties with validation and change notification.

    Listeners run in the thread that made the change, after it is made; a
    view on another thread (Qt) marshals the notification itself.
    """

    def __init__(self, owner: str = ""):
        self.owner = owner
        self._props: dict[str, Property] = {}
        self._listeners: list[Listener] = []
        self._lock = threading.RLock()

    # -- declaration -----------------------------------------------------------
    def add(self, name: str, value: Any, *, kind: Kind | None = None, **attributes: Any) -> Property:
        """Declares a property; its initial value is validated like any other."""
        if name in self._props:
            raise PropertyError(f"{self._where()}property '{name}' is declared twice")
        choices = tuple(attributes.pop("choices", ()))
        kind = kind or _kind_of(value, choices)
        if kind == "vector" and attributes.get("length") is None:
            attributes["length"] = len(value)
        prop = Property(name, None, kind, choices=choices, **attributes)
        prop = replace(prop, value=self._validate(prop, value))
        with self._lock:
            self._props[name] = prop
        return prop

    # -- access ------------------------------------------------------------------
    def __contains__(self, name: str) -> bool:
        return name in self._props

    def __iter__(self) -> Iterator[Property]:
        return iter(list(self._props.values()))

    def names(self) -> list[str]:
        return list(self._props)

    def property(self, name: str) -> Property:
        try:
            return self._props[name]
        except KeyError:
            raise PropertyError(f"{self._where()}has no property '{name}'; it has: "
                                f"{', '.join(self._props) or 'none'}") from None

    def get(self, name: str) -> Any:
        return self.property(name).value

    def values(self) -> dict[str, Any]:
        """Name -> value, in declaration order (hidden ones included)."""
        return {p.name: p.value for p in self._props.values()}

    # -- change ----------------------------------------------------------------
    def set(self, name: str, value: Any, *, force: bool = False) -> bool:
        """Sets a value after validating it; returns whether it changed.

        ``force`` lets the owning code update a read-only property (a derived
        figure); operators and scripts cannot.
        """
        with self._lock:
            prop = self.property(name)
            if prop.read_only and not force:
                raise PropertyError(f"{self._where()}property '{name}' is read-only")
            new = self._validate(prop, value)
            old = prop.value
            if new == old:
                return False
            self._props[name] = replace(prop, value=new)
        for listener in list(self._listeners):
            listener(self, name, old, new)
        return True

    def update(self, values: dict[str, Any], *, force: bool = False) -> list[str]:
        """Sets several values; all are validated before any is changed."""
        with self._lock:
            checked = {n: self._validate(self.property(n), v) for n, v in values.items()}
            for n in checked:
                if self.property(n).read_only and not force:
                    raise PropertyError(f"{self._where()}property '{n}' is read-only")
            return [n for n, v in checked.items() if self.set(n, v, force=force)]

    def validate(self, name: str, value: Any) -> Any:
        """The value as the property would store it; raises PropertyError."""
        return self._validate(self.property(name), value)

    def connect(self, listener: Listener) -> Callable[[], None]:
        """Adds a change listener; returns a function that removes it."""
        self._listeners.append(listener)
        return lambda: self._listeners.remove(listener) if listener in self._listeners else None

    # -- validation ------------------------------------------------------------
    def _where(self) -> str:
        return f"'{self.owner}': " if self.owner else ""

    def _fail(self, prop: Property, value: Any, problem: str) -> PropertyError:
        return PropertyError(f"{self._where()}property '{prop.name}' cannot be {value!r}: {problem}")

    def _number(self, prop: Property, value: Any, integer: bool) -> float | int:
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise self._fail(prop, value, "expected a number")
        if integer:
            if float(value) != int(value):
                raise self._fail(prop, value, "expected a whole number")
            value = int(value)
        else:
            value = float(value)
            if not math.isfinite(value):
                raise self._fail(prop, value, "expected a finite number")
        unit = f" {prop.unit}" if prop.unit else ""
        if prop.minimum is not None and value < prop.minimum:
            raise self._fail(prop, value, f"the minimum is {prop.minimum}{unit}")
        if prop.maximum is not None and value > prop.maximum:
            raise self._fail(prop, value, f"the maximum is {prop.maximum}{unit}")
        return value

    def _validate(self, prop: Property, value: Any) -> Any:
        kind = prop.kind
        if kind == "bool":
            if not isinstance(value, bool):
                raise self._fail(prop, value, "expected true or false")
            return value
        if kind in ("int", "float"):
            return self._number(prop, value, kind == "int")
        if kind == "str":
            if not isinstance(value, str):
                raise self._fail(prop, value, "expected text")
            return value
        if kind == "enum":
            if value not in prop.choices:
                raise self._fail(prop, value, f"choose one of {', '.join(prop.choices)}")
            return value
        if kind in ("vector", "color"):
            length = 3 if kind == "color" else prop.length
            try:
                items = list(value)
            except TypeError:
                raise self._fail(prop, value, f"expected {length} numbers") from None
            if len(items) != length:
                raise self._fail(prop, value, f"expected {length} numbers, got {len(items)}")
            bounded = prop if kind == "vector" else replace(prop, minimum=0.0, maximum=1.0)
            return tuple(self._number(bounded, v, False) for v in items)
        if kind == "points":
            try:
                points = tuple(tuple(float(c) for c in p) for p in value)
            except (TypeError, ValueError):
                raise self._fail(prop, "...", "expected a list of [x, y, z] points") from None
            if any(len(p) != 3 or not all(math.isfinite(c) for c in p) for p in points):
                raise self._fail(prop, "...", "every point needs 3 finite coordinates")
            return points
        raise PropertyError(f"{self._where()}property '{prop.name}' has an unknown kind '{kind}'")


__all__ = ["Kind", "Listener", "Property", "PropertyError", "PropertySet"]
