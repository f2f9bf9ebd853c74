"""The surprise plug sequence end to end, headless (sim, planner and core
in lock step, a scripted operator clicking once on the plug's grip and once
on the empty socket's rim per fit and approving the rest): fit both, walk
halfway, refit, grasp, pull the plug out, refit the socket, bring the plug
onto its axis, push it in, let go, stand; the plug's place is read from the
simulation. And the sequence's structure: one toggle picks the hand of
every one-handed step, the walk goes halfway between the plug's and the
socket's stances, facing between them, and a failed insertion names the step continuing goes
back to."""

from __future__ import annotations

import pytest

from conftest import ROOT
from drake_director.app.headless_run import HeadlessRun
from drake_director.app.operator_script import load_operator_script
from drake_director.config.scenario import load_scenario
from drake_director.core.task_sequence import load_sequence
from drake_director.core.tasks import Param
from drake_director.experiments.manipulation_truth import ManipulationWatch
from drake_director.experiments.plug_support import PLUG_SEATED, TARGET, plug_goals, plug_run_support
from drake_director.experiments.surprise_scenarios import SOCKETS, plug_truth
from sequence_helpers import handed_steps, read_with


@pytest.mark.long
def test_the_approving_operator_moves_the_plug_into_the_empty_socket_and_the_robot_stands(tmp_path):
    script = load_operator_script(ROOT / "task_sequences" / "operators" / "surprise_plug_approve.yaml")
    watch = ManipulationWatch("surprise_plug", plug_goals())
    run = HeadlessRun(load_scenario("surprise_plug", trial=1), script, support=watch.support(plug_run_support()),
                      out_dir=tmp_path / "plug")
    try:
        result = run.run("surprise_plug", sim_limit=240.0)
        outcome = watch.outcome(run, result.change)
        plant, context = run.system.sim.plant, run.plant_context()
        first, second = (plug_truth(plant, context, socket) for socket in SOCKETS)
    finally:
        run.close()
    assert result.state == "finished", result.message
    assert first.offset > 0.1 and second.socket == TARGET  # away from the first socket's axis, in the second
    assert second.seated(), second  # to the bottom, on the axis and square, let go
    assert result.change(PLUG_SEATED) == 1.0
    # Seated, standing, nothing but the hands and feet touching the wall, the sockets or the plug.
    assert outcome.success, outcome.reasons
    assert result.actions["click"] == 4  # one click on the plug or the socket for each fit


def test_the_hand_parameter_picks_the_hand_of_every_one_handed_step():
    sequence = load_sequence("surprise_plug")
    handed = handed_steps(sequence)
    assert len(handed) >= 8 and all(task.side == Param("hand") for task in handed)
    for hand in ("left", "right"):
        assert {read_with(sequence, hand, task, "side") for task in handed} == {hand}


def test_the_plug_is_never_carried_on_a_walk_and_a_failed_insertion_goes_back_to_the_socket():
    sequence = load_sequence("surprise_plug")
    names = [task.name for _, task in sequence.tasks.leaves()]
    walks = [k for k, (_, task) in enumerate(sequence.tasks.leaves()) if type(task).__name__ == "PlanFootsteps"]
    grasp = names.index("close {hand} gripper")
    assert walks and all(k < grasp for k in walks)  # every walk comes before the hand closes on the plug
    (walk,) = [task for _, task in sequence.tasks.leaves() if type(task).__name__ == "PlanFootsteps"]
    assert walk.affordance == "plug" and walk.midway == "socket" and walk.face_between
    (check,) = [task for _, task in sequence.tasks.leaves() if type(task).__name__ == "CheckCarried"]
    assert check.retry_from in names and names.index(check.retry_from) < names.index(check.name)
