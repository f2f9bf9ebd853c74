"""The operator UI on a real X server: Xvfb, which set-up installs, with
Qt's xcb platform plugin (the suite itself runs offscreen). Both windows
map and are drawn (a screenshot of the root window, read from xwd), sit
side by side wholly on the screen, and the task panel takes a real click
(xdotool) on a prompt's Accept. The placement rule, ``side_by_side``, is
also checked alone over several screen sizes."""

from __future__ import annotations

import json
import os
import queue
import select
import shutil
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QMargins, QRect

from drake_director.ui.operator_ui import FRAME, side_by_side

HERE = Path(__file__).resolve().parent
SCREEN = (1920, 1080)
TITLE = "^drake-director"  # both windows' titles start so (xdotool's --name is a regex)


@pytest.mark.parametrize("size", [(1920, 1080), (1280, 800), (1366, 768), (2560, 1440), (3840, 2160)])
def test_the_two_windows_share_any_screen_side_by_side(size):
    available = QRect(100, 30, *size)  # a second monitor's offset, a top bar
    main, panel = side_by_side(available)
    # Frames (borders and title bar) included, both wholly inside, apart, main on the left.
    main_frame, panel_frame = main.marginsAdded(QMargins(*FRAME)), panel.marginsAdded(QMargins(*FRAME))
    assert available.contains(main_frame) and available.contains(panel_frame)
    assert not main_frame.intersects(panel_frame)
    assert main_frame.right() < panel_frame.left() and main.top() == panel.top()
    assert main.width() <= 1400 and main.height() <= 900 and panel.width() <= 1100 and panel.height() <= 650
    if size == (1920, 1080):
        assert main.width() == pytest.approx(1150, abs=20) and panel.width() == pytest.approx(760, abs=20)
    if size == (3840, 2160):  # room to spare: the preferred sizes
        assert (main.width(), main.height(), panel.width(), panel.height()) == (1400, 900, 1100, 650)


def test_windows_keep_their_minimum_sizes_and_the_task_panel_stays_on_a_small_screen():
    from PySide6.QtCore import QSize

    available = QRect(0, 0, 1280, 800)
    main, panel = side_by_side(available, QSize(810, 523), QSize(710, 288))
    assert main.width() >= 810 and panel.width() >= 710 and main.height() >= 523
    # Too narrow for both: the panel overlaps the main window's right side, wholly on the screen.
    assert available.contains(panel.marginsAdded(QMargins(*FRAME)))
    assert available.contains(main.marginsAdded(QMargins(*FRAME))) and main.left() < panel.left()
    # Where both minimums fit, they sit apart as before.
    main, panel = side_by_side(QRect(0, 0, 1920, 1080), QSize(810, 523), QSize(710, 288))
    assert main.marginsAdded(QMargins(*FRAME)).right() < panel.marginsAdded(QMargins(*FRAME)).left()


# -- the real display --------------------------------------------------------------------------
def tool(name: str) -> str:
    path = shutil.which(name)
    assert path is not None, f"{name} is missing: bash tools/setup.sh installs it"
    return path


@pytest.fixture(scope="module")
def display(tmp_path_factory):
    """A fresh Xvfb on a display number it picks itself (-displayfd)."""
    binary = shutil.which("Xvfb")
    if binary is None:
        pytest.skip("Xvfb is not installed (bash tools/setup.sh installs it, package xvfb)")
    log = tmp_path_factory.mktemp("xvfb") / "xvfb.log"
    read_fd, write_fd = os.pipe()
    with open(log, "wb") as out:
        server = subprocess.Popen([binary, "-displayfd", str(write_fd), "-screen", "0", f"{SCREEN[0]}x{SCREEN[1]}x24",
                                   "-nolisten", "tcp"], pass_fds=(write_fd,), stdout=out, stderr=out)
    os.close(write_fd)
    try:
        number = b""
        deadline = time.monotonic() + 20
        while not number.endswith(b"\n"):
            assert server.poll() is None, f"Xvfb exited: {log.read_text()}"
            assert time.monotonic() < deadline, f"Xvfb gave no display number: {log.read_text()}"
            if select.select([read_fd], [], [], 0.2)[0]:
                chunk = os.read(read_fd, 16)
                assert chunk, f"Xvfb closed its display pipe: {log.read_text()}"
                number += chunk
        yield f":{int(number)}"
    finally:
        os.close(read_fd)
        server.terminate()
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()


