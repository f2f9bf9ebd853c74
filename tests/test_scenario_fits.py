"""The scenarios' objects, seen by the simulated head (its own LIDAR sweep
and camera model over LCM) and fitted, against the plant's ground truth."""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.math import RigidTransform

from drake_director.core.affordances import make_affordance
from drake_director.comms.lcmtypes import image_t, point_cloud_t
from drake_director.perception.camera_model import CameraModel
from drake_director.perception.fit_door import fit_door
from drake_director.perception.fit_drill import fit_drill
from drake_director.perception.fit_lever import fit_lever
from drake_director.perception.fit_platform import fit_platform
from drake_director.perception.fit_surfaces import fit_support_surfaces
from drake_director.planning.ik import IkSolver
from drake_director.comms.sensor_messages import decode_cloud
from drake_director.app.world_models import DOOR
from drake_director.experiments.course_truth import course_truth
from lcm_helpers import Collector
from drake_director.app.in_process import InProcessSystem


class Seen:
    """A scenario run until its first sweep: the cloud, the camera, the truth."""

    def __init__(self, scenario: str):
        self.run = InProcessSystem.sim_only(scenario=scenario, base="harnessed", sensors=True)
        frames = Collector(self.run.lcm, "CAMERA_HEAD_CAMERA", image_t)
        sweeps = Collector(self.run.lcm, "LIDAR_SWEEP", point_cloud_t)
        self.run.advance(6.1)
        self.points = decode_cloud(sweeps.last)
        self.camera = CameraModel.from_message(frames.last)
        self.plant, self.context = self.run.sim.plant, self.run.plant_context()

    def pose(self, frame: str, model: str):
        instance = self.plant.GetModelInstanceByName(model)
        return self.plant.GetFrameByName(frame, instance).CalcPoseInWorld(self.context)

    def click(self, point: np.ndarray) -> tuple[float, float]:
        (uv,), (depth,) = self.camera.project(point[None, :])
        assert depth > 0 and 0 <= uv[0] < self.camera.width and 0 <= uv[1] < self.camera.height, \
            "the scenario's object is out of the head camera's view"
        return float(uv[0]), float(uv[1])


def test_the_door_and_its_handle():
    seen = Seen("door")
    truth = make_affordance("door", "door", seen.pose("door", "door"), width=DOOR["width"],
                            height=DOOR["height"], hinge="left")
    fit = fit_door(seen.points, seen.camera, seen.click(truth.pose() @ np.array([0.0, 0.0, 1.4])))
    assert fit.hinge == "left"
    assert np.linalg.norm(fit.handle - truth.frame_pose("handle").translation()) < 0.02
    assert fit.X_WD.rotation().col(0) @ truth.pose().rotation().col(0) > np.cos(np.radians(2))
    assert fit.width == pytest.approx(DOOR["width"], abs=0.03)


def test_the_lever_from_a_click_near_its_pivot_and_not_from_its_middle():
    from drake_director.core.fitting import FitError
    from drake_director.experiments.surprise_scenarios import lever_truth

    seen = Seen("surprise_lever")
    truth = lever_truth(seen.plant, seen.context)
    model = make_affordance("lever", "lever", truth.X_WP)
    front = model.dim("arm_standoff") + model.dim("arm_width") / 2
    fit = fit_lever(seen.points, seen.camera, seen.click(truth.X_WP @ np.array([front, 0.06, 0.0])))
    assert np.linalg.norm(fit.X_WL.translation() - truth.X_WP.translation()) < 0.01
    assert fit.X_WL.rotation().col(0) @ truth.X_WP.rotation().col(0) > np.cos(np.radians(2))
    assert fit.points == model.dim("points") and abs(fit.pulled_deg) < 2.0
    assert fit.arm_length == pytest.approx(model.dim("arm_length"), abs=0.015)
    assert fit.pivot_height == pytest.approx(truth.X_WP.translation()[2], abs=0.01)  # above the floor at 0
    # The grasp the sequence reaches for, where the fit puts it, is on the true arm.
    fitted = make_affordance("lever", "lever", fit.X_WL, arm_length=fit.arm_length, arm_standoff=fit.arm_standoff)
    grasp = fitted.frame_pose("grasp").translation()
    assert np.linalg.norm(grasp - model.frame_pose("grasp").translation()) < 0.015
    # A click at the arm's middle cannot say which end is the pivot: the fit asks for another.
    with pytest.raises(FitError, match="near the end it turns about"):
        fit_lever(seen.points, seen.camera, seen.click(truth.X_WP @ np.array([front, 0.15, 0.0])))


