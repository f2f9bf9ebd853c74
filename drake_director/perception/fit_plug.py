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
SIDE_VIEW_DEG = 15.0
"""Seen from further to one side than this, the socket's middle across is taken from the side face in view."""
SIDE_BAND = 0.008
"""m: a side face's points lie within this of the socket's outline (from the middle of its extremes)."""
FRONT_RIM = 0.012
"""m: points this near the socket's front are its rim and mouth, not a side face."""
MIN_SIDE_POINTS = 8
"""Fewer points on the face in view (a socket seen from afar: 5) say too little of where it is."""
MIN_SOCKET_POINTS = 12
MIN_GRIP_POINTS = 8


def _face_middle(uv: np.ndarray, off: np.ndarray, mid: np.ndarray, front: float, camera_uv: np.ndarray,
                 camera_off: float, size: np.ndarray, axis: int) -> float:
    """A box's middle along the wall's ``axis`` (0 across, 1 up) from the
    face of it in view on that axis. Seen from more than SIDE_VIEW_DEG to
    that side (or above), that face shows at a slant and its points scatter
    along the beams, past its edge: the extremes of the points lean toward
    the camera (3.5 mm across and 5 mm up, measured), while the mean of the
    face's points is where the face is (the scatter is even about it): the
    middle is half the box's ``size`` (across, up) in from there. Seen from
    nearer in front, or with too few points on the face, ``mid`` (from the
    extremes) stands."""
    toward_camera = camera_uv[axis] - mid[axis]
    if np.degrees(np.arctan2(abs(toward_camera), max(camera_off, 1e-6))) < SIDE_VIEW_DEG:
        return float(mid[axis])
    sign, other = np.sign(toward_camera), 1 - axis
    half = 0.5 * size
    face = ((sign * (uv[:, axis] - mid[axis]) > half[axis] - SIDE_BAND) & (off < front - FRONT_RIM)
            & (np.abs(uv[:, other] - mid[other]) < half[other] - SIDE_BAND))
    if face.sum() < MIN_SIDE_POINTS:
        return float(mid[axis])
    return float(uv[face, axis].mean() - sign * half[axis])


def _box_middle(uv: np.ndarray, off: np.ndarray, mid: np.ndarray, front: float, camera: CameraModel,
                wall, size: np.ndarray) -> np.ndarray:
    """``mid`` (from the extremes) made good on each axis from the faces in view (_face_middle)."""
    p_camera = camera.X_WC.translation()
    camera_uv, camera_off = wall.in_face(p_camera[None])[0], float(wall.offset(p_camera))
    return np.array([_face_middle(uv, off, mid, front, camera_uv, camera_off, size, axis) for axis in (0, 1)])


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
               socket_depth: float, socket_size: float, grip_size: tuple[float, float, float],
               prong_length: float) -> SocketFit:
    """``socket_length``, ``socket_depth``, ``socket_size``: how far a socket
    stands out of the wall (the socket affordance's depth and back), its
    bore's depth and its outline's side; ``grip_size`` (length, width,
    height) and ``prong_length``: the plug's (the plug affordance's), to
    place it from its grip's back and sides."""
    grip_length, grip_width, grip_height = (float(v) for v in grip_size)
    points = check_cloud(points)
    wall = wall_at_click(points, camera, click, voxel=VOXEL, search=SEARCH, distance=0.008,
                         what="the socket on the wall")
    plane, x, y, z, origin = wall.plane, wall.x, wall.y, wall.z, wall.origin
    uv_of = wall.in_face
    box = wall.object_at_click(OFF_FACE, eps=0.02, min_points=MIN_SOCKET_POINTS, near=0.04,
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
    # Up and down, the top (the head looks down on it; its underside and lower rim are in its own
    # shadow): the middle is half the socket's size below the top. Across, the middle of its sides, or,
    # seen from well to one side, the side face in view (below).
    top = float(np.percentile(uv[:, 1], TOP))
    mid = np.array([0.5 * (lo[0] + hi[0]), top - 0.5 * socket_size])
    front = float(np.percentile(off_socket := socket @ x + plane[3], 90))
    mid = _box_middle(uv, off_socket, mid, front, camera, wall, np.array([socket_size, socket_size]))
    mouth = origin + mid[0] * y + mid[1] * z + front * x
    X_WS = RigidTransform(RotationMatrix(np.column_stack([x, y, z])), mouth)
    height = float(mouth[2] - floor_below(points, mouth, plane, "the socket"))
    X_WP = None
    # A grip stands half its length or more out of the mouth: the sensor's scatter puts the front's own
    # points in front of it (at 1 cm of range noise, 75 of them past 8 mm: measured), not that far.
    if np.count_nonzero(grip @ x + plane[3] > socket_length + 0.5 * grip_length) >= MIN_GRIP_POINTS:
        g = uv_of(grip)
        g_lo, g_hi = np.percentile(g, 2, axis=0), np.percentile(g, 98, axis=0)
        g_mid = np.array([0.5 * (g_lo[0] + g_hi[0]), float(np.percentile(g[:, 1], TOP)) - 0.5 * grip_height])
        # The grip's back is seen thinly from above (its top is what shows): a plug whose back is
        # not seen past where a seated plug's is sits at the bore's bottom.
        back = float(np.max(off_grip := grip @ x + plane[3]))
        g_mid = _box_middle(g, off_grip, g_mid, back, camera, wall, np.array([grip_width, grip_height]))
        seated_tip = front - socket_depth
        tip_offset = max(seated_tip, back - grip_length - prong_length - OUT_MARGIN)
        tip = origin + g_mid[0] * y + g_mid[1] * z + tip_offset * x
        # The plug's frame: x into the socket, z up.
        X_WP = RigidTransform(RotationMatrix(np.column_stack([-x, -y, z])), tip)
    return SocketFit(X_WS, height, len(socket), X_WP, len(grip))


__all__ = ["MIN_GRIP_POINTS", "MIN_SOCKET_POINTS", "SocketFit", "fit_socket"]
