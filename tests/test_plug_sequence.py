"""The surprise plug sequence's structure (its end-to-end run does not yet
seat the plug: see the README): one toggle picks the hand of every
one-handed step, the walk goes halfway between the plug's and the socket's
stances, and a failed insertion names the step continuing goes back to."""

from __future__ import annotations

from drake_director.core.task_sequence import load_sequence
from drake_director.core.tasks import Param
from sequence_helpers import handed_steps, read_with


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
    assert walk.affordance == "plug" and walk.midway == "socket"
    (check,) = [task for _, task in sequence.tasks.leaves() if type(task).__name__ == "CheckCarried"]
    assert check.retry_from in names and names.index(check.retry_from) < names.index(check.name)
