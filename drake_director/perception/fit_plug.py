"""A socket on a wall, and the plug in one, each from one click.

The click's ray meets the cloud on the socket (or the plug in it); the
plane through the points around it is the wall's face. What stands off the
face near the click is the socket's box, with the plug's grip standing
further out of it when one is seated there. Seen from in front and above,
the box's sides and top are seen, its underside hardly: the middle of its
sides is the mouth's middle across, and half the box's (known) size below
its top its middle up and down; its front is the mouth. The grip is what
stands out past the socket's length: its middle found the same way is the
plug's axis, and its back (the face the cable leaves) how far in the plug
is, the prong and grip being of known length (the plug affordance's). The floor below gives the
heights the stance frames stand at.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from drake_director.perception.camera_model import CameraModel
from drake_director.perception.clouds import (
    FitError,
    check_cloud,
    floor_below,
    wall_at_click,
)

VOXEL = 0.004
SEARCH = 0.25
"""m: the wall is fitted on the points this near the click."""
OFF_FACE = (0.02, 0.25)
"""How far [m] in front of the face the socket's and plug's points lie."""
GRIP_PAST_FRONT = 0.008
"""m: points this far past the socket's front (its length out of the wall) are the plug's grip."""
OUT_MARGIN = 0.015
"""m: a grip's back seen this much past a seated plug's says the plug stands out of the bore."""
TOP = 90
"""The percentile of the points' heights taken as a top (the highest are the sensor's scatter above it)."""
MIN_SOCKET_POINTS = 12
MIN_GRIP_POINTS = 8


@dataclass
class SocketFit:
    X_WS: RigidTransform
    """The socket affordance's pose: the middle of its mouth, x out of it (toward the robot), z up."""
    mouth_height: float
    """The mouth above the floor seen below it [m]."""
    socket_points: int
    X_WP: RigidTransform | None
    """The plug affordance's pose when one stands in the socket (its prong's tip, x into the socket), else None."""
    grip_points: int


def fit_socket(points: np.ndarray, camera: CameraModel, click: tuple[float, float], *, socket_length: float,
               socket_depth: float, socket_size: float, grip_length: float, grip_height: float, prong_length: float) -> SocketFit:
    """``socket_length``, ``socket_size``: how far a socket stands out of the
    wall (the socket affordance's depth and back), its bore's depth and its outline's side;
    ``grip_length``, ``grip_height``, ``prong_length``: the plug's (the plug
    affordance's), to place it from its grip's back and top."""
    points = check_cloud(points)
    wall = wall_at_click(points, camera, click, voxel=VOXEL, search=SEARCH, distance=0.008,
                         what="the socket on the wall")
    plane, x, y, z, origin = wall.plane, wall.x, wall.y, wall.z, wall.origin
    uv_of = wall.in_face
    box = wall.object_at_click(OFF_FACE, eps=0.015, min_points=MIN_SOCKET_POINTS, near=0.04,
                               nothing="nothing stands off the wall at the click: click on the socket (or the plug "
                                       "in it)")
    off = box @ x + plane[3]
    # The grip starts at the mouth (no gap between them): what stands past the socket's length is the grip.
    socket, grip = box[off <= socket_length + GRIP_PAST_FRONT], box[off > socket_length + GRIP_PAST_FRONT]
    if len(socket) < MIN_SOCKET_POINTS:
        raise FitError(f"what stands off the wall at the click stands {100 * float(np.min(off)):.0f} cm or more "
                       f"out of it, past a socket's {100 * socket_length:.0f} cm: no socket is seen behind it; "
                       "click on a socket (or the plug in one), or place it by hand")
    uv = uv_of(socket)
    lo, hi = np.percentile(uv, 2, axis=0), np.percentile(uv, 98, axis=0)
    size = hi - lo
    if not (0.6 * socket_size <= size[0] <= 1.4 * socket_size and 0.25 * socket_size <= size[1] <= 1.4 * socket_size):
        raise FitError(f"what stands off the wall at the click is {size[0]:.3f} x {size[1]:.3f} m across, not a "
                       f"{socket_size:.3f} m socket; click on the socket, or place it by hand")
    # Across, both sides are seen; up and down, the top (the head looks down on it; its underside and
    # lower rim are in its own shadow): the middle is half the socket's size below the top.
    top = float(np.percentile(uv[:, 1], TOP))
    mid = np.array([0.5 * (lo[0] + hi[0]), top - 0.5 * socket_size])
    front = float(np.percentile(socket @ x + plane[3], 90))
    mouth = origin + mid[0] * y + mid[1] * z + front * x
    X_WS = RigidTransform(RotationMatrix(np.column_stack([x, y, z])), mouth)
    height = float(mouth[2] - floor_below(points, mouth, plane, "the socket"))
    X_WP = None
    if len(grip) >= MIN_GRIP_POINTS:
        g = uv_of(grip)
        g_lo, g_hi = np.percentile(g, 2, axis=0), np.percentile(g, 98, axis=0)
        g_mid = np.array([0.5 * (g_lo[0] + g_hi[0]), float(np.percentile(g[:, 1], TOP)) - 0.5 * grip_height])
        # The grip's back is seen thinly from above (its top is what shows): a plug whose back is
        # not seen past where a seated plug's is sits at the bore's bottom.
        back = float(np.max(grip @ x + plane[3]))
        seated_tip = front - socket_depth
        tip_offset = max(seated_tip, back - grip_length - prong_length - OUT_MARGIN)
        tip = origin + g_mid[0] * y + g_mid[1] * z + tip_offset * x
        # The plug's frame: x into the socket, z up.
        X_WP = RigidTransform(RotationMatrix(np.column_stack([-x, -y, z])), tip)
    return SocketFit(X_WS, height, len(socket), X_WP, len(grip))


__all__ = ["MIN_GRIP_POINTS", "MIN_SOCKET_POINTS", "SocketFit", "fit_socket"]
