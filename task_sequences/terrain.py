"""Cross the terrain: tuck the arms, then fit the blocks, approve, walk a few steps, refit, to the far side.

The paper's terrain task (its Fig. 6): guided perception fits each cinder
block's top as a support surface from a LIDAR sweep; the operator approves
the fits or nudges one by about a centimetre; footsteps are planned onto
the tops, 8 to 10 at a time, the sole tilted to each top; the operator
approves each plan and the robot walks it; from the new viewpoint the
blocks are fitted again, until a plan puts both feet on the ground
beyond the field.
"""

from drake_director.core.task_sequence import TaskSequence
from drake_director.tasks.locomotion import crossing_sequence


def make_sequence() -> TaskSequence:
    return crossing_sequence("terrain", __doc__.splitlines()[0], what="blocks", goal="past")
