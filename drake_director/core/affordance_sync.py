"""Keeps the affordances of several Director instances equal, over LCM.

Each affordance carries a (version, origin) key. A local edit bumps the
version when it is sent; a received state replaces the local one only when
its key is greater (higher version, then greater origin id), so every
instance ends with the same state whatever order messages arrive in.
Removals are versioned states too (tombstones), so a stale update cannot
bring a deleted affordance back. Edits are coalesced: at most one message
per ``period`` (30 Hz), the first after a quiet spell at once. An instance
asks its peers for everything when it starts; each answers with its whole
collection. Messages are plain data; malformed ones (undecodable, or an
affordance with a non-finite pose or unreadable properties) are logged,
skipped and counted in ``refusals`` on their channel.
"""

from __future__ import annotations

import json
import logging
import math
import struct
import threading
import time
import uuid
from typing import Callable

import lcm
from pydrake.math import RigidTransform

from drake_director.core.affordance_manager import AffordanceManager
from drake_director.core.affordances import Affordance, FrameItem, apply_data, from_data, to_data
from drake_director.core.object_model import Item
from drake_director.core.properties import PropertyError
from drake_director.comms.lcm_handle import subscribe
from drake_director.comms.refusals import Refusals, Refused
from drake_director.comms.lcmtypes import affordance_request_t, affordance_set_t, affordance_t

log = logging.getLogger(__name__)

Key = tuple[int, str]
ERRORS_KEPT = 100
"""The last refused messages' texts kept in ``AffordanceSync.errors`` (a storm must not fill memory)."""


def encode_affordance(data: dict, key: Key, X_WB: RigidTransform | None) -> affordance_t:
    """Plain data (``to_data``) to a message; ``data`` None-free."""
    msg = affordance_t()
    msg.id = data["id"]
    msg.version, msg.origin = key
    props = data["properties"]
    msg.type, msg.name = props.get("type", ""), props.get("name", "")
    if X_WB is not None:
        msg.position = list(X_WB.translation())
        msg.quaternion = list(X_WB.rotation().ToQuaternion().wxyz())
    else:
        msg.position, msg.quaternion = [0.0] * 3, [1.0, 0.0, 0.0, 0.0]
    msg.num_properties = len(props)
    msg.property_name = list(props)
    msg.property_json = [json.dumps(v) for v in props.values()]
    frames = data.get("frames", [])
    msg.num_frames = len(frames)
    msg.frame_id = [f["id"] for f in frames]
    msg.frame_name = [f["properties"]["name"] for f in frames]
    msg.frame_derived = [bool(f["properties"].get("derived", False)) for f in frames]
    msg.frame_position = [list(f["properties"]["position"]) for f in frames]
    msg.frame_rpy = [list(f["properties"]["rpy"]) for f in frames]
    return msg


def _no_constant(name: str):
    raise ValueError(f"{name} is not a number a property can hold")


def decode_affordance(msg: affordance_t) -> dict:
    """A message back to plain data; raises PropertyError when malformed."""
    numbers = [*msg.position, *msg.quaternion, *(v for row in msg.frame_position for v in row),
               *(v for row in msg.frame_rpy for v in row)]
    if not all(math.isfinite(v) for v in numbers):
        raise PropertyError(f"affordance {msg.id}: its pose or a frame's is not finite (NaN or inf)")
    if not (len(msg.frame_id) == len(msg.frame_name) == len(msg.frame_derived) == len(msg.frame_position)
            == len(msg.frame_rpy) == msg.num_frames):
        raise PropertyError(f"affordance {msg.id}: num_frames {msg.num_frames} does not match its frame arrays")
    try:
        props = {n: json.loads(j, parse_constant=_no_constant)
                 for n, j in zip(msg.property_name, msg.property_json, strict=True)}
    except (ValueError, TypeError) as error:
        raise PropertyError(f"affordance {msg.id}: unreadable property values ({error})") from None
    frames = []
    for k in range(msg.num_frames):
        frames.append({"id": msg.frame_id[k], "item_type": "frame",
                       "properties": {"name": msg.frame_name[k], "visible": True,
                                      "position": list(msg.frame_position[k]),
                                      "rpy": list(msg.frame_rpy[k]), "derived": msg.frame_derived[k]}})
    return {"id": msg.id, "item_type": "affordance", "properties": props, "frames": frames}


