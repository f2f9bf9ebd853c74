"""The valve task end to end, headless: sim with sensors, planner and core in
one process in lock step, a scripted operator answering the prompts. Each
run fits the valve, walks to it, refits, turns it in grasps (reach, grasp,
turn, let go, again), lets go and stands; the valve's turn is read from the
simulation."""

from __future__ import annotations

import re

import numpy as np
import pytest

from drake_director.app.cli import main
from drake_director.core.task_record import read_record
from drake_director.app.headless_run import HeadlessRun, RunSupport, RunSupportError, sequence_run_support
from drake_director.config.paths import TASK_SEQUENCES_DIR
from drake_director.comms.lcmtypes import planner_response_t
from drake_director.app.operator_script import OperatorRule, OperatorScript, load_operator_script
from drake_director.config.typed_yaml import ConfigError
from drake_director.config.scenario import load_scenario
from drake_director.experiments.valve_scenarios import randomize_valve
from drake_director.experiments.valve_support import VALVE_TURN

TURN_TOLERANCE_DEG = 5.0


def _run(seed: int, script: OperatorScript, out_dir, inject=None):
    scenario, trial = randomize_valve(seed)
    run = HeadlessRun(scenario, script, out_dir=out_dir)
    if inject is not None:
        inject(run)
    try:
        return run.run("valve", sim_limit=240.0), trial
    finally:
        run.close()


def _paused_messages(result) -> list[str]:
    return [e.message for e in result.events if e.kind == "state" and e.state == "paused"]


@pytest.mark.long
def test_left_hand_from_clicks_with_a_rejected_fit_nudged_then_accepted(tmp_path):
    script = OperatorScript(
        name="test operator", params={"hand": "left", "turn_angle": 90.0, "auto_fit": False},
        prompts=[OperatorRule(pattern="Click just outside the valve", clicks="valve"),
                 OperatorRule(pattern="Is the valve fit on the valve", answer="reject", times=1)],
        pauses=[OperatorRule(pattern="rejected: Is the valve fit", nudge={"affordance": "valve",
                                                                          "xyz": [0.0, 0.0, 0.004]}, resume=True)])
    result, trial = _run(11, script, tmp_path / "left")
    assert result.state == "finished", result.message
    assert abs(result.change(VALVE_TURN) - 90.0) <= TURN_TOLERANCE_DEG, result.measured
    # The rejection paused the queue; the operator nudged the fit and went on.
    assert any(m.startswith("rejected: Is the valve fit") for m in _paused_messages(result))
    assert result.actions["nudge"] == 1 and result.actions["resume"] == 1
    assert result.actions["click"] == 4  # two clicks for the fit from afar, two for the refit
    name, records = read_record(result.record)
    approvals = [r for r in records if r.path.endswith("approve fit valve")]
    assert [r.outcome for r in approvals] == ["failed", "succeeded"]
    # The log holds the run's traffic and its record: `report LOG` reads it.
    assert read_record(result.log)[1] == records
    assert main(["report", str(result.log), "--plot", str(tmp_path / "timing.png")]) == 0
    assert (tmp_path / "timing.png").stat().st_size > 1000


