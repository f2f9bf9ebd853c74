"""The robot's simulated sensors, by the type its robot file gives them:
cameras rendered by Drake (Atlas's MultiSense head camera, an arm's wrist
camera) and a spinning LIDAR ray cast against the world, published over
LCM like the real drivers would.

Sensors only publish (their output is LCM, as on hardware), so they are
publish events: the camera renders only when a frame is due or asked for,
the LIDAR casts one line per 1/40 s of sim time and publishes each sweep as
it completes. A sensor_request_t naming a sensor gets its latest data now,
at most REQUEST_RATE times a second per sensor (a sweep is megabytes; a
peer asking in a loop must not flood the link): SensorRequests screens them.
"""

from __future__ import annotations

import time

import numpy as np
from lcm import LCM
from pydrake.common.value import AbstractValue
from pydrake.geometry import (
    ClippingRange,
    ColorRenderCamera,
    DepthRange,
    DepthRenderCamera,
    MakeRenderEngineVtk,
    RenderCameraCore,
    RenderEngineVtkParams,
    SceneGraph,
)
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import BodyIndex, ModelInstanceIndex
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.sensors import CameraInfo, ImageDepth32F, ImageRgba8U, RgbdSensor

from drake_director.comms.lcm_handle import subscribe
from drake_director.comms.refusals import Refusals, Refused
from drake_director.comms.lcmtypes import image_t, point_cloud_t, sensor_request_t
from drake_director.perception.camera_model import CameraModel
from drake_director.perception.lidar import SpinningLidar
from drake_director.perception.raycast_world import RaycastWorld, body_key
from drake_director.config.robot_config import RobotConfig
from drake_director.comms.sensor_messages import cloud_message, image_message
from drake_director.config.sensor_settings import CameraSettings, SensorSettings
from drake_director.control.wall_account import WallAccount

RENDERER = "vtk"
REQUEST_RATE = 4.0
"""Sensor requests served per sensor per wall second; the rest are refused (counted)."""
CHECK_PERIOD = 0.05
"""How often [s of sim time] the camera looks for a due frame or a request."""


class CameraPublisher(LeafSystem):
    """Publishes the RgbdSensor's colour and depth images with the camera model
    (their rendering and publishing adds to ``account``'s sensors)."""

    def __init__(self, name: str, settings: CameraSettings, lcm: LCM, channel: str,
                 account: WallAccount | None = None):
        super().__init__()
        self.name, self.settings, self.lcm, self.channel = name, settings, lcm, channel
        self._account = account or WallAccount()
        self.DeclareAbstractInputPort("color", AbstractValue.Make(ImageRgba8U()))
        self.DeclareAbstractInputPort("depth", AbstractValue.Make(ImageDepth32F()))
        self.DeclareAbstractInputPort("X_WC", AbstractValue.Make(RigidTransform()))
        self.DeclarePeriodicPublishEvent(CHECK_PERIOD, 0.0, self.publish_if_due)
        self._slot = -1
        self._requested = False
        self.frames_published = 0

    def request(self) -> None:
        """Publish a frame at the next check, whatever the rate."""
        self._requested = True

    def publish_if_due(self, context) -> None:
        t = context.get_time()
        slot = int(np.floor(t * self.settings.rate + 1e-6))  # frames are due at k / rate
        if slot == self._slot and not self._requested:
            return
        self._requested, self._slot = False, slot
        started = time.perf_counter()
        model = CameraModel.from_settings(self.settings, self.get_input_port(2).Eval(context))
        rgba = self.get_input_port(0).Eval(context).data
        depth = self.get_input_port(1).Eval(context).data[:, :, 0]
        self.lcm.publish(self.channel, image_message(self.name, t, model, rgba[:, :, :3],
                                                     image_t.FORMAT_RGB8).encode())
        self.lcm.publish(self.channel + "_DEPTH", image_message(self.name, t, model, depth.astype("<f4"),
                                                                image_t.FORMAT_DEPTH32F).encode())
        self.frames_published += 1
        self._account.add("sensors", time.perf_counter() - started)


