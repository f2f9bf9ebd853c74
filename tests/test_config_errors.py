"""Bad configuration fails at load with one message naming the file and field."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from conftest import ROOT
from drake_director.robot.model_table import load_model_table
from drake_director.config.robot_config import load_robot_config
from drake_director.config.scenario import load_scenario
from drake_director.sim.builder import build_sim
from drake_director.config.typed_yaml import ConfigError

ROBOT = ROOT / "models" / "atlas" / "robot.yaml"
VALVE = ROOT / "diagrams" / "valve.scenario.yaml"


def edited(src: Path, dst: Path, edit) -> Path:
    data = yaml.safe_load(src.read_text()) if src.suffix == ".yaml" and "scenario" not in src.name else None
    if data is not None:
        edit(data)
        dst.write_text(yaml.safe_dump(data, sort_keys=False))
    else:
        dst.write_text(edit(src.read_text()))
    return dst


def robot_file(tmp_path, edit) -> Path:
    path = edited(ROBOT, tmp_path / "robot.yaml", edit)
    # keep the model reachable from the copy
    text = path.read_text().replace("model: atlas.urdf", f"model: {ROOT / 'models' / 'atlas' / 'atlas.urdf'}")
    path.write_text(text)
    return path


def test_robot_file_loads():
    robot = load_robot_config(ROBOT)
    assert len(robot.joint_names) == 34
    assert robot.hands["left"].grasp_frame == "l_grasp"
    assert robot.channels.state == "EST_ROBOT_STATE"


@pytest.mark.parametrize(
    "edit, field, problem",
    [
        (lambda d: d.pop("base_link"), "base_link", "is missing"),
        (lambda d: d.update(floating_base="yes"), "floating_base", "expected true or false"),
        (lambda d: d["hands"]["left"].update(palm="l_palm"), "hands.left.palm", "unknown field"),
        (lambda d: d["feet"]["left"].update(sole_points=[[0, 0, 0]]), "feet.left.sole_points",
         "at least 3 points"),
        (lambda d: d["pd_gains"].pop("neck"), "pd_gains.neck", "is missing"),
        (lambda d: d["pd_gains"]["neck"].update(kp="stiff"), "pd_gains.neck.kp", "expected a number"),
        (lambda d: d["hands"].update(middle=d["hands"]["left"]), "hands", "valid choices"),
        (lambda d: d.update(balance={"steps": {"shallow_drop": 0.2, "deep_drop": 0.15}}), "balance.steps.deep_drop",
         "must be more than shallow_drop 0.2 m"),
        (lambda d: d.update(balance={"steps": {"max_deep_drop_travel": 0.5}}), "balance.steps.max_deep_drop_travel",
         "more than max_drop_travel 0.45 m"),
        (lambda d: d.update(balance={"steps": {"max_climb_travel": 0.9}}), "balance.steps.max_climb_travel",
         "more than max_swing_travel 0.75 m"),
        (lambda d: d.update(balance={"steps": {"min_width": 0.5}}), "balance.steps.min_width",
         "outside [0, max_width 0.45 m)"),
        (lambda d: d.update(balance={"steps": {"min_step_duration": 0.0}}), "balance.steps.min_step_duration",
         "must be more than 0"),
    ],
)
def test_robot_file_errors_name_the_field(tmp_path, edit, field, problem):
    path = robot_file(tmp_path, edit)
    with pytest.raises(ConfigError) as info:
        load_robot_config(path)
    message = str(info.value)
    assert message.startswith(str(path))
    assert f"field '{field}'" in message
    assert problem in message


@pytest.mark.parametrize(
    "edit, field, problem",
    [
        (lambda d: d["joint_groups"]["neck"].append("neck_bz"), "joint_groups.neck", "no joint 'neck_bz'"),
        (lambda d: d["hands"]["left"].update(grasp_frame="l_grip"), "hands.left.grasp_frame",
         "no frame 'l_grip'"),
        (lambda d: d["joint_groups"]["left_arm"].remove("l_arm_lwy"), "joint_groups",
         "joints in no group: l_arm_lwy"),
        (lambda d: d["nominal_posture"]["joints"].update(l_knee=1.0), "nominal_posture.joints.l_knee",
         "not a joint"),
    ],
)
def test_robot_file_is_checked_against_the_model(tmp_path, edit, field, problem):
    path = robot_file(tmp_path, edit)
    scenario = load_scenario(VALVE)
    scenario.robot = str(path)
    with pytest.raises(ConfigError) as info:
        build_sim(scenario, None)
    message = str(info.value)
    assert message.startswith(str(path)), message
    assert f"field '{field}'" in message
    assert problem in message


def scenario_file(tmp_path, edit) -> Path:
    text = edit(VALVE.read_text())
    path = tmp_path / "bad.scenario.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    "edit, field, problem",
    [
        (lambda t: t.replace("base: floating", "base: hovering"), "base", "'floating', 'harnessed'"),
        (lambda t: t.replace("name: valve\n", ""), "name", "is missing"),
        (lambda t: t + "plant:\n  time_step: 0.5\n", "plant.time_step", "outside (0, 0.01]"),
        (lambda t: t + "plant:\n  timestep: 0.001\n", "plant.timestep", "unknown field"),
        (lambda t: t + "lcm:\n  robot_state_period: -1\n", "lcm.robot_state_period", "positive"),
        (lambda t: t.replace("add_weld:", "add_wled:", 1), "directives", "add_wled"),
        (lambda t: t.replace("\nname: valve\n", "\nname: valve\nrobot: nowhere/robot.yaml\n", 1), "robot", "no robot file"),
    ],
)
def test_scenario_errors_name_the_field(tmp_path, edit, field, problem):
    path = scenario_file(tmp_path, edit)
    with pytest.raises(ConfigError) as info:
        scenario = load_scenario(path)
        scenario.robot_path()
    message = str(info.value)
    assert message.startswith(str(path)), message
    assert f"field '{field}'" in message
    assert problem in message


def test_scenario_with_a_missing_world_model_fails_at_build(tmp_path):
    path = scenario_file(tmp_path, lambda t: t.replace("world/wall.sdf", "world/no_such_wall.sdf"))
    scenario = load_scenario(path)
    with pytest.raises(ConfigError, match=re.escape(str(path)) + r".*field 'directives'.*no_such_wall"):
        build_sim(scenario, None)


def test_unknown_scenario_name_lists_the_available_ones():
    with pytest.raises(ConfigError, match="no scenario named 'moon'; available: .*empty.*valve"):
        load_scenario("moon")


def test_yaml_syntax_errors_name_the_file(tmp_path):
    path = tmp_path / "broken.scenario.yaml"
    path.write_text("name: [unclosed\n")
    with pytest.raises(ConfigError, match=re.escape(str(path)) + ".*not valid YAML"):
        load_scenario(path)


def test_model_table_errors_name_the_field(tmp_path):
    table = ROOT / "models" / "atlas" / "atlas.model.yaml"
    path = tmp_path / "atlas.model.yaml"
    path.write_text(table.read_text().replace("parent: l_talus", "parent: l_ankle", 1))
    with pytest.raises(ConfigError, match=r"field 'joints.l_leg_akx.parent': 'l_ankle' is not a link"):
        load_model_table(path)
    path.write_text(table.read_text().replace("material: shell", "material: chrome", 1))
    with pytest.raises(ConfigError, match=r"material': 'chrome' is not one of"):
        load_model_table(path)
