"""The Qt panels driven offscreen. Task panel: accept, reject, pause, continue,
step, skip, a failing task in red and resume re-running it; parameters
edited in the panel change the core and the other way round; shortcuts.
Scene browser: follows the object model, edits it."""

from __future__ import annotations

import os
import textwrap

import pytest

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from conftest import ROOT  # noqa: E402
from drake_director.core.app import App  # noqa: E402
from drake_director.comms.lcm_handle import make_lcm  # noqa: E402
from drake_director.config.robot_config import load_robot_config  # noqa: E402

SEQUENCE = '''
"""A panel test: prompts, a task that fails once, a long task, a macro."""
import threading, time
from drake_director.tasks import SetParameter, UserPrompt
from drake_director.core.task_sequence import Macro, TaskSequence
from drake_director.core.tasks import TaskFailed, TaskGroup, as_task

GATE = threading.Event()
FAILS = {"count": 1}

def flaky():
    if FAILS["count"] > 0:
        FAILS["count"] -= 1
        raise TaskFailed("the flaky task failed on purpose")

def long_task():
    while not GATE.is_set():
        yield 0.01

def make_sequence():
    tasks = TaskGroup("drill", [
        UserPrompt(name="approve fit", message="Is the drill fitted well?"),
        TaskGroup("plan", [as_task(flaky), UserPrompt(name="approve plan", message="Approve the plan?")]),
        as_task(long_task),
        UserPrompt(name="last", message="Done?"),
    ])
    sequence = TaskSequence("panel_test", tasks)
    sequence.params.add("side", "left", choices=("left", "right"))
    sequence.params.add("speed", 0.5, minimum=0.1, maximum=1.0, decimals=2)
    sequence.macros.append(Macro("use right hand", [SetParameter(parameter="side", value_to_set="right")]))
    return sequence
'''


@pytest.fixture
def app(tmp_path):
    (tmp_path / "panel_test.py").write_text(textwrap.dedent(SEQUENCE))
    robot = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
    app = App(robot, handle=make_lcm("memq://"), pump=False, request_affordances=False,
              sequence_paths=[tmp_path])
    yield app
    app.close()


@pytest.fixture
def panel(qtbot, app):
    from drake_director.ui.task_panel import TaskPanel

    queue = app.load_task_sequence("panel_test")
    widget = TaskPanel(app)
    qtbot.addWidget(widget)
    widget.show()
    return widget, widget.queue_tabs["panel_test"], queue


def statuses(tab) -> list[str]:
    return [tab.items[k].text(1) for k in sorted(tab.items)]


def test_the_panel_drives_a_sequence_through_its_semantics(qtbot, panel):
    widget, tab, queue = panel
    module = queue.entries[3].task  # the long task: its module globals hold its gate
    gate = module.fn.__globals__["GATE"]
    assert [tab.items[k].text(0) for k in sorted(tab.items)] == ["approve fit", "flaky", "approve plan",
                                                                    "long_task", "last"]
    tab.buttons["continue"].click()
    qtbot.waitUntil(lambda: tab.accept_button.isEnabled(), timeout=5000)
    assert tab.prompt.text() == "Is the drill fitted well?"
    assert statuses(tab)[0] == "running" and tab.items[0].font(0).bold()
    tab.accept_button.click()
    # The flaky task fails: the queue pauses, the failure shows in red in the log.
    qtbot.waitUntil(lambda: queue.state == "paused" and statuses(tab)[1] == "failed", timeout=5000)
    qtbot.waitUntil(lambda: "failed on purpose" in tab.log.toPlainText(), timeout=5000)
    assert "#c0392b" in tab.log.toHtml().lower()
    assert "the flaky task failed on purpose" in tab.state.text()
    # Continue re-runs the failed task, which now succeeds; then the next prompt.
    tab.buttons["continue"].click()
    qtbot.waitUntil(lambda: tab.prompt.text() == "Approve the plan?", timeout=5000)
    assert statuses(tab)[:2] == ["succeeded", "succeeded"]
    tab.reject_button.click()  # a rejected prompt fails its task and pauses
    qtbot.waitUntil(lambda: queue.state == "paused" and statuses(tab)[2] == "failed", timeout=5000)
    # Step runs just that task again (accepted this time) and pauses after it.
    tab.buttons["step"].click()
    qtbot.waitUntil(lambda: tab.accept_button.isEnabled(), timeout=5000)
    tab.accept_button.click()
    qtbot.waitUntil(lambda: queue.state == "paused" and statuses(tab)[2] == "succeeded", timeout=5000)
    assert statuses(tab)[3] == "pending"
    # Continue into the long task; Pause interrupts it, Skip passes over it.
    tab.buttons["continue"].click()
    qtbot.waitUntil(lambda: statuses(tab)[3] == "running", timeout=5000)
    assert tab.buttons["pause"].isEnabled() and not tab.buttons["continue"].isEnabled()
    tab.buttons["pause"].click()
    qtbot.waitUntil(lambda: queue.state == "paused" and statuses(tab)[3] == "pending", timeout=5000)
    tab.buttons["skip"].click()
    qtbot.waitUntil(lambda: statuses(tab)[3] == "skipped", timeout=5000)
    # Run from a selected task: back to the long one, let it finish this time.
    gate.set()
    tab.tree.setCurrentItem(tab.items[3])
    tab.buttons["run_selected"].click()
    qtbot.waitUntil(lambda: tab.prompt.text() == "Done?", timeout=5000)
    assert statuses(tab)[3] == "succeeded"
    tab.accept_button.click()
    qtbot.waitUntil(lambda: queue.state == "finished" and statuses(tab) == ["succeeded"] * 5, timeout=5000)
    qtbot.waitUntil(lambda: tab.state.text() == "finished", timeout=5000)
    # The record of who answered: the operator, through the panel.
    assert [p.resolved_by for r in queue.records for p in r.prompts][:1] == ["operator"]