class Child:
    """tests/real_display_ui.py on the display; its JSON lines, in order."""

    def __init__(self, display: str, home: Path):
        self.display = display
        env = {k: v for k, v in os.environ.items() if k not in ("QT_QPA_PLATFORM", "WAYLAND_DISPLAY")}
        env.update(QT_QPA_PLATFORM="xcb", DISPLAY=display, HOME=str(home))
        for var in ("XDG_CONFIG_HOME", "XDG_CACHE_HOME", "XDG_DATA_HOME", "XDG_RUNTIME_DIR"):
            (home / var.lower()).mkdir(mode=0o700)
            env[var] = str(home / var.lower())
        self.stderr = home / "stderr.log"
        with open(self.stderr, "wb") as err:
            self.proc = subprocess.Popen([sys.executable, str(HERE / "real_display_ui.py"), "--timeout", "90"],
                                         stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err, env=env, text=True)
        self.lines: queue.Queue[dict | None] = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            if line.startswith("{"):
                self.lines.put(json.loads(line))
        self.lines.put(None)

    def expect(self, event: str, timeout: float) -> dict:
        deadline = time.monotonic() + timeout
        while True:
            try:
                message = self.lines.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                raise AssertionError(f"no '{event}' from the UI within {timeout:g} s; "
                                     f"its stderr:\n{self.tail()}") from None
            if message is None:
                raise AssertionError(f"the UI exited ({self.proc.poll()}) before '{event}'; its stderr:\n{self.tail()}")
            if message["event"] == event:
                return message

    def tail(self) -> str:
        return "\n".join(self.stderr.read_text(errors="replace").splitlines()[-30:])

    def close(self) -> None:
        self.proc.stdin.close()  # it quits when its stdin closes
        try:
            self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


@pytest.fixture(scope="module")
def ui(display, tmp_path_factory):
    for name in ("xdotool", "xwd"):
        tool(name)
    child = Child(display, tmp_path_factory.mktemp("home"))
    try:
        yield child, child.expect("shown", timeout=45)
    finally:
        child.close()


def run_x(display: str, *args: str) -> str:
    env = dict(os.environ, DISPLAY=display)
    return subprocess.run(args, env=env, check=True, capture_output=True, text=True, timeout=20).stdout


def mapped_windows(display: str) -> dict[int, tuple[str, QRect]]:
    """The X server's viewable windows titled drake-director: id -> (title, geometry)."""
    found = run_x(display, "xdotool", "search", "--onlyvisible", "--name", TITLE).split()
    windows = {}
    for wid in map(int, found):
        title = run_x(display, "xdotool", "getwindowname", str(wid)).strip()
        shell = run_x(display, "xdotool", "getwindowgeometry", "--shell", str(wid))
        geometry = dict(line.split("=") for line in shell.split())
        windows[wid] = (title, QRect(*(int(geometry[k]) for k in ("X", "Y", "WIDTH", "HEIGHT"))))
    return windows


