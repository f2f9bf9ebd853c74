"""Scenarios: what is in the world, which robot, and how the sim runs.

A scenario is a YAML file in diagrams/ (``block.scenario.yaml``). Its
``directives`` are Drake model directives, so a Drake user can write them as
in any Drake project; everything else is checked here, by field name.

Scenarios compose as data, before anything is typed:

- ``include: atlas_on_ground`` (a name or a list of names of
  ``diagrams/NAME.base.yaml``, or paths to YAML files relative to the
  including one) merges shared parts in: the including file's values win,
  mappings merge key by key, and ``directives`` add up, the included ones
  first (the ground is there before what stands on it).
- A variant is a set of overrides, ``{"sensors.lidar.seed": 3,
  "directives[wall::wall].X_PC.translation": [2, 0, 0]}``, applied to the
  loaded data (``load_scenario(..., overrides=...)``; ``[name]`` picks the
  directive that adds model ``name`` or welds frame ``name``).
- A scenario's randomized trials come from the factory its ``trials:``
  names (``module:function``, seed -> overrides): ``load_scenario(name,
  trial=3)``, ``drake-director sim --trial 3``. The factory is the
  scenario's own; nothing here knows what it moves.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from pydrake.common.yaml import yaml_load_typed
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import ModelDirective, ModelDirectives, PackageMap

from drake_director.config.paths import DIAGRAMS_DIR, MODELS_DIR, MODELS_PACKAGE
from drake_director.config.mechanism_settings import MechanismSettings
from drake_director.config.sensor_settings import SensorSettings
from drake_director.config.typed_yaml import (ConfigError, TaggedMapping, apply_overrides, dump_yaml, field_problem,
                                              from_data, load_yaml_file)

BaseMode = Literal["floating", "harnessed"]


@dataclass
class PlantSettings:
    time_step: float = 0.001
    discrete_contact_approximation: Literal["sap", "similar", "lagged"] = "sap"

    def validate(self) -> None:
        if not 0.0 < self.time_step <= 0.01:
            raise field_problem("time_step", f"{self.time_step} s is outside (0, 0.01]")


@dataclass
class RobotPlacement:
    """Where the robot starts: its nominal stance moved by this (e.g. up
    onto a platform, turned toward a door)."""

    translation: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    yaw_deg: float = 0.0

    def validate(self) -> None:
        if len(self.translation) != 3:
            raise field_problem("translation", f"expected [x, y, z], got {self.translation}")

    def transform(self) -> RigidTransform:
        return RigidTransform(RotationMatrix.MakeZRotation(math.radians(self.yaw_deg)), list(self.translation))


@dataclass
class Harness:
    """Holds the base like the lab gantry: welded at the nominal pose."""

    clearance: float = 0.02
    """Height [m] the harness lifts the base above its standing pose."""


@dataclass
class LcmSettings:
    robot_state_period: float = 0.004
    """Period [s of sim time] of robot state messages (250 Hz)."""
    viewer_period: float = 1.0 / 30.0
    """Period of Drake's viewer messages (for meldis)."""
    sim_status_period: float = 0.1
    command_poll_period: float = 0.005
    """How often [s of sim time] received commands and plans are taken in."""
    max_plan_age: float = 120.0
    """The oldest robot state [s of sim time] a plan may be planned from when it arrives (review included)."""

    def validate(self) -> None:
        for name in ("robot_state_period", "viewer_period", "sim_status_period", "command_poll_period",
                     "max_plan_age"):
            if getattr(self, name) <= 0.0:
                raise field_problem(name, "must be a positive period in seconds")


