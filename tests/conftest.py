"""Shared fixtures: reference data, the IK solver and standing posture, the
LCM sandbox, an isolated HOME, and no controller process left behind."""

from __future__ import annotations

import gc
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT.parent / "shared" / "reference" / "drake_models"
SANDBOX_MARKER = "DRAKE_DIRECTOR_LCM_SANDBOX"


@pytest.fixture(scope="session")
def reference_models() -> Path:
    """Drake's public Atlas model, read-only beside the checkout."""
    if not (REFERENCE / "atlas" / "atlas_convex_hull.urdf").exists():
        pytest.skip(f"reference models not present at {REFERENCE}")
    return REFERENCE


@pytest.fixture(scope="module")
def ik():
    """Our Atlas's IK solver (per test module: each module gets a fresh one)."""
    from drake_director.planning.ik import IkSolver
    from drake_director.config.robot_config import load_robot_config

    return IkSolver(load_robot_config(ROOT / "models" / "atlas" / "robot.yaml"))


@pytest.fixture(scope="module")
def q0():
    """Atlas's nominal standing positions (the model's full q)."""
    from drake_director.config.scenario import load_scenario
    from drake_director.sim.builder import build_sim

    sim = build_sim(load_scenario("empty"), None, control="limp")
    return sim.plant.GetDefaultPositions(sim.robot_instance)


@pytest.fixture
def lcm_sandbox() -> str:
    """The sandbox's LCM URL; multi-process LCM tests must run inside it."""
    if os.environ.get(SANDBOX_MARKER) != "1":
        pytest.fail(
            "this test sends LCM multicast between processes: run the suite inside the "
            "sandbox, e.g. python3 tools/lcm_sandbox.py .venv/bin/python -m pytest"
        )
    return os.environ["LCM_DEFAULT_URL"]


@pytest.fixture(autouse=True)
def isolated_home(tmp_path_factory, monkeypatch):
    """Keeps tests away from the user's HOME and XDG directories."""
    home = tmp_path_factory.mktemp("home")
    monkeypatch.setenv("HOME", str(home))
    for var in ("XDG_CONFIG_HOME", "XDG_CACHE_HOME", "XDG_DATA_HOME", "XDG_RUNTIME_DIR"):
        path = home / var.lower()
        path.mkdir(mode=0o700)
        monkeypatch.setenv(var, str(path))
    return home


@pytest.fixture(autouse=True)
def controller_processes_end_with_their_test():
    """A sim is never garbage: Drake's C++ side holds its Python systems'
    event callbacks, which the collector cannot see. So each balance
    controller's process a test started (150 MB each) is closed when the
    test ends."""
    yield
    module = sys.modules.get("drake_director.control.controller_process")
    if module is not None:
        for obj in gc.get_objects():
            if isinstance(obj, module.ControllerProcess):
                obj.close()


LONG_TIMEOUT = 1500
"""s: a `long` run (a whole door, a course) may take many minutes on a loaded machine; the suite's 300 s
timeout (pyproject.toml) is for the default runs."""


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.get_closest_marker("long") is not None and item.get_closest_marker("timeout") is None:
            item.add_marker(pytest.mark.timeout(LONG_TIMEOUT))
