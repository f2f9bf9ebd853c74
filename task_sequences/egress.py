"""Step out of the vehicle: tuck the arms, fit the running board, approve, step off and walk clear.

The paper's egress task (leaving the seat is out of scope here): the robot
stands on the vehicle's running board; the board's edge is fitted from the
robot's stance and the sweep (the paper's Algorithm 1); footsteps step off
over the edge, toes first, and walk clear of the vehicle; the operator
approves the fit and the plan before the robot moves.
"""

from typing import TYPE_CHECKING

from drake_director.core.task_sequence import TaskSequence
from drake_director.tasks.locomotion import crossing_sequence

if TYPE_CHECKING:
    from drake_director.app.headless_run import RunSupport


def make_sequence() -> TaskSequence:
    return crossing_sequence("egress", __doc__.splitlines()[0], what="running board", goal="off",
                             fitter="platform", refit_each_round=False, beyond=0.7)


def make_run_support() -> "RunSupport":
    """What a headless run of this sequence is scored by: the robot at the
    course's goal and nothing but its feet touching the course, from the
    sim's ground truth (drake_director/experiments/course_support.py)."""
    from drake_director.experiments.course_support import course_run_support

    return course_run_support("egress")