@pytest.mark.long
def test_right_hand_full_turn_resumes_after_a_planner_failure_from_where_it_got_to(tmp_path):
    """The planner fails the second grasp's reach: the queue pauses (a planner
    error is no reason to grasp for a shorter turn), and the resumed turn goes
    on from the first grasp's part, not from zero."""
    def fail_second_reach(run):
        planner, plan = run.system.planner, run.system.planner.plan
        reaches = []

        def plan_or_fail(msg):
            if msg.kind == "reach" and msg.turn_angle != 0.0:
                reaches.append(msg.request_id)
                if len(reaches) == 2:
                    response = planner_response_t()
                    response.request_id, response.kind = msg.request_id, msg.kind
                    response.error = "the planner is restarting (injected failure)"
                    return response
            return plan(msg)

        planner.plan = plan_or_fail

    script = OperatorScript(name="test operator", params={"hand": "right", "turn_angle": -360.0, "auto_fit": True},
                            pauses=[OperatorRule(pattern="could not plan", resume=True)])
    result, trial = _run(12, script, tmp_path / "right", inject=fail_second_reach)
    assert result.state == "finished", result.message
    assert abs(result.change(VALVE_TURN) + 360.0) <= TURN_TOLERANCE_DEG, result.measured
    failures = [e.message for e in result.events if e.kind == "task_ended" and e.message.startswith("failed")]
    assert len(failures) == 1 and "the planner is restarting (injected failure)" in failures[0]
    assert result.actions["resume"] == 1 and result.actions["click"] == 0 and result.actions["nudge"] == 0
    logs = [e.message for e in result.events if e.kind == "log"]
    going_on = [m for m in logs if "going on from" in m]
    assert len(going_on) == 1 and re.search(r"going on from -1[0-4]\d\.\d deg", going_on[0]), going_on
    grasps = [m for m in logs if re.search(r"grasp \d turned", m)]
    assert len(grasps) == 3, grasps  # 360 in three grasps of at most 120 degrees, the failed reach not among them
    _, records = read_record(result.record)
    turn = [r.outcome for r in records if r.path == "valve/turn/turn valve in grasps"]
    assert turn == ["failed", "succeeded"]  # resume ran the turn again, from its progress


def test_operator_files_are_read_and_checked(tmp_path):
    good = tmp_path / "good.yaml"
    good.write_text("name: me\nparams: {hand: right}\nprompts:\n  - {match: 'Click', clicks: valve}\n"
                    "pauses:\n  - {match: 'rejected', nudge: {affordance: valve, xyz: [0, 0, 0.01]}, resume: true}\n")
    script = load_operator_script(good)
    assert script.name == "me" and script.params == {"hand": "right"}
    assert script.rule_for_prompt("Click just outside").clicks == "valve"
    assert script.rule_for_pause("rejected: fit").nudge["xyz"] == [0, 0, 0.01]
    for text, problem in [("prompts: [{answer: accept}]", "'match'"),
                          ("prompts: [{match: '(', answer: accept}]", "not a regular expression"),
                          ("prompts: [{match: a, times: 0}]", "whole number"),
                          ("pauses: [{match: a, nudge: {xyz: [1, 2]}}]", "affordance"),
                          ("pauses: [{match: a, nudge: {affordance: v, xyz: [1, 2]}}]", "three numbers"),
                          ("prompt: []", "unknown key"),
                          ("prompts: [{match: a, click: valve}]", "unknown key(s) click")]:
        bad = tmp_path / "bad.yaml"
        bad.write_text(text)
        with pytest.raises(ConfigError, match=r"bad\.yaml.*" + re.escape(problem)):
            load_operator_script(bad)


def test_the_shipped_operator_files_load_and_set_real_parameters():
    from conftest import ROOT
    from drake_director.core.task_sequence import load_sequence
    files = sorted((ROOT / "task_sequences" / "operators").glob("*.yaml"))
    assert files
    for path in files:
        script = load_operator_script(path)
        # The sequence a file is for: the longest start of its name that is one (door_approve: door,
        # surprise_lever_approve: surprise_lever), else reach_and_grasp's.
        words = path.stem.split("_")
        starts = ["_".join(words[:k]) for k in range(len(words), 0, -1)]
        name = next((n for n in starts if (TASK_SEQUENCES_DIR / f"{n}.py").exists()), "reach_and_grasp")
        params = load_sequence(name).params
        for key, value in script.params.items():
            params.set(key, value)  # raises for a parameter the sequence lacks or a bad value
            assert params.get(key) == value
        clickable = set(sequence_run_support(name, [TASK_SEQUENCES_DIR]).click_targets)
        assert all(rule.clicks in {"", *clickable} for rule in script.prompts), path.name


