"""The operator side's view of the robot's sensors: the latest frame of its
camera (with the camera model that turns its clicks into rays) and the
latest LIDAR sweep, decoded when asked for; requests for fresh data.

The camera is the robot file's first sensor of type camera (``first_camera``:
Atlas's head camera, the arm's wrist camera), or the one named.

Messages arrive on the App's LCM thread and are only checked and stored
there (a frame whose sizes do not match its data, or a sweep whose point
count does not, is refused and counted, and the last good one stays); the
decoding happens in whoever asks (a fit, off the UI thread).
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass

import numpy as np

from drake_director.comms.lcm_handle import subscribe
from drake_director.comms.refusals import Refusals, Refused
from drake_director.comms.lcmtypes import image_t, point_cloud_t, sensor_request_t
from drake_director.config.robot_config import RobotConfig
from drake_director.comms.sensor_messages import decode_cloud, decode_image



def first_camera(robot: RobotConfig) -> str | None:
    """The robot file's first camera sensor, or None for a robot without one."""
    return next(iter(robot.sensors_of_type("camera")), None)


_BYTES_PER_PIXEL = {image_t.FORMAT_RGB8: 3, image_t.FORMAT_DEPTH32F: 4}


def check_image(msg: image_t, format: int | None = None) -> None:
    """Raises Refused unless ``msg``'s pixels and camera model are usable
    (and, given ``format``, in that format: colour on the camera's channel,
    depth on its _DEPTH one)."""
    if msg.format not in _BYTES_PER_PIXEL:
        raise Refused(f"unknown image format {msg.format}")
    if format is not None and msg.format != format:
        raise Refused(f"image format {msg.format} on a channel of format {format}")
    if msg.width <= 0 or msg.height <= 0:
        raise Refused(f"image size {msg.width} x {msg.height} is empty")
    expected = msg.width * msg.height * _BYTES_PER_PIXEL[msg.format]
    if msg.num_bytes != expected or len(msg.data) != expected:
        raise Refused(f"a {msg.width} x {msg.height} image needs {expected} bytes, the message has {len(msg.data)}")
    values = [msg.fx, msg.fy, msg.cx, msg.cy, *msg.position, *msg.quaternion]
    if not all(math.isfinite(v) for v in values) or msg.fx <= 0.0 or msg.fy <= 0.0:
        raise Refused("the camera model (intrinsics or pose) is not finite and positive")


def _colour(msg: image_t) -> None:
    check_image(msg, image_t.FORMAT_RGB8)


def _depth(msg: image_t) -> None:
    check_image(msg, image_t.FORMAT_DEPTH32F)


def check_cloud(msg: point_cloud_t) -> None:
    """Raises Refused unless ``msg``'s point count matches its data."""
    if msg.num_points < 0 or msg.num_bytes != 12 * msg.num_points or len(msg.data) != msg.num_bytes:
        raise Refused(f"{msg.num_points} points need {12 * max(msg.num_points, 0)} bytes, "
                      f"the sweep has {len(msg.data)}")
    if not all(math.isfinite(v) for v in msg.sensor_origin):
        raise Refused("the sweep's sensor origin is not finite")


class SensorUnavailable(RuntimeError):
    """No data from a sensor yet; the message says what to check."""


@dataclass
class Sweep:
    points: np.ndarray
    """N x 3, world frame."""
    utime: int
    sweep_id: int
    sensor_origin: np.ndarray


