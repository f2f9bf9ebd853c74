"""Scenarios compose as data: every scenario includes the shared world base
(Atlas on the ground) and loads to exactly the world it did as a flat file;
a trial is a set of overrides of the loaded data; a bad include or
override is one error naming the file, the key and the valid choices."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest
from pydrake.multibody.tree import BodyIndex

from conftest import ROOT
from drake_director.config.scenario import Scenario, available_bases, available_scenarios, load_scenario
from drake_director.config.typed_yaml import ConfigError, dump_yaml, load_yaml_file
from drake_director.sim.builder import build_sim


def plain(scenario: Scenario) -> dict:
    """A scenario's fields as YAML data; ``trials`` and ``source`` are not the world."""
    def data(v):
        if dataclasses.is_dataclass(v):
            return dataclasses.asdict(v)
        return [data(x) for x in v] if isinstance(v, list) and v and dataclasses.is_dataclass(v[0]) else v
    return {f.name: data(getattr(scenario, f.name)) for f in dataclasses.fields(scenario)
            if f.name not in ("source", "trials")}


def on_defaults(defaults: dict, changed: dict) -> dict:
    out = dict(defaults)
    for key, value in changed.items():
        nested = isinstance(value, dict) and isinstance(defaults.get(key), dict) and not hasattr(value, "tag")
        out[key] = on_defaults(defaults[key], value) if nested else value
    return out


DEFAULTS = plain(Scenario(name="", robot="", directives=[]))


BASE_OF = {"panda_table": "panda_on_table", "terrain": "atlas_on_ground", "stairs": "atlas_on_ground",
           "egress": "atlas_on_ground", "surprise_lever": "atlas_on_ground", "surprise_plug": "atlas_on_ground"}
"""Scenarios made (or, the DRC courses, remade) after the composition, so with no snapshot from before it,
and their world base."""

BEFORE = {name: scenario
          for name, scenario in load_yaml_file(ROOT / "tests" / "data" / "scenarios_before_composition.yaml").items()
          if name not in BASE_OF}
"""Each scenario as its flat file loaded (only what differs from the defaults)."""


def test_every_scenario_includes_a_world_base_and_repeats_none_of_it():
    assert available_bases() == ["atlas_on_ground", "panda_on_table"]
    assert set(BEFORE) | set(BASE_OF) == {*available_scenarios(), "valve trial 1", "valve trial 3", "valve trial 4"}
    for name in available_scenarios():
        text = (ROOT / "diagrams" / f"{name}.scenario.yaml").read_text()
        assert f"include: {BASE_OF.get(name, 'atlas_on_ground')}" in text
        assert "ground.sdf" not in text and "robot.yaml" not in text, name


@pytest.mark.parametrize("name", sorted(BEFORE))
def test_a_composed_scenario_is_the_scenario_it_was(name):
    """The same fields, directives in the same order with the same tags."""
    if name.startswith("valve trial"):
        scenario = load_scenario("valve", trial=int(name.split()[-1]))
    else:
        scenario = load_scenario(name)
    expected = on_defaults(DEFAULTS, BEFORE[name])
    assert plain(scenario) == expected
    assert dump_yaml(scenario.directives) == dump_yaml(expected["directives"])


def bodies_and_poses(scenario: Scenario) -> dict[str, np.ndarray]:
    plant = build_sim(scenario, None, control="limp").plant
    context = plant.CreateDefaultContext()
    bodies = (plant.get_body(BodyIndex(b)) for b in range(plant.num_bodies()))
    return {f"{plant.GetModelInstanceName(b.model_instance())}::{b.name()}": b.EvalPoseInWorld(context).GetAsMatrix4()
            for b in bodies}


@pytest.mark.parametrize("name", ["valve", "block", "door", "valve trial 3"])
def test_a_composed_scenario_builds_the_same_bodies_at_the_same_poses(tmp_path, name):
    flat = tmp_path / "flat.scenario.yaml"  # the scenario as it was: one file, no include
    flat.write_text(dump_yaml(BEFORE[name]))
    composed = load_scenario("valve", trial=3) if name == "valve trial 3" else load_scenario(name)
    before, now = bodies_and_poses(load_scenario(flat)), bodies_and_poses(composed)
    assert list(now) == list(before)
    for body, X in before.items():
        np.testing.assert_allclose(now[body], X, rtol=0.0, atol=1e-12, err_msg=body)


def write(path, text: str):
    path.write_text(text)
    return path


