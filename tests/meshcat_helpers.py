"""Reading back what Meshcat would send the browser."""

from __future__ import annotations

import numpy as np
from pydrake.geometry import Meshcat

from drake_director.ui.operator_scene import packed_transform_matrix


def sent_transform(meshcat: Meshcat, path: str) -> np.ndarray:
    """The 4x4 of Meshcat's packed set_transform message for ``path``."""
    return packed_transform_matrix(meshcat._GetPackedTransform(path))