class SensorLink:
    """``camera``: the camera sensor to show and fit from (a name under the
    robot file's ``sensors``); None, the first (``first_camera``).
    ``refusals``: where refused frames and sweeps are counted."""

    def __init__(self, handle, robot: RobotConfig, camera: str | None = None, *, refusals: Refusals | None = None):
        self.lcm = handle
        self.refusals = refusals if refusals is not None else Refusals()
        self.channels = robot.channels
        if camera is not None and camera not in robot.sensors_of_type("camera"):
            cameras = list(robot.sensors_of_type("camera"))
            raise ValueError(f"no camera '{camera}' on {robot.name}; its cameras are "
                             f"{', '.join(cameras) or 'none'}")
        self.lidar: str | None = next(iter(robot.sensors_of_type("lidar")), None)
        """The LIDAR's sensor name (a robot has one at most); None: the robot has none."""
        self.camera: str | None = camera if camera is not None else first_camera(robot)
        """The camera's sensor name (its images come on <camera_prefix><NAME>); None: the robot has none."""
        self._robot_name = robot.name
        self._lock = threading.Lock()
        self._changed = threading.Condition(self._lock)
        self._image: image_t | None = None
        self._depth: image_t | None = None
        self._cloud: point_cloud_t | None = None
        self._decoded: Sweep | None = None
        if self.camera is not None:
            channel = robot.channels.camera_prefix + self.camera.upper()
            subscribe(handle, channel, lambda d: self._store("_image", image_t.decode(d), _colour),
                      self.refusals)
            subscribe(handle, channel + "_DEPTH", lambda d: self._store("_depth", image_t.decode(d), _depth),
                      self.refusals)
        subscribe(handle, robot.channels.lidar_sweep,
                  lambda d: self._store("_cloud", point_cloud_t.decode(d), check_cloud), self.refusals)

    def _store(self, slot: str, msg, check) -> None:
        check(msg)
        with self._changed:
            setattr(self, slot, msg)
            self._changed.notify_all()

    # -- requests --------------------------------------------------------------------
    def request(self, sensor: str) -> None:
        """Asks the robot side to publish ``sensor``'s latest data now."""
        msg = sensor_request_t()
        msg.utime = int(time.time() * 1e6)
        msg.sensor = sensor
        self.lcm.publish(self.channels.sensor_request, msg.encode())

    def request_sweep(self) -> None:
        """Asks for the LIDAR's latest sweep now (nothing to ask for without a LIDAR)."""
        if self.lidar is not None:
            self.request(self.lidar)

    def request_camera(self) -> None:
        """Asks for the camera's latest frame now (nothing to ask for without a camera)."""
        if self.camera is not None:
            self.request(self.camera)

    def _wait(self, slot: str, newer_than: int, timeout: float, sensor: str):
        deadline = time.monotonic() + timeout
        with self._changed:
            while True:
                msg = getattr(self, slot)
                if msg is not None and msg.utime > newer_than:
                    return msg
                left = deadline - time.monotonic()
                if left <= 0:
                    raise SensorUnavailable(f"no {sensor} data arrived within {timeout:.0f} s; "
                                            "is the robot side running and its sensors enabled?")
                self._changed.wait(left)

    # -- data ------------------------------------------------------------------------
    def sweep(self, *, newer_than: int = -1, timeout: float = 10.0) -> Sweep:
        """The latest LIDAR sweep (newer than ``newer_than`` utime), asking for
        one when there is none yet."""
        with self._lock:
            have = self._cloud is not None and self._cloud.utime > newer_than
        if not have and newer_than < 0:
            self.request_sweep()
        msg = self._wait("_cloud", newer_than, timeout, "LIDAR")
        with self._lock:
            if self._decoded is None or self._decoded.utime != msg.utime:
                self._decoded = Sweep(decode_cloud(msg), msg.utime, msg.sweep_id, np.array(msg.sensor_origin))
            return self._decoded

    def latest_image(self) -> image_t | None:
        """The newest colour frame, or None (never waits: for views)."""
        return self._image

    def latest_cloud(self) -> point_cloud_t | None:
        """The newest sweep's message, or None (never waits: for views)."""
        return self._cloud

    def camera_frame(self, *, depth: bool = False, timeout: float = 5.0) -> tuple[np.ndarray, image_t]:
        """The camera's latest frame (pixels, message); the message gives
        the camera model (CameraModel.from_message). SensorUnavailable when
        none arrives, or the robot has no camera."""
        if self.camera is None:
            raise SensorUnavailable(f"{self._robot_name} has no camera: its robot file lists no camera sensor")
        with self._lock:
            have = (self._depth if depth else self._image) is not None
        if not have:
            self.request(self.camera)
        msg = self._wait("_depth" if depth else "_image", -1, timeout, "camera")
        return decode_image(msg), msg