class AffordanceSync:
    """Publishes local affordance edits and applies peers' ones.

    Call ``process_pending()`` often (the app's LCM thread does, every few
    ms): it flushes coalesced edits. Received messages are applied by the
    LCM handlers, i.e. in whatever thread dispatches the handle.
    """

    def __init__(self, manager: AffordanceManager, handle: lcm.LCM, channel: str, request_channel: str,
                 *, origin: str | None = None, period: float = 1.0 / 30.0,
                 clock: Callable[[], float] = time.monotonic, refusals: Refusals | None = None):
        self.manager = manager
        self.refusals = refusals if refusals is not None else Refusals()
        self.origin = origin or uuid.uuid4().hex[:8]
        self.period = period
        self.errors: list[str] = []
        self.received = 0
        self._handle, self._channel, self._request_channel = handle, channel, request_channel
        self._clock = clock
        self._keys: dict[str, Key] = {}
        self._removed: set[str] = set()
        self._dirty: set[str] = set()
        self._applying = 0
        self._last_flush = -1e9
        self._lock = threading.RLock()
        self.on_applied: list[Callable[[str], None]] = []
        model = manager.model
        self._disconnect = [model.connect("added", self._on_added), model.connect("removed", self._on_removed),
                            model.connect("changed", self._on_changed)]
        subscribe(handle, channel, self._on_set, self.refusals)
        subscribe(handle, request_channel, self._on_request, self.refusals)

    def close(self) -> None:
        for disconnect in self._disconnect:
            disconnect()

    # -- local edits -------------------------------------------------------------
    def _affordance_of(self, item: Item) -> Affordance | None:
        if isinstance(item, Affordance):
            return item
        if isinstance(item, FrameItem) and isinstance(item.parent, Affordance):
            return item.parent
        return None

    def _mark(self, item_id: str) -> None:
        with self._lock:
            if not self._applying:
                self._dirty.add(item_id)

    def _on_added(self, item: Item) -> None:
        aff = self._affordance_of(item)
        if aff is not None and aff.parent is self.manager.container:
            self._mark(aff.id)

    def _on_removed(self, item: Item) -> None:
        if isinstance(item, Affordance):
            self._mark(item.id)
        elif isinstance(item, FrameItem) and isinstance(item.parent, Affordance):
            self._mark(item.parent.id)

    def _on_changed(self, item: Item, name: str, old, new) -> None:
        aff = self._affordance_of(item)
        if aff is not None and aff.parent is self.manager.container:
            self._mark(aff.id)

    def key(self, affordance_id: str) -> Key:
        return self._keys.get(affordance_id, (0, ""))

    def _state_message(self, item_id: str) -> affordance_t:
        item = self.manager.model.get(item_id)
        if isinstance(item, Affordance) and item.parent is self.manager.container:
            return encode_affordance(to_data(item), self.key(item_id), item.pose())
        msg = encode_affordance({"id": item_id, "properties": {}}, self.key(item_id), None)
        msg.removed = True
        return msg

    def process_pending(self) -> int:
        """Sends the coalesced edits when a period has passed; returns how many."""
        with self._lock:
            now = self._clock()
            if not self._dirty or now - self._last_flush < self.period:
                return 0
            messages = []
            for item_id in sorted(self._dirty):
                self._keys[item_id] = (self.key(item_id)[0] + 1, self.origin)
                item = self.manager.model.get(item_id)
                if item is None:
                    self._removed.add(item_id)
                else:
                    self._removed.discard(item_id)
                messages.append(self._state_message(item_id))
            self._dirty.clear()
            self._last_flush = now
        self._publish(messages, "")
        return len(messages)

    def request_all(self) -> None:
        """Asks the peers for their collections (done once on start-up)."""
        msg = affordance_request_t()
        msg.utime = int(time.time() * 1e6)
        msg.origin = self.origin
        msg.request_id = uuid.uuid4().hex[:8]
        self._handle.publish(self._request_channel, msg.encode())

    def _publish(self, messages: list[affordance_t], reply_to: str) -> None:
        out = affordance_set_t()
        out.utime = int(time.time() * 1e6)
        out.origin = self.origin
        out.reply_to = reply_to
        out.num_affordances = len(messages)
        out.affordances = messages
        self._handle.publish(self._channel, out.encode())

    # -- peers -------------------------------------------------------------------
    def _on_request(self, data: bytes) -> None:
        try:
            request = affordance_request_t.decode(data)
        except (ValueError, IndexError, struct.error) as error:
            raise Refused(self._error(f"unreadable affordance request ({error})")) from None
        if request.origin == self.origin:
            return
        with self._lock:
            # Unsent local changes (key 0) go out with the next flush instead.
            ids = [a.id for a in self.manager.affordances() if self.key(a.id)[0] > 0]
            ids += sorted(self._removed - set(ids))
            messages = [self._state_message(i) for i in ids]
        self._publish(messages, request.request_id)

    def _on_set(self, data: bytes) -> None:
        try:
            update = affordance_set_t.decode(data)
        except (ValueError, IndexError, struct.error) as error:
            raise Refused(self._error(f"unreadable affordance message ({error})")) from None
        if update.origin == self.origin:
            return
        refused = []
        for msg in update.affordances:  # the good ones apply, whatever the others hold
            try:
                self._apply(msg)
            except (PropertyError, KeyError, TypeError, ValueError, AttributeError) as error:
                refused.append(self._error(f"affordance '{msg.name or msg.id}' from {update.origin} "
                                           f"not applied: {error}"))
        if refused:
            raise Refused(f"{len(refused)} of {len(update.affordances)} affordances refused; the last: {refused[-1]}")

    def _apply(self, msg: affordance_t) -> None:
        key = (int(msg.version), msg.origin)
        model = self.manager.model
        with self._lock:
            if key <= self.key(msg.id):
                return
            item = model.get(msg.id)
            self._applying += 1
            try:
                if msg.removed:
                    if item is not None:
                        model.remove(item)
                    self._removed.add(msg.id)
                else:
                    data = decode_affordance(msg)
                    if isinstance(item, Affordance) and item.properties.get("type") == msg.type:
                        apply_data(item, data)
                    else:
                        if item is not None:
                            model.remove(item)
                        self.manager.add(from_data(data))
                    self._removed.discard(msg.id)
            finally:
                self._applying -= 1
            self._keys[msg.id] = key
            self._dirty.discard(msg.id)
            self.received += 1
        for callback in list(self.on_applied):
            callback(msg.id)

    def _error(self, text: str) -> str:
        """Keeps ``text`` among ``errors`` (the last ERRORS_KEPT); returns it."""
        log.debug(text)
        self.errors.append(text)
        del self.errors[:-ERRORS_KEPT]
        return text


__all__ = ["AffordanceSync", "decode_affordance", "encode_affordance"]