def test_parameters_are_edited_both_ways_and_bad_values_are_refused(qtbot, panel):
    widget, tab, queue = panel
    params = queue.context.params
    side = tab.params.editors["side"]
    side.setCurrentText("right")  # panel -> core
    assert params.get("side") == "right"
    params.set("speed", 0.8)  # core -> panel (from any thread, via the bridge)
    qtbot.waitUntil(lambda: abs(tab.params.editors["speed"].value() - 0.8) < 1e-9, timeout=5000)
    params.set("side", "left")
    qtbot.waitUntil(lambda: side.currentText() == "left", timeout=5000)
    # The macro sets a parameter; the editor follows.
    tab.macros["use right hand"].click()
    qtbot.waitUntil(lambda: side.currentText() == "right", timeout=5000)
    assert params.get("side") == "right"


def test_shortcuts_answer_and_continue(qtbot, panel):
    from PySide6.QtCore import Qt

    widget, tab, queue = panel
    qtbot.keyClick(widget, Qt.Key.Key_F5)
    qtbot.waitUntil(lambda: tab.accept_button.isEnabled(), timeout=5000)
    qtbot.keyClick(widget, Qt.Key.Key_Backspace, Qt.KeyboardModifier.ControlModifier)  # reject
    qtbot.waitUntil(lambda: queue.state == "paused" and statuses(tab)[0] == "failed", timeout=5000)
    assert "rejected" in queue.message


def test_task_names_show_the_parameters_they_follow(qtbot):
    from drake_director.ui.task_panel import TaskPanel

    robot = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
    app = App(robot, handle=make_lcm("memq://"), pump=False, request_affordances=False)
    try:
        queue = app.load_task_sequence("valve")
        widget = TaskPanel(app)
        qtbot.addWidget(widget)
        tab = widget.queue_tabs["valve"]
        assert "plan footsteps to valve stance_left" in tab.task_names()
        assert "open left gripper" in tab.task_names()
        assert not any("{" in name for name in tab.task_names())
        queue.context.params.set("hand", "right")  # from the core (any thread): the tree follows
        qtbot.waitUntil(lambda: "plan footsteps to valve stance_right" in tab.task_names(), timeout=5000)
        assert "open right gripper" in tab.task_names() and "open left gripper" not in tab.task_names()
    finally:
        app.close()


def test_long_messages_wrap_and_keep_the_prompt_buttons_on_screen(qtbot, panel):
    widget, tab, queue = panel
    widget.resize(900, 600)
    tab.buttons["continue"].click()
    qtbot.waitUntil(lambda: tab.accept_button.isEnabled(), timeout=5000)
    # A prompt of up to four lines leaves Accept where it was (where the operator's pointer is).
    where = tab.accept_button.mapTo(widget, tab.accept_button.rect().topLeft())
    tab.prompt.setText("Click just outside the valve's rim on either side in the camera view: left and right of it, "
                       "above and below, or at opposite corners (the dashed square is where the fit looks). Then "
                       "press 'Clicks to tasks' and accept.")
    qtbot.wait(50)
    assert tab.accept_button.mapTo(widget, tab.accept_button.rect().topLeft()) == where
    long = "fit of valve failed: nothing in front of the wall looks like a valve; click on either side of it. " * 6
    for _ in range(3):
        tab.write(long, error=True)
    tab.state.setText(f"paused: {long}")
    tab.prompt.setText(long)
    qtbot.wait(50)
    # The window asks for no more than it had, and Accept and Reject stay inside it.
    assert widget.minimumSizeHint().width() <= 900 and widget.sizeHint().width() <= 900
    assert widget.width() == 900
    for button in (tab.accept_button, tab.reject_button):
        right = button.mapTo(widget, button.rect().bottomRight())
        assert button.isVisible() and 0 < right.x() < widget.width() and 0 < right.y() < widget.height()
    assert tab.log.horizontalScrollBar().maximum() == 0  # the log wraps; nothing to scroll sideways


