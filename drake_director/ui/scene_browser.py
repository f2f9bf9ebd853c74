"""The scene browser and properties panel (the main window's left dock): the
object model as a tree, and editors generated from the selected item's
property set. Both follow the core: items added or removed anywhere (a fit,
another operator's instance through the sync, a script) appear and vanish,
renames show; an edit in the panel sets the core property."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QLabel, QSplitter, QTreeWidget, QTreeWidgetItem, QVBoxLayout, QWidget

from drake_director.core.object_model import Item, ObjectModel
from drake_director.ui.property_form import PropertyForm
from drake_director.ui.qt_bridge import EventBridge


class SceneBrowser(QWidget):
    def __init__(self, model: ObjectModel, parent: QWidget | None = None):
        super().__init__(parent)
        self.model = model
        self.tree = QTreeWidget()
        self.tree.setHeaderLabels(["item", "type"])
        self.tree.currentItemChanged.connect(lambda current, _previous: self._select(current))
        self.properties = QWidget()
        self._properties_layout = QVBoxLayout(self.properties)
        self._properties_layout.addWidget(QLabel("select an item"))
        self.form: PropertyForm | None = None
        self.nodes: dict[str, QTreeWidgetItem] = {}
        splitter = QSplitter(Qt.Orientation.Vertical)
        splitter.addWidget(self.tree)
        splitter.addWidget(self.properties)
        QVBoxLayout(self).addWidget(splitter)
        for item in model.root.descendants():
            self._add(item)
        self._bridge = EventBridge(self._on_event, self)
        self._disconnects = [model.connect("added", lambda item: self._bridge.listener(("added", item))),
                             model.connect("removed", lambda item: self._bridge.listener(("removed", item))),
                             model.connect("changed", lambda item, name, old, new:
                                           self._bridge.listener(("changed", item, name)))]
        self.destroyed.connect(lambda *_: [d() for d in self._disconnects])

    # -- the tree (UI thread) ----------------------------------------------------------------
    def _add(self, item: Item) -> None:
        if item.id in self.nodes or item.parent is None:
            return
        node = QTreeWidgetItem([item.name, item.item_type])
        node.setData(0, Qt.ItemDataRole.UserRole, item.id)
        parent = self.nodes.get(item.parent.id) if item.parent.id != "root" else None
        if item.parent.id != "root" and parent is None:
            self._add(item.parent)
            parent = self.nodes.get(item.parent.id)
        (parent.addChild(node) if parent is not None else self.tree.addTopLevelItem(node))
        node.setExpanded(True)
        self.nodes[item.id] = node
        self.tree.resizeColumnToContents(0)

    def _remove(self, item: Item) -> None:
        node = self.nodes.pop(item.id, None)
        if node is None:
            return
        for child_id in [k for k, n in self.nodes.items() if _is_under(n, node)]:
            self.nodes.pop(child_id)
        (node.parent() or self.tree.invisibleRootItem()).removeChild(node)

    def _on_event(self, event) -> None:
        kind, item = event[0], event[1]
        if kind == "added":
            self._add(item)
        elif kind == "removed":
            self._remove(item)
        elif kind == "changed" and event[2] == "name" and item.id in self.nodes:
            self.nodes[item.id].setText(0, item.name)

    def select(self, item: Item) -> None:
        self.tree.setCurrentItem(self.nodes[item.id])

    def _select(self, node: QTreeWidgetItem | None) -> None:
        if self.form is not None:
            self.form.setParent(None)
            self.form.deleteLater()
            self.form = None
        while self._properties_layout.count():
            widget = self._properties_layout.takeAt(0).widget()
            if widget is not None:
                widget.setParent(None)
        item = self.model.get(node.data(0, Qt.ItemDataRole.UserRole)) if node is not None else None
        if item is None:
            self._properties_layout.addWidget(QLabel("select an item"))
            return
        self.form = PropertyForm(item.properties)
        self._properties_layout.addWidget(QLabel(f"<b>{item.name}</b> ({item.item_type})"))
        self._properties_layout.addWidget(self.form)


def _is_under(node: QTreeWidgetItem, ancestor: QTreeWidgetItem) -> bool:
    parent = node.parent()
    while parent is not None:
        if parent is ancestor:
            return True
        parent = parent.parent()
    return False
