"""The Meshcat 3D view in a headless Chromium (Debian's package, driven by
Playwright): for the screenshots tool and the browser tests, which read the
three.js scene the page builds.

Chromium runs with a fresh profile and its background networking off, so it
talks only to the Meshcat server on 127.0.0.1.
"""

from __future__ import annotations

import contextlib
import shutil
import tempfile
from pathlib import Path
from typing import Iterator

import numpy as np

CHROMIUM_FLAGS = ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--disable-quic"]

# A node of the three.js scene by its Meshcat path: how many things it draws,
# whether it and every parent are visible, its least material opacity, its
# world matrix (three.js, Y up).
_NODE_JS = """(path) => {
  let o = viewer.scene;
  for (const name of path.split('/').filter(Boolean)) {
    o = o.children.find(c => c.name === name);
    if (!o) return null;
  }
  o.updateMatrixWorld(true);
  let drawables = 0, opacity = 1.0;
  o.traverse(c => {
    if (c.isMesh || c.isPoints || c.isLine) drawables++;
    if (c.material && c.material.opacity !== undefined) opacity = Math.min(opacity, c.material.opacity);
  });
  let visible = true;
  for (let p = o; p; p = p.parent) visible = visible && p.visible;
  return {drawables: drawables, visible: visible, opacity: opacity, world: Array.from(o.matrixWorld.elements)};
}"""


def chromium_path() -> str:
    for name in ("chromium", "chromium-browser"):
        found = shutil.which(name)
        if found:
            return found
    raise FileNotFoundError("no Chromium on PATH: `bash tools/setup.sh` installs Debian's chromium package")


@contextlib.contextmanager
def meshcat_page(url: str, *, width: int = 1280, height: int = 800, timeout_ms: int = 30_000) -> Iterator:
    """A Playwright page showing Meshcat at ``url``, once its viewer exists."""
    from playwright.sync_api import sync_playwright

    profile = Path(tempfile.mkdtemp(prefix="drake-director-chromium-"))
    try:
        with sync_playwright() as playwright:
            context = playwright.chromium.launch_persistent_context(
                str(profile), executable_path=chromium_path(), headless=True, args=CHROMIUM_FLAGS,
                viewport={"width": width, "height": height})
            try:
                page = context.new_page()
                page.goto(url, timeout=timeout_ms)
                page.wait_for_function("typeof viewer !== 'undefined' && viewer.scene !== undefined",
                                       timeout=timeout_ms)
                yield page
            finally:
                context.close()
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def scene_node(page, path: str) -> dict | None:
    """The node at a Meshcat path, or None: ``drawables``, ``visible``,
    ``opacity`` and ``position`` (Drake's world frame, Z up)."""
    node = page.evaluate(_NODE_JS, path)
    if node is None:
        return None
    world = np.array(node["world"]).reshape(4, 4).T  # three.js stores column-major
    x, y, z = world[:3, 3]
    node["position"] = np.array([x, -z, y])  # Meshcat shows Drake's Z-up world with Y up
    return node


def wait_for_node(page, path: str, timeout_ms: int = 20_000) -> dict:
    """Waits until the page has the node (it arrives over the websocket)."""
    page.wait_for_function(f"(() => {{ const f = {_NODE_JS}; const n = f({path!r}); return n && n.drawables > 0; }})()",
                           timeout=timeout_ms)
    return scene_node(page, path)


@contextlib.contextmanager
def viewer_process(url: str, timeout: float = 60.0, niceness: int = 0) -> Iterator:
    """A headless Chromium showing ``url`` in a process of its own (as an
    operator's browser is): Playwright's event loop stays off the caller's
    threads; ``niceness`` lowers its priority (its software WebGL renders
    continuously). Ends when the block does."""
    import subprocess
    import sys

    nice = ["nice", "-n", str(niceness)] if niceness else []
    for attempt in range(2):  # Chromium's first start on a loaded machine can time out
        log = tempfile.TemporaryFile(mode="w+")  # a file, not a pipe: a chatty browser never blocks on it
        proc = subprocess.Popen([*nice, sys.executable, "-m", "drake_director.ui.headless_browser", url],
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=log, text=True)
        line = proc.stdout.readline()
        if line.startswith("viewing"):
            break
        proc.wait(timeout=timeout)
        log.seek(0)
        error = log.read().strip().splitlines()
        if attempt == 1:
            raise RuntimeError(f"the headless viewer did not start: {error[-1] if error else 'no output'}")
    try:
        if niceness:
            _lower_sessions(proc.pid, niceness)
        yield proc
    finally:
        proc.stdin.close()
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def _lower_sessions(pid: int, niceness: int) -> None:
    """Chromium starts in a session of its own, and Linux schedules each
    session's group fairly against the others whatever its processes'
    nice values: lower the groups' priority too (/proc/PID/autogroup)."""
    import os

    import psutil

    sessions = {os.getsid(0)}  # not our own session's group
    for child in psutil.Process(pid).children(recursive=True):
        try:
            sid = os.getsid(child.pid)
            if sid in sessions:
                continue
            sessions.add(sid)
            with open(f"/proc/{child.pid}/autogroup", "w") as f:
                f.write(str(niceness))
        except (OSError, psutil.Error):
            continue  # no autogroups on this kernel, or the process is gone


def _main(argv: list[str]) -> int:
    import sys

    with meshcat_page(argv[0]) as page:
        print("viewing", argv[0], flush=True)
        sys.stdin.read()  # until the parent closes our stdin
        page.title()
    return 0


if __name__ == "__main__":
    import sys
    sys.exit(_main(sys.argv[1:]))


__all__ = ["CHROMIUM_FLAGS", "chromium_path", "meshcat_page", "scene_node", "viewer_process", "wait_for_node"]
