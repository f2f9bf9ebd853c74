"""The door sequence end to end, headless (sim, planner and core in lock
step, a scripted operator clicking on the door once per fit and approving
the rest): fit, walk, refit, press the handle past the latch, swing the door
ajar with it held, let the handle up, let go, stand. The door's and the
handle's angles are read from the simulation."""

from __future__ import annotations

import pytest

from conftest import ROOT
from drake_director.app.headless_run import HeadlessRun
from drake_director.app.operator_script import load_operator_script
from drake_director.config.scenario import load_scenario
from drake_director.core.task_sequence import load_sequence
from drake_director.experiments.door_support import DOOR_OPENED, HANDLE_PRESSED


@pytest.mark.long
def test_the_door_is_unlatched_and_swung_ajar_by_the_approving_operator(tmp_path):
    script = load_operator_script(ROOT / "task_sequences" / "operators" / "door_approve.yaml")
    run = HeadlessRun(load_scenario("door", trial=1), script, out_dir=tmp_path / "door")
    try:
        result = run.run("door", sim_limit=200.0)
    finally:
        run.close()
    assert result.state == "finished", result.message
    assert result.change(DOOR_OPENED) > 12.0, result.measured  # ajar: past the latch's throw, and staying so
    pressed = max(gauges["handle pressed"] for _, _, gauges in result.trace)
    assert pressed > 45.0  # the handle went past the unlatch angle
    assert result.change(HANDLE_PRESSED) < 5.0  # and is back up
    assert result.actions["click"] == 2  # one click on the door for each fit


def test_one_hand_parameter_picks_the_hand_of_every_one_handed_step_and_the_stance():
    from drake_director.core.tasks import Param, Template
    from drake_director.tasks import PlanFootsteps

    sequence = load_sequence("door")
    leaves = [task for _, task in sequence.tasks.leaves()]
    leaves += [task.planner for task in leaves if getattr(task, "planner", None) is not None]  # approved plans
    handed = [task for task in leaves if hasattr(task, "side")]
    assert len(handed) >= 8 and all(task.side == Param("hand") for task in handed)
    (walk,) = [task for task in leaves if isinstance(task, PlanFootsteps)]
    assert walk.frame == Template("stance_{hand}")
    assert sequence.params.property("hand").choices == ("left", "right")
