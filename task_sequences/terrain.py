"""Cross the terrain: tuck the arms, then fit the blocks, approve, walk a few steps, refit, to the far side.

The paper's terrain task (its Fig. 6): guided perception fits each cinder
block's top as a support surface from a LIDAR sweep; the operator approves
the fits or nudges one by about a centimetre; footsteps are planned onto
the tops, 8 to 10 at a time, the sole tilted to each top; the operator
approves each plan and the robot walks it; from the new viewpoint the
blocks are fitted again, until a plan puts both feet on the ground
beyond the field.
"""

from typing import TYPE_CHECKING

from drake_director.core.task_sequence import TaskSequence
from drake_director.tasks.locomotion import crossing_sequence

if TYPE_CHECKING:
    from drake_director.app.headless_run import RunSupport


def make_sequence() -> TaskSequence:
    # Abutting blocks tilted alike segment as one top: the fit cuts it into the field's 0.4 m cells.
    return crossing_sequence("terrain", __doc__.splitlines()[0], what="blocks", goal="past", cell=0.4)


def make_run_support() -> "RunSupport":
    """What a headless run of this sequence is scored by: the robot at the
    course's goal and nothing but its feet touching the course, from the
    sim's ground truth (drake_director/experiments/course_support.py)."""
    from drake_director.experiments.course_support import course_run_support

    return course_run_support("terrain")
