"""Step out of the vehicle: tuck the arms, fit the running board, approve, step off and walk clear.

The paper's egress task (leaving the seat is out of scope here): the robot
stands on the vehicle's running board; the board's edge is fitted from the
robot's stance and the sweep (the paper's Algorithm 1); footsteps step off
over the edge, toes first, and walk clear of the vehicle; the operator
approves the fit and the plan before the robot moves.
"""

from drake_director.core.task_sequence import TaskSequence
from drake_director.tasks.locomotion import crossing_sequence


def make_sequence() -> TaskSequence:
    return crossing_sequence("egress", __doc__.splitlines()[0], what="running board", goal="off",
                             fitter="platform", refit_each_round=False, beyond=0.7)