@dataclass
class Scenario:
    name: str
    robot: str
    """Robot file: a package:// URL or a path relative to the scenario file
    (not to an included part: parts name their files by package:// URL)."""
    directives: list[Any]
    """Drake model directives: the world (ground, objects) and its poses."""
    base: BaseMode = "floating"
    harness: Harness = field(default_factory=Harness)
    robot_pose: RobotPlacement = field(default_factory=RobotPlacement)
    plant: PlantSettings = field(default_factory=PlantSettings)
    lcm: LcmSettings = field(default_factory=LcmSettings)
    sensors: SensorSettings = field(default_factory=SensorSettings)
    """The head camera and LIDAR (published when the sim runs with LCM)."""
    mechanisms: MechanismSettings = field(default_factory=MechanismSettings)
    """What the world's joints and springs alone do not make: a door's latch, a plug's cable
    (sim/mechanisms.py)."""
    description: str = ""
    trials: str = ""
    """The factory of this scenario's randomized trials, ``module:function``:
    called with a seed, it returns the overrides that make that trial."""
    source: str = ""

    def model_directives(self) -> ModelDirectives:
        """The directives as Drake's typed ModelDirectives."""
        try:
            return yaml_load_typed(
                schema=ModelDirectives, data=dump_yaml({"directives": self.directives})
            )
        except (RuntimeError, ValueError, TypeError, AssertionError) as e:  # pydrake asserts on some shapes
            raise ConfigError(self.source, "directives", str(e) or repr(e)) from e

    def robot_path(self) -> str:
        if self.robot.startswith("package://"):
            try:
                return make_package_map().ResolveUrl(self.robot)
            except RuntimeError as e:
                raise ConfigError(self.source, "robot", str(e)) from e
        path = (Path(self.source).parent / self.robot).resolve()
        if not path.exists():
            raise ConfigError(self.source, "robot", f"no robot file at {path}")
        return str(path)


def make_package_map() -> PackageMap:
    """Drake's package map with this project's models package added."""
    package_map = PackageMap()
    package_map.Add(MODELS_PACKAGE, str(MODELS_DIR))
    return package_map


def scenario_path(name_or_path: str) -> Path:
    """A scenario given by name (``block``) or by path to its file."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml"):
        return path
    candidate = DIAGRAMS_DIR / f"{name_or_path}.scenario.yaml"
    if not candidate.exists():
        raise ConfigError(
            candidate,
            "",
            f"no scenario named '{name_or_path}'; available: {', '.join(available_scenarios())}",
        )
    return candidate


def available_scenarios() -> list[str]:
    return sorted(p.name.removesuffix(".scenario.yaml") for p in DIAGRAMS_DIR.glob("*.scenario.yaml"))


def available_bases() -> list[str]:
    """The shared parts scenarios include by name (``diagrams/NAME.base.yaml``)."""
    return sorted(p.name.removesuffix(".base.yaml") for p in DIAGRAMS_DIR.glob("*.base.yaml"))


TrialFactory = Callable[[int], Mapping[str, Any]]
"""Seed -> the overrides that make that trial of a scenario (see apply_overrides)."""


def load_scenario(name_or_path: str | Path, *, base: BaseMode | None = None, trial: int | None = None,
                  overrides: Mapping[str, Any] | None = None) -> Scenario:
    """Loads and checks a scenario: its includes merged in, then trial
    ``trial``'s overrides (from its ``trials:`` factory), then
    ``overrides``, all applied to the data before it is typed. ``base``
    overrides the file's base mode."""
    path = scenario_path(str(name_or_path))
    data = scenario_data(path)
    if trial is not None:
        made = trial_factory(data, path)(trial)
        if not isinstance(made, Mapping):
            raise ConfigError(path, "trials", f"{data['trials']} returned {type(made).__name__}, not a mapping of "
                              f"overrides")
        data = apply_overrides(data, made, Scenario, source=path, origin=f"trial {trial} ({data['trials']})",
                               select=select_directive)
    if overrides:
        data = apply_overrides(data, overrides, Scenario, source=path, select=select_directive)
    if base is not None:
        data = {**data, "base": base}
    scenario = from_data({**data, "source": str(path.resolve())}, Scenario, source=path)
    scenario.model_directives()  # fail at load, not at build, on bad directives
    return scenario


def scenario_data(path: str | Path) -> dict:
    """A scenario file's data with its includes merged in, not yet typed."""
    return _with_includes(Path(path), ())


