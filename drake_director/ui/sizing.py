"""Widgets that keep a window's minimum size small, so the main window and
the task panel share one screen side by side and long text never widens
them: a frameless scroll area around a tall or wide panel, and a label
that wraps to the width it is given."""

from __future__ import annotations

from PySide6.QtWidgets import QFrame, QLabel, QScrollArea, QSizePolicy, QWidget


def scrolling(widget: QWidget) -> QScrollArea:
    """The widget in a frameless scroll area (it scrolls when given less room
    than it asks for)."""
    area = QScrollArea()
    area.setWidget(widget)
    area.setWidgetResizable(True)
    area.setFrameShape(QFrame.Shape.NoFrame)
    return area


def wrapping_label(text: str = "") -> QLabel:
    """A label that wraps its text to the width it is given and never asks
    for more."""
    label = QLabel(text)
    label.setWordWrap(True)
    label.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
    return label


__all__ = ["scrolling", "wrapping_label"]
