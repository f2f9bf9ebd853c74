"""Shared fixtures: reference data, the LCM sandbox, an isolated HOME."""

from __future__ import annotations

import os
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