class LidarPublisher(LeafSystem):
    """One LIDAR line per period from the sensor frame's pose; sweeps out on LCM
    (their time adds to ``account``'s sensors)."""

    def __init__(self, name: str, lidar: SpinningLidar, plant: MultibodyPlant, sensor_frame: str,
                 lcm: LCM, channel: str, account: WallAccount | None = None):
        super().__init__()
        self._account = account or WallAccount()
        self.name, self.lidar, self.lcm, self.channel = name, lidar, lcm, channel
        frame = plant.GetFrameByName(sensor_frame)
        self._sensor_body = frame.body().index()
        self._X_BS = frame.GetFixedPoseInBodyFrame()
        keys = set(lidar.world.body_names)
        self._bodies = [(b, key) for b in range(plant.num_bodies())
                        if (key := body_key(plant, plant.get_body(BodyIndex(b)))) in keys]
        self.DeclareAbstractInputPort("body_poses", AbstractValue.Make([RigidTransform()]))
        self.DeclarePeriodicPublishEvent(1.0 / lidar.settings.line_rate, 0.0, self._line)
        self._lines: list[np.ndarray] = []
        self._origins: list[np.ndarray] = []
        self._sweep = None   # index of the sweep being assembled
        self._start = 0.0
        self.last_sweep: point_cloud_t | None = None
        self.sweeps_published = 0

    def request(self) -> None:
        """Publish the last sweep now (nothing before the first)."""
        if self.last_sweep is not None:
            self.lcm.publish(self.channel, self.last_sweep.encode())

    def _line(self, context) -> None:
        started = time.perf_counter()
        t = context.get_time()
        s = self.lidar.settings
        sweep = int(np.floor(s.spin_rate * t / np.pi + 1e-9))
        if self._sweep is not None and sweep != self._sweep and self._lines:
            self._finish(t)
        if self._sweep != sweep:
            self._sweep, self._start = sweep, t
        X_WB = self.get_input_port(0).Eval(context)
        X_WS = X_WB[int(self._sensor_body)] @ self._X_BS
        poses = {key: X_WB[b] for b, key in self._bodies}
        self._lines.append(self.lidar.measure(np.array([t]), [X_WS], poses))
        self._origins.append(X_WS.translation())
        self._account.add("sensors", time.perf_counter() - started)

    def _finish(self, t_end: float) -> None:
        points = np.concatenate(self._lines) if self._lines else np.zeros((0, 3))
        origin = self._origins[len(self._origins) // 2]
        self.last_sweep = cloud_message(points, self.name, self._sweep, self._start, t_end, origin)
        self._lines, self._origins = [], []
        if self.lidar.settings.publish_sweeps:
            self.lcm.publish(self.channel, self.last_sweep.encode())
            self.sweeps_published += 1


class SensorRequests:
    """The one subscriber of the sensor-request channel: each request goes
    to the sensor it names, at most REQUEST_RATE a second per sensor;
    requests for no sensor of this robot, or too soon, are refused (counted
    in ``refusals``)."""

    def __init__(self, lcm: LCM, channel: str, sensors: dict, refusals: Refusals, rate: float = REQUEST_RATE):
        self._sensors = sensors
        self._gap = 1.0 / rate
        self._last: dict[str, float] = {}
        subscribe(lcm, channel, self._on_request, refusals)

    def _on_request(self, data: bytes) -> None:
        name = sensor_request_t.decode(data).sensor
        sensor = self._sensors.get(name)
        if sensor is None:
            raise Refused(f"no sensor '{name[:80]}'; this robot's sensors are {', '.join(self._sensors) or 'none'}")
        now = time.monotonic()
        if now - self._last.get(name, -np.inf) < self._gap:
            raise Refused(f"'{name}' was asked again within {self._gap:g} s; it answers {1 / self._gap:g} a second")
        self._last[name] = now
        sensor.request()


def add_sensors(builder: DiagramBuilder, plant: MultibodyPlant, scene_graph: SceneGraph,
                robot: RobotConfig, instance: ModelInstanceIndex, settings: SensorSettings,
                lcm: LCM, account: WallAccount | None = None,
                refusals: Refusals | None = None) -> dict[str, LeafSystem]:
    """Adds the robot file's sensors by type, those the scenario enables:
    every ``camera`` (the scenario's camera settings; images on
    <camera_prefix><NAME>) and the ``lidar``; their wall time adds to
    ``account``, and their requests' refusals to ``refusals``. Returns their
    publishers by sensor name."""
    added: dict[str, LeafSystem] = {}
    if settings.camera.enabled:
        for name, camera in robot.sensors_of_type("camera").items():
            added[name] = _add_camera(builder, plant, scene_graph, robot, instance, name, camera.frame,
                                      settings.camera, lcm, account)
    if settings.lidar.enabled:
        for name, lidar in robot.sensors_of_type("lidar").items():
            world = RaycastWorld.from_scene_graph(plant, scene_graph.model_inspector(), exclude=[instance])
            publisher = builder.AddSystem(LidarPublisher(
                name, SpinningLidar(settings.lidar, world), plant, lidar.frame, lcm,
                robot.channels.lidar_sweep, account))
            publisher.set_name(f"{name}_publisher")
            builder.Connect(plant.get_body_poses_output_port(), publisher.get_input_port(0))
            added[name] = publisher
    SensorRequests(lcm, robot.channels.sensor_request, added, refusals if refusals is not None else Refusals())
    return added


def camera_channel(robot: RobotConfig, name: str) -> str:
    """The colour channel of camera ``name`` (its depth: the same with _DEPTH)."""
    return robot.channels.camera_prefix + name.upper()


def _add_camera(builder: DiagramBuilder, plant: MultibodyPlant, scene_graph: SceneGraph, robot: RobotConfig,
                instance: ModelInstanceIndex, name: str, frame_name: str, s: CameraSettings, lcm: LCM,
                account: WallAccount | None) -> CameraPublisher:
    """An RgbdSensor on ``frame_name`` and the publisher of its frames."""
    if not scene_graph.HasRenderer(RENDERER):
        scene_graph.AddRenderer(RENDERER, MakeRenderEngineVtk(RenderEngineVtkParams()))
    model = CameraModel.from_settings(s)
    frame = plant.GetFrameByName(frame_name, instance)
    core = RenderCameraCore(RENDERER, CameraInfo(s.width, s.height, model.fx, model.fy, model.cx, model.cy),
                            ClippingRange(s.near, s.far), RigidTransform())
    sensor = builder.AddSystem(RgbdSensor(
        plant.GetBodyFrameIdOrThrow(frame.body().index()), frame.GetFixedPoseInBodyFrame(),
        ColorRenderCamera(core, False), DepthRenderCamera(core, DepthRange(s.near, s.far))))
    sensor.set_name(f"{name}_sensor")
    builder.Connect(scene_graph.get_query_output_port(), sensor.query_object_input_port())
    publisher = builder.AddSystem(CameraPublisher(
        name, s, lcm, camera_channel(robot, name), account))
    publisher.set_name(f"{name}_publisher")
    builder.Connect(sensor.color_image_output_port(), publisher.get_input_port(0))
    builder.Connect(sensor.depth_image_32F_output_port(), publisher.get_input_port(1))
    builder.Connect(sensor.body_pose_in_world_output_port(), publisher.get_input_port(2))
    return publisher