def read_xwd(data: bytes) -> np.ndarray:
    """An xwd dump (ZPixmap, 24 or 32 bits a pixel) as an H x W x 3 RGB array."""
    (header_size, version, pixmap_format, _depth, width, height, _xoffset, byte_order, _unit, _bit_order, _pad,
     bits_per_pixel, bytes_per_line, _visual, red_mask, green_mask, blue_mask, _bits_per_rgb, _entries,
     ncolors) = struct.unpack(">20I", data[:80])  # xwd writes its header big-endian
    assert (version, pixmap_format) == (7, 2) and bits_per_pixel in (24, 32), \
        f"expected a ZPixmap xwd dump of 24 or 32 bits a pixel, not {(version, pixmap_format, bits_per_pixel)}"
    size = bits_per_pixel // 8
    raw = np.frombuffer(data, np.uint8, count=height * bytes_per_line, offset=header_size + 12 * ncolors)
    raw = raw.reshape(height, bytes_per_line)[:, :width * size].reshape(height, width, size).astype(np.uint32)
    order = range(size) if byte_order == 0 else range(size - 1, -1, -1)  # 0: least significant byte first
    pixels = sum(raw[..., i] << (8 * k) for k, i in enumerate(order))
    shift = [(mask & -mask).bit_length() - 1 for mask in (red_mask, green_mask, blue_mask)]
    channels = [(pixels & mask) >> s for mask, s in zip((red_mask, green_mask, blue_mask), shift)]
    return np.stack(channels, axis=-1).astype(np.uint8)


def drawn(image: np.ndarray, r: QRect) -> bool:
    """Whether the area holds a drawn window: many colours, none covering nearly all of it."""
    area = image[r.top():r.bottom() + 1, r.left():r.right() + 1].reshape(-1, 3)
    colours, counts = np.unique(area, axis=0, return_counts=True)
    return len(colours) >= 16 and counts.max() < 0.9 * len(area)


def test_both_windows_map_and_are_drawn(ui):
    child, shown = ui
    reported = {w["id"]: w for w in shown["windows"]}
    windows = mapped_windows(child.display)
    assert set(windows) == set(reported), (windows, reported)
    assert {title for title, _ in windows.values()} == {w["title"] for w in reported.values()}
    deadline = time.monotonic() + 15
    while True:
        image = read_xwd(subprocess.run(["xwd", "-root", "-silent"], env=dict(os.environ, DISPLAY=child.display),
                                        check=True, capture_output=True, timeout=20).stdout)
        assert image.shape == (SCREEN[1], SCREEN[0], 3)
        blank = [title for title, r in windows.values() if not drawn(image, r.intersected(QRect(0, 0, *SCREEN)))]
        if not blank:
            break
        assert time.monotonic() < deadline, f"not drawn after 15 s: {blank}"
        time.sleep(0.3)
    # The bare root window is not "drawn": the check tells a window from the background.
    assert not drawn(image, QRect(0, SCREEN[1] - 20, 4, 20))


def test_the_windows_sit_side_by_side_wholly_on_the_screen(ui):
    child, shown = ui
    assert shown["screen"] == [0, 0, *SCREEN]
    windows = {w["role"]: mapped_windows(child.display)[w["id"]][1] for w in shown["windows"]}
    main, panel = windows["main"], windows["task_panel"]
    screen = QRect(0, 0, *SCREEN)
    assert screen.contains(main), f"main window {main.getRect()} leaves the {SCREEN} screen"
    assert screen.contains(panel), f"task panel {panel.getRect()} leaves the {SCREEN} screen"
    assert not main.intersects(panel), f"main window {main.getRect()} overlaps the task panel {panel.getRect()}"
    assert main.right() < panel.left()


def test_the_task_panel_takes_a_real_click_on_accept(ui):
    child, shown = ui
    accept_x, accept_y = shown["accept"]
    panel = next(mapped_windows(child.display)[w["id"]][1] for w in shown["windows"] if w["role"] == "task_panel")
    assert panel.contains(accept_x, accept_y), (
        f"Accept at {(accept_x, accept_y)} is outside the panel {panel.getRect()}")
    assert QRect(0, 0, *SCREEN).contains(accept_x, accept_y), f"Accept at {(accept_x, accept_y)} is off the screen"
    run_x(child.display, "xdotool", "mousemove", "--sync", str(accept_x), str(accept_y), "click", "1")
    answered = child.expect("answered", timeout=15)
    assert (answered["answer"], answered["by"]) == ("accept", "operator")
