"""Editors generated from a property set, two-way: an edit sets the core
property (a refused value shows its reason and the editor goes back), a
change in the core updates the editor."""

from __future__ import annotations

from typing import Any

from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QLabel,
    QLineEdit,
    QSpinBox,
    QWidget,
)

from drake_director.core.properties import Property, PropertyError, PropertySet
from drake_director.ui.qt_bridge import EventBridge


def _text(value: Any) -> str:
    if isinstance(value, (tuple, list)):
        return ", ".join(_text(v) for v in value)
    return f"{value:g}" if isinstance(value, float) else str(value)


def _parse_numbers(text: str) -> tuple[float, ...]:
    try:
        return tuple(float(x) for x in text.replace("(", " ").replace(")", " ").replace(",", " ").split())
    except ValueError:
        raise PropertyError(f"'{text}' is not a list of numbers") from None


class PropertyForm(QWidget):
    def __init__(self, props: PropertySet, parent: QWidget | None = None, *, exclude: tuple[str, ...] = ()):
        super().__init__(parent)
        self.props = props
        self.editors: dict[str, QWidget] = {}
        layout = QFormLayout(self)
        for prop in props:
            if prop.hidden or prop.name in exclude:
                continue
            editor = self._make(prop)
            editor.setEnabled(not prop.read_only)
            editor.setToolTip(prop.doc or prop.name)
            label = f"{prop.name} [{prop.unit}]" if prop.unit else prop.name
            layout.addRow(label, editor)
            self.editors[prop.name] = editor
        self.error = QLabel("")
        self.error.setStyleSheet("color: #c0392b")
        self.error.setWordWrap(True)
        layout.addRow(self.error)
        self._bridge = EventBridge(self._on_core_change, self)
        self._disconnect = props.connect(self._bridge.listener)
        self.destroyed.connect(lambda *_: self._disconnect())

    # -- editors ---------------------------------------------------------------------
    def _make(self, prop: Property) -> QWidget:
        name = prop.name
        if prop.kind == "bool":
            w = QCheckBox()
            w.setChecked(bool(prop.value))
            w.toggled.connect(lambda on, n=name: self._set(n, bool(on)))
        elif prop.kind == "int":
            w = QSpinBox()
            w.setRange(int(prop.minimum) if prop.minimum is not None else -2**31,
                       int(prop.maximum) if prop.maximum is not None else 2**31 - 1)
            w.setSingleStep(int(prop.step or 1))
            w.setValue(int(prop.value))
            w.editingFinished.connect(lambda n=name, w=w: self._set(n, w.value()))
        elif prop.kind == "float":
            w = QDoubleSpinBox()
            w.setDecimals(prop.decimals if prop.decimals is not None else 3)
            w.setRange(prop.minimum if prop.minimum is not None else -1e9,
                       prop.maximum if prop.maximum is not None else 1e9)
            w.setSingleStep(prop.step or 0.1)
            w.setValue(float(prop.value))
            w.editingFinished.connect(lambda n=name, w=w: self._set(n, w.value()))
        elif prop.kind == "enum":
            w = QComboBox()
            w.addItems(list(prop.choices))
            w.setCurrentText(str(prop.value))
            w.currentTextChanged.connect(lambda text, n=name: self._set(n, text))
        elif prop.kind == "str":
            w = QLineEdit(str(prop.value))
            w.editingFinished.connect(lambda n=name, w=w: self._set(n, w.text()))
        else:  # vector, color, points: numbers typed as a list
            w = QLineEdit(_text(prop.value))
            w.editingFinished.connect(lambda n=name, w=w: self._set_numbers(n, w.text()))
        return w

    def _set(self, name: str, value: Any) -> None:
        try:
            self.props.set(name, value)
            self.error.setText("")
        except PropertyError as e:
            self.error.setText(str(e))
            self._show(name, self.props.get(name))

    def _set_numbers(self, name: str, text: str) -> None:
        prop = self.props.property(name)
        try:
            numbers = _parse_numbers(text)
            if prop.kind == "points":
                if len(numbers) % 3:
                    raise PropertyError(f"'{name}': points need x, y, z triples")
                numbers = tuple(tuple(numbers[k:k + 3]) for k in range(0, len(numbers), 3))
            self._set(name, numbers)
        except PropertyError as e:
            self.error.setText(str(e))
            self._show(name, self.props.get(name))

    # -- core -> UI --------------------------------------------------------------------
    def _on_core_change(self, args) -> None:
        _, name, _, new = args
        self._show(name, new)

    def _show(self, name: str, value: Any) -> None:
        w = self.editors.get(name)
        if w is None:
            return
        w.blockSignals(True)
        if isinstance(w, QCheckBox):
            w.setChecked(bool(value))
        elif isinstance(w, QSpinBox):
            w.setValue(int(value))
        elif isinstance(w, QDoubleSpinBox):
            w.setValue(float(value))
        elif isinstance(w, QComboBox):
            w.setCurrentText(str(value))
        else:
            w.setText(_text(value))
        w.blockSignals(False)