def _with_includes(path: Path, chain: tuple[Path, ...]) -> dict:
    data = load_yaml_file(path)
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(path, "", f"expected a mapping of scenario fields, got {type(data).__name__}")
    if chain:  # an included part: only scenario fields (it is checked whole once merged)
        fields = [f for f in Scenario.__dataclass_fields__ if f != "source"]
        for key in data:
            if key not in fields and key != "include":
                raise ConfigError(path, str(key), f"unknown field; valid fields are include, {', '.join(fields)}")
    names = data.pop("include", None)
    if names is None:
        return data
    if isinstance(names, str):
        names = [names]
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise ConfigError(path, "include", f"expected a name or a list of names of shared parts "
                          f"({', '.join(available_bases())}) or of YAML files, got {names!r}")
    merged: dict = {}
    for name in names:
        part = _include_path(path, name)
        if part.resolve() in [p.resolve() for p in (*chain, path)]:
            raise ConfigError(path, "include", f"'{name}' includes itself (through "
                              f"{' -> '.join(p.name for p in (*chain, path, part))})")
        merged = _merge(merged, _with_includes(part, (*chain, path)))
    return _merge(merged, data)


def _include_path(including: Path, name: str) -> Path:
    if Path(name).suffix in (".yaml", ".yml"):
        path = Path(name) if Path(name).is_absolute() else including.parent / name
        if not path.exists():
            raise ConfigError(including, "include", f"no file {path} (a path is relative to the including file; "
                              f"shared parts by name: {', '.join(available_bases())})")
        return path
    path = DIAGRAMS_DIR / f"{name}.base.yaml"
    if not path.exists():
        raise ConfigError(including, "include", f"no shared part named '{name}'; valid choices are "
                          f"{', '.join(available_bases())} (diagrams/NAME.base.yaml), or a path to a YAML file")
    return path


_ADDED_UP = ("directives",)
"""Lists that an including file adds to (the others it replaces)."""


def _merge(under: dict, over: dict, top: bool = True) -> dict:
    """``over`` on ``under``: mappings key by key, tagged ones (``!Rpy``) whole."""
    out = dict(under)
    for key, value in over.items():
        below = out.get(key)
        if top and key in _ADDED_UP and isinstance(below, list) and isinstance(value, list):
            out[key] = [*below, *value]
        elif (isinstance(below, dict) and isinstance(value, dict)
              and not isinstance(below, TaggedMapping) and not isinstance(value, TaggedMapping)):
            out[key] = _merge(below, value, top=False)
        else:
            out[key] = value
    return out


def directive_name(directive: Any) -> str:
    """What an override's ``directives[name]`` calls a directive: the model an
    add_model adds, the frame an add_weld welds (its child), else its name."""
    if not isinstance(directive, dict) or len(directive) != 1:
        return ""
    (body,) = directive.values()
    if not isinstance(body, dict):
        return ""
    return str(body.get("name") or body.get("child") or body.get("file") or "")


def select_directive(at: str, items: list, name: str, source: str) -> tuple[dict, Any]:
    """The body of the directive named ``name`` and its Drake type (typed_yaml.Selector)."""
    found = [d for d in items if directive_name(d) == name]
    if len(found) != 1:
        names = [directive_name(d) for d in items]
        problem = "more than one directive is" if found else "no directive is"
        raise ConfigError(source, f"{at}[{name}]", f"{problem} named '{name}'; valid choices are "
                          f"{', '.join(n for n in names if n) or 'none'}")
    ((kind, body),) = found[0].items()
    drake_type = next((f.type for f in ModelDirective.__fields__ if f.name == kind), Any)
    return body, drake_type


def trial_factory(data: Mapping[str, Any], source: str | Path) -> TrialFactory:
    """The function a scenario's ``trials:`` names."""
    ref = data.get("trials")
    if not ref:
        with_trials = [n for n in available_scenarios() if _names_trials(n)]
        raise ConfigError(source, "trials", f"this scenario has no randomized trials (it names no 'trials:' "
                          f"factory); scenarios with trials: {', '.join(with_trials) or 'none'}")
    module_name, _, function = str(ref).partition(":")
    if not module_name or not function:
        raise ConfigError(source, "trials", f"expected 'module:function', got {ref!r}")
    try:
        module = importlib.import_module(module_name)
    except ImportError as e:
        raise ConfigError(source, "trials", f"cannot import {module_name} ({e})") from e
    factory = getattr(module, function, None)
    if not callable(factory):
        raise ConfigError(source, "trials", f"{module_name} has no function '{function}'")
    return factory


def _names_trials(name: str) -> bool:
    try:
        return bool(scenario_data(scenario_path(name)).get("trials"))
    except ConfigError:
        return False
