"""The drawing streams' queue: order kept, a keyed item replaced by its newer value, close drains."""

from __future__ import annotations

import threading

from drake_director.ui.latest_queue import LatestQueue


def test_order_is_kept_and_a_key_keeps_only_its_newest_item():
    q = LatestQueue()
    q.put("a")
    q.put(("state", 1), key="state")
    q.put("b")
    q.put(("state", 2), key="state")  # replaces the queued state, keeps its place
    assert q.take(timeout=0) == ["a", ("state", 2), "b"]
    assert q.take(timeout=0.01) == []


def test_take_waits_for_a_put_and_close_drains_then_ends():
    q = LatestQueue()
    got = []
    t = threading.Thread(target=lambda: got.append(q.take()))
    t.start()
    q.put("x")
    t.join(timeout=5)
    assert got == [["x"]]
    q.put("last")
    q.close()
    assert q.put("late") is False
    assert q.take() == ["last"] and q.take() == []