def test_the_scene_browser_follows_the_model_and_edits_it(qtbot):
    import threading

    from pydrake.math import RigidTransform
    from PySide6.QtWidgets import QDoubleSpinBox, QLineEdit

    from drake_director.core.affordance_manager import AffordanceManager
    from drake_director.core.object_model import ObjectModel
    from drake_director.ui.scene_browser import SceneBrowser

    model = ObjectModel()
    affordances = AffordanceManager(model)
    valve = affordances.create("ring", "valve", RigidTransform([1.0, 0.0, 1.1]), radius=0.18)
    browser = SceneBrowser(model)
    qtbot.addWidget(browser)
    assert valve.id in browser.nodes and browser.nodes[valve.id].text(0) == "valve"
    # Added from another thread (a fit, the sync): it appears.
    worker = threading.Thread(target=lambda: affordances.create("box", "crate"))
    worker.start()
    worker.join()
    crate = affordances.get("crate")
    qtbot.waitUntil(lambda: crate.id in browser.nodes, timeout=5000)
    # Select the valve: its dimensions are editors; an edit sets the core.
    browser.select(valve)
    radius = browser.form.editors["radius"]
    assert isinstance(radius, QDoubleSpinBox) and radius.value() == pytest.approx(0.18)
    radius.setValue(0.2)
    radius.editingFinished.emit()
    assert valve.dim("radius") == pytest.approx(0.2)
    # The core moves it: the position editor follows; a bad typed value is refused and reverted.
    valve.properties.set("position", (1.5, 0.0, 1.0))
    position = browser.form.editors["position"]
    qtbot.waitUntil(lambda: position.text() == "1.5, 0, 1", timeout=5000)
    assert isinstance(position, QLineEdit)
    position.setText("1, two, 3")
    position.editingFinished.emit()
    assert "not a list of numbers" in browser.form.error.text()
    assert position.text() == "1.5, 0, 1" and valve.properties.get("position") == (1.5, 0.0, 1.0)
    # Renamed and removed anywhere: the tree follows.
    valve.properties.set("name", "wheel")
    qtbot.waitUntil(lambda: browser.nodes[valve.id].text(0) == "wheel", timeout=5000)
    model.remove(crate)
    qtbot.waitUntil(lambda: crate.id not in browser.nodes, timeout=5000)


def test_clicks_on_the_camera_view_become_the_rays_and_hints_a_fit_uses(qtbot):
    import numpy as np
    from pydrake.math import RigidTransform, RollPitchYaw
    from PySide6.QtCore import QPoint, Qt

    from drake_director.comms.lcmtypes import image_t
    from drake_director.perception.camera_model import CameraModel
    from drake_director.comms.sensor_messages import image_message
    from drake_director.config.sensor_settings import CameraSettings
    from drake_director.ui.camera_view import CameraView

    camera = CameraModel.from_settings(CameraSettings(), RigidTransform(RollPitchYaw(-1.8, 0.0, -1.57),
                                                                        [0.1, 0.0, 1.6]))
    pixels = np.zeros((480, 640, 3), dtype=np.uint8)
    pixels[:, :, 1] = np.arange(640, dtype=np.uint8)[None, :] // 3
    msg = image_message("head_camera", 1.0, camera, pixels, image_t.FORMAT_RGB8)
    view = CameraView()
    qtbot.addWidget(view)
    view.resize(640, 480)  # one widget pixel per image pixel
    view.show()
    view.show_frame(msg)
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=QPoint(200, 100))
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=QPoint(400, 300))
    assert [tuple(round(x) for x in c) for c in view.clicks] == [(200, 100), (400, 300)]
    u, v = view.clicks[0]
    origin, direction = view.ray(u, v)
    expected = camera.pixel_to_ray(u, v)
    np.testing.assert_allclose(origin, expected[0], atol=1e-12)
    np.testing.assert_allclose(direction, expected[1], atol=1e-12)
    hints = view.hints()
    assert hints["camera"] is msg and len(hints["clicks"]) == 2
    # The fitter's camera model is the clicked frame's: the same ray.
    model = CameraModel.from_message(hints["camera"])
    np.testing.assert_allclose(model.pixel_to_ray(*hints["clicks"][0])[1], direction, atol=1e-9)
    # A third click starts a new pair; a right click clears.
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=QPoint(10, 10))
    assert len(view.clicks) == 1
    qtbot.mouseClick(view, Qt.MouseButton.RightButton, pos=QPoint(10, 10))
    assert view.clicks == []
    with pytest.raises(ValueError, match="click on the camera image"):
        view.hints()
    # Twice as large a widget: the same image pixel from the doubled position.
    view.resize(1280, 960)
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=QPoint(401, 201))
    assert tuple(round(x) for x in view.clicks[0]) == (200, 100)