def test_the_valve_sequence_brings_its_own_run_support_and_the_runner_checks_scripts_against_it():
    """The runner knows no task: the valve sequence module gives what its runs
    click on and are scored by; a sequence without support has none, and a
    script asking for a click it lacks is refused before the run, with the choices."""
    valve = sequence_run_support("valve", [TASK_SEQUENCES_DIR])
    assert list(valve.click_targets) == ["valve"] and valve.gauges == [VALVE_TURN] and not valve.placements
    plain = sequence_run_support("reach_and_grasp", [TASK_SEQUENCES_DIR])
    assert plain == RunSupport()
    script = OperatorScript(prompts=[OperatorRule(pattern="Click", clicks="door")])
    run = HeadlessRun("empty", script, log=False)
    try:
        with pytest.raises(RunSupportError, match=r"prompts\[0\] \('Click'\) clicks 'door'.*valid choices are none"):
            run.run("reach_and_grasp")
        with pytest.raises(RunSupportError, match=r"clicks 'door'.*valid choices are valve"):
            run.run("valve")
    finally:
        run.close()


@pytest.mark.long  # 25 s: the default suite is at its 15 minutes
def test_the_same_run_repeats_step_for_step():
    """Lock step: the planner answers between sim steps and the operator acts
    on the robot's clock, so two runs of one trial are the same run."""
    script = lambda: OperatorScript(params={"hand": "left", "auto_fit": True})  # noqa: E731
    runs = []
    for _ in range(2):
        run = HeadlessRun(load_scenario("valve", trial=21), script(), log=False)
        try:
            result = run.run("valve", sim_limit=10.5)  # into the walk to the valve (its execution from 10.1 s)
            runs.append((result.events, run.system.app.robot_link.state()))
        finally:
            run.close()
    (events_a, state_a), (events_b, state_b) = runs
    # Plan ids are unique per run (several operator instances share a robot); all else repeats.
    timeline = lambda events: [(e.kind, e.path, re.sub(r"plan \d+", "plan N", e.message), e.time)  # noqa: E731
                               for e in events]
    assert timeline(events_a) == timeline(events_b)
    assert any(e.kind == "task_started" and "wait for walk execution" in e.path for e in events_a)
    # The same robot motion; floating-point sums may differ in the last bits
    # (multithreaded linear algebra adds in varying order).
    assert state_a.utime == state_b.utime
    np.testing.assert_allclose(state_a.joint_position, state_b.joint_position, rtol=0.0, atol=1e-9)
    np.testing.assert_allclose(state_a.base_position, state_b.base_position, rtol=0.0, atol=1e-9)


def run_the_demo(tmp_path, turn_angle: float):
    """What `drake-director demo valve` starts (its scenario, its default
    sequence), run headless by the approvals-only operator file, turning
    ``turn_angle``."""
    from conftest import ROOT
    from drake_director.app.demo import default_sequences, demo_scenario

    scenario = demo_scenario("valve")
    (sequence,) = default_sequences("valve")
    script = load_operator_script(ROOT / "task_sequences" / "operators" / "valve_approve.yaml")
    script.params["turn_angle"] = turn_angle
    run = HeadlessRun(scenario, script, out_dir=tmp_path / "demo")
    try:
        result = run.run(sequence, sim_limit=240.0)
    finally:
        run.close()
    assert result.state == "finished", result.message
    assert abs(result.change(VALVE_TURN) - turn_angle) <= TURN_TOLERANCE_DEG, result.measured
    # Only approvals: every prompt accepted, nothing clicked, nudged or resumed.
    assert result.actions["click"] == result.actions["nudge"] == result.actions["resume"] == 0
    return [e.message for e in result.events if e.kind == "log" and re.search(r"grasp \d turned", e.message)]


@pytest.mark.long  # 150-220 s; the default suite turns the demo's first grasp (below)
def test_the_demo_turns_the_valve_from_its_own_start_with_an_operator_who_only_approves(tmp_path):
    grasps = run_the_demo(tmp_path, 360.0)  # the DRC's full turn
    assert len(grasps) == 3, grasps  # in three grasps: let go and grasped again twice


@pytest.mark.slow
def test_the_demo_turns_the_valve_a_quarter_in_one_grasp_with_an_operator_who_only_approves(tmp_path):
    grasps = run_the_demo(tmp_path, 90.0)
    assert len(grasps) == 1, grasps  # within one grasp: no regrasp
