"""Climb the stairs: tuck the arms, then fit the treads, approve, climb a few steps, refit, to the landing.

The paper's stairs task: the treads and the landing are fitted as support
surfaces; footsteps go onto them both feet to a tread (the sole centred on
a tread about as deep as it is), the body leaning forward while it climbs;
the arms are folded in, clear of the treads above and the handrail (the
hands clear of each other too: models/atlas/postures.yaml); each
plan is approved before the robot climbs it, and the stairs are fitted
again from each new viewpoint until both feet stand on the landing.
"""

from typing import TYPE_CHECKING

from drake_director.core.task_sequence import TaskSequence
from drake_director.tasks.locomotion import crossing_sequence

if TYPE_CHECKING:
    from drake_director.app.headless_run import RunSupport


def make_sequence() -> TaskSequence:
    return crossing_sequence("stairs", __doc__.splitlines()[0], what="treads", goal="highest", posture="arms_folded")


def make_run_support() -> "RunSupport":
    """What a headless run of this sequence is scored by: the robot at the
    course's goal and nothing but its feet touching the course, from the
    sim's ground truth (drake_director/experiments/course_support.py)."""
    from drake_director.experiments.course_support import course_run_support

    return course_run_support("stairs")