def test_includes_merge_mappings_add_directives_and_let_the_including_file_win(tmp_path):
    write(tmp_path / "part.yaml", "base: harnessed\nsensors: {lidar: {seed: 7, dropout: 0.02}}\n"
          "directives:\n  - add_model: {name: block, file: package://drake_director_models/world/block.sdf}\n")
    path = write(tmp_path / "mine.scenario.yaml",
                 "include: [atlas_on_ground, part.yaml]\nname: mine\nsensors: {lidar: {seed: 8}}\n"
                 "directives:\n  - add_weld: {parent: world, child: block::block}\n")
    scenario = load_scenario(path)
    assert scenario.robot == "package://drake_director_models/atlas/robot.yaml" and scenario.base == "harnessed"
    assert (scenario.sensors.lidar.seed, scenario.sensors.lidar.dropout) == (8, 0.02)
    assert [next(iter(d.values())).get("name") or next(iter(d.values()))["child"] for d in scenario.directives] == \
        ["ground", "ground::ground", "block", "block::block"]


@pytest.mark.parametrize("text, field, problem", [
    ("include: atlas_on_grund\nname: x\n", "include",
     "no shared part named 'atlas_on_grund'; valid choices are atlas_on_ground"),
    ("include: nowhere.yaml\nname: x\n", "include", "no file .*nowhere.yaml"),
    ("include: {a: 1}\nname: x\n", "include", "expected a name or a list of names"),
    ("include: [atlas_on_ground, part.yaml]\nname: x\n", "colour", "unknown field; valid fields are include, name"),
    ("include: loop.yaml\nname: x\n", "include", "includes itself"),
])
def test_a_bad_include_names_the_file_the_key_and_the_choices(tmp_path, text, field, problem):
    write(tmp_path / "part.yaml", "colour: red\n")
    write(tmp_path / "loop.yaml", "include: loop.yaml\n")
    path = write(tmp_path / "bad.scenario.yaml", text)
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    assert f"field '{field}'" in str(info.value)
    assert re.search(problem, str(info.value)), str(info.value)
    assert str(info.value).startswith(str(tmp_path))


@pytest.mark.parametrize("key, value, field, problem", [
    ("directives[wal::wall].X_PC.translation", [1, 0, 0], "directives[wal::wall]",
     "no directive is named 'wal::wall'; valid choices are ground, ground::ground, wall, wall::wall, valve, "
     "valve::mount"),
    ("directives[wall::wall].X_PC.rotaton", 1, "directives[wall::wall].X_PC.rotaton",
     "valid choices are base_frame, translation, rotation"),
    ("directives[wall::wall].X_PC.rotation.rad", 1, "directives[wall::wall].X_PC.rotation.rad",
     "valid choices are deg"),
    ("sensors.lidr.seed", 1, "sensors.lidr", "valid choices are camera, lidar"),
    ("sensors.lidar.seed", "x", "sensors.lidar.seed", "expected a whole number, got 'x'"),
    ("name.first", "x", "name", "is not a mapping"),
    ("bad key!", 1, "bad key!", "not a key path"),
])
def test_a_bad_override_names_the_file_the_key_and_the_choices(key, value, field, problem):
    with pytest.raises(ConfigError) as info:
        load_scenario("valve", overrides={key: value})
    message = str(info.value)
    assert message.startswith(str(ROOT / "diagrams" / "valve.scenario.yaml")), message
    assert f"field '{field}'" in message and problem in message, message


def test_an_override_is_data_set_before_typing_and_leaves_the_file_alone():
    moved = load_scenario("valve", overrides={"directives[valve::mount].X_PC.translation": [0.0, 0.3, 0.8],
                                             "sensors.camera.rate": 4.0})
    weld = next(d["add_weld"] for d in moved.directives if d.get("add_weld", {}).get("child") == "valve::mount")
    assert weld["X_PC"]["translation"] == [0.0, 0.3, 0.8] and weld["X_PC"]["rotation"].tag == "!Rpy"
    assert moved.sensors.camera.rate == 4.0
    assert load_scenario("valve") == load_scenario("valve")  # nothing cached was changed
    assert plain(load_scenario("valve")) == on_defaults(DEFAULTS, BEFORE["valve"])


def test_a_scenario_may_set_its_own_robot_and_a_bad_one_names_the_scenario_file(tmp_path):
    path = write(tmp_path / "elsewhere.scenario.yaml", "include: atlas_on_ground\nname: x\nrobot: nowhere/robot.yaml\n")
    with pytest.raises(ConfigError, match=re.escape(str(path)) + r": field 'robot': no robot file at .*nowhere"):
        load_scenario(path).robot_path()


def test_a_trial_of_a_scenario_without_trials_is_one_clear_line(capsys):
    from drake_director.app.cli import main

    assert main(["sim", "--scenario", "empty", "--trial", "1", "--duration", "0.01", "--lcm-url", "memq://"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "empty.scenario.yaml: field 'trials'" in line
    assert "scenarios with trials: door, egress, stairs, surprise_lever, surprise_plug, terrain, valve" in line