def test_the_plug_in_its_socket_and_the_empty_socket_each_from_one_click():
    from drake_director.perception.fit_plug import fit_socket

    seen = Seen("surprise_plug")
    plug, socket = make_affordance("plug", "plug"), make_affordance("socket", "socket")
    sizes = dict(socket_length=socket.dim("depth") + socket.dim("wall"), socket_depth=socket.dim("depth"),
                 socket_size=socket.dim("bore") + 2 * socket.dim("wall"), grip_size=plug.dim("grip_size"),
                 prong_length=plug.dim("prong_length"))
    X_plug, X_empty = seen.pose("plug", "plug"), seen.pose("socket", "socket_b")
    # A click on the grip's back: the plug, seated, within 5 mm and 3 degrees (it tilts 2 in its bore's
    # clearance, the fit takes the socket's axis).
    on_plug = fit_socket(seen.points, seen.camera, seen.click(X_plug @ plug.frame_pose("tail").translation()),
                         **sizes)
    assert on_plug.X_WP is not None
    assert np.linalg.norm(on_plug.X_WP.translation() - X_plug.translation()) < 0.005
    assert on_plug.X_WP.rotation().col(0) @ X_plug.rotation().col(0) > np.cos(np.radians(3))
    # A click on the empty socket's rim: its mouth within 5 mm (its chamfer takes 6), and no plug in it.
    rim = X_empty @ np.array([0.0, 0.0, socket.dim("bore") / 2 + socket.dim("wall") / 2])
    empty = fit_socket(seen.points, seen.camera, seen.click(rim), **sizes)
    assert empty.X_WP is None
    assert np.linalg.norm(empty.X_WS.translation() - X_empty.translation()) < 0.005
    assert empty.X_WS.rotation().col(0) @ X_empty.rotation().col(0) > np.cos(np.radians(2))
    assert empty.mouth_height == pytest.approx(X_empty.translation()[2], abs=0.01)


def test_the_drill_on_the_table():
    seen = Seen("drill")
    truth = make_affordance("drill", "drill", seen.pose("drill", "drill"))
    fit = fit_drill(seen.points, seen.camera, seen.click(truth.frame_pose("grasp").translation()))
    assert np.linalg.norm(fit.X_WD.translation() - truth.pose().translation()) < 0.015
    assert fit.X_WD.rotation().col(0) @ truth.pose().rotation().col(0) > np.cos(np.radians(5))


def covering(surface, p_W: np.ndarray) -> np.ndarray:
    """A point in a fitted surface's top frame (its top's centre, z its normal)."""
    X_WT = surface.X_WB @ RigidTransform([0.0, 0.0, surface.size[2] / 2])
    return X_WT.inverse() @ p_W


def assert_each_top_is_found(truth, found, tilt_deg: float):
    """Each true top lies on one fitted surface (coplanar neighbours may share
    one: nothing tells them apart but a 5 mm gap): its centre inside that
    surface's outline, on its plane within 1 cm, the normals within
    ``tilt_deg``; and every fitted surface is some top's."""
    used = set()
    for top in truth:
        p = top.X_WT.translation()
        on = [k for k, s in enumerate(found)
              if np.all(np.abs(covering(s, p)[:2]) <= np.array(s.size[:2]) / 2) and abs(covering(s, p)[2]) < 0.01]
        assert len(on) == 1, f"{top.name} at {np.round(p, 3)} lies on {len(on)} of the {len(found)} surfaces fitted"
        surface = found[on[0]]
        assert surface.X_WB.rotation().col(2) @ top.X_WT.rotation().col(2) > np.cos(np.radians(tilt_deg)), top.name
        used.add(on[0])
    assert used == set(range(len(found))), f"{len(found) - len(used)} fitted surfaces are no course top"


def test_the_terrain_cells_and_the_stairs_become_support_surfaces():
    seen = Seen("terrain")
    truth = course_truth(seen.plant, seen.context, "terrain")
    assert_each_top_is_found(truth, fit_support_surfaces(seen.points), tilt_deg=3.0)

    seen = Seen("stairs")
    truth = course_truth(seen.plant, seen.context, "stairs")
    found = fit_support_surfaces(seen.points)
    assert_each_top_is_found(truth, found, tilt_deg=2.0)
    assert len(found) == len(truth)
    for surface, top in zip(sorted(found, key=lambda s: s.top_height), truth, strict=True):
        assert surface.top_height == pytest.approx(top.X_WT.translation()[2], abs=0.01)


def test_the_running_board_edge_from_where_the_robot_stands():
    seen = Seen("egress")
    ik = IkSolver(seen.run.sim.robot)
    state = seen.run.messages.states.last
    stance = ik.stance_frame(ik.q_from_state(state))
    fit = fit_platform(seen.points, stance)
    truth = seen.pose("platform", "platform")
    across = (fit.X_WP.translation() - truth.translation()) @ truth.rotation().col(0)
    assert abs(across) < 0.01
    assert abs(fit.X_WP.translation()[2] - truth.translation()[2]) < 0.01
    assert fit.X_WP.rotation().col(0) @ truth.rotation().col(0) > np.cos(np.radians(2))