@pytest.mark.long  # half a minute: the docs' screenshots, a tool of their own (`-m long` runs it)
def test_the_screenshot_tool_writes_the_panels(tmp_path):
    import subprocess
    import sys

    result = subprocess.run([sys.executable, str(ROOT / "tools" / "screenshots.py"), "--out", str(tmp_path)],
                            capture_output=True, text=True, timeout=180,
                            env={**os.environ, "QT_QPA_PLATFORM": "offscreen"})
    assert result.returncode == 0, result.stderr[-2000:]
    for name in ("task_panel.png", "scene_browser.png", "camera_view.png"):
        data = (tmp_path / name).read_bytes()
        assert data.startswith(b"\x89PNG") and len(data) > 5_000


def _frame(camera, utime_s: float, shade: int = 0):
    import numpy as np

    from drake_director.comms.lcmtypes import image_t
    from drake_director.comms.sensor_messages import image_message

    pixels = np.full((480, 640, 3), shade, dtype=np.uint8)
    pixels[:, :, 1] = np.arange(640, dtype=np.uint8)[None, :] // 3
    return image_message("head_camera", utime_s, camera, pixels, image_t.FORMAT_RGB8)


def test_clicks_stay_across_new_frames_until_used_replaced_or_cleared(qtbot):
    from pydrake.math import RigidTransform, RollPitchYaw
    from PySide6.QtCore import QPoint, Qt

    from drake_director.perception.camera_model import CameraModel
    from drake_director.config.sensor_settings import CameraSettings
    from drake_director.ui.camera_view import CameraView

    def camera_at(x: float) -> CameraModel:
        return CameraModel.from_settings(CameraSettings(), RigidTransform(RollPitchYaw(-1.8, 0.0, -1.57),
                                                                          [x, 0.0, 1.6]))
    view = CameraView()
    qtbot.addWidget(view)
    view.resize(640, 480)
    view.show()
    first = _frame(camera_at(0.1), 1.0)
    view.show_frame(first)
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=QPoint(200, 240))
    # Frames keep coming at 2 Hz while the operator moves to the other side: the click stays.
    for k in range(4):
        view.show_frame(_frame(camera_at(0.1 + 0.0005 * k), 1.5 + 0.5 * k))  # the head sways under a millimetre
        qtbot.wait(20)
    assert view.frame.utime == 3_000_000 and not view.held
    # The square the pair will bracket follows the pointer (left and right: a square, not a sliver).
    qtbot.mouseMove(view, QPoint(420, 250))
    lo, hi = view.bracket()
    assert abs((hi[0] - lo[0]) - 220) < 1.5 and abs((hi[1] - lo[1]) - 220) < 1.5
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=QPoint(420, 250))
    hints = view.hints()
    assert hints["camera"] is first and [tuple(round(x) for x in c) for c in hints["clicks"]] == [(200, 240),
                                                                                               (420, 250)]
    # The head turns: the view holds the clicks' frame rather than move them onto another view.
    turned = _frame(camera_at(0.3), 3.5, shade=90)
    view.show_frame(turned)
    assert view.held and view.frame.utime == 3_000_000 and len(view.clicks) == 2
    # Handed to a fit, the clicks are used: the newest frame shows, the clicks greyed until replaced.
    used = view.take_hints()
    assert used["camera"] is first and view.used and not view.held and view.frame is turned
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=QPoint(100, 100))  # a new pair begins
    assert len(view.clicks) == 1 and not view.used and view.hints()["camera"] is turned
    qtbot.mouseClick(view, Qt.MouseButton.RightButton, pos=QPoint(10, 10))
    assert view.clicks == [] and view.bracket() is None
