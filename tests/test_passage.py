"""The walk through a door's frame: the planner turns the robot to pass a
0.9 m frame (the door scenario's, open door and all) with its shoulders and
arms at least 5 cm from it, checked independently along the footsteps it
returns; it refuses, saying why, when no way through keeps that clearance.
And the fits the walk needs: the frame measured from the wall's points
around the door, and how far the door stands open from the points around
its hinge."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from drake_director.config.robot_config import load_robot_config
from drake_director.config.paths import MODELS_DIR
from drake_director.core.affordances import make_affordance
from drake_director.planning.collision import BoxObstacle
from drake_director.planning.joint_plans import load_postures
from drake_director.planning.passage import Opening, PassageBlocked, PassagePlanner, plan_passage
from drake_director.perception.fit_doorway import fit_door_swing, fit_doorway

ROBOT = load_robot_config(MODELS_DIR / "atlas" / "robot.yaml")
POSTURES = load_postures(MODELS_DIR / "atlas" / "postures.yaml", ROBOT.joint_names)
X_WD = RigidTransform(RotationMatrix.MakeZRotation(math.pi), [1.5, 0.1, 0.0])
"""The door scenario's door, shut: 1.5 m ahead, its face toward the robot."""


def door_and_frame(opened_deg: float):
    """The door scenario's wall, frame and door (as the affordances draw them) with the door open so far."""
    doorway = make_affordance("doorway", "doorway", X_WD @ RigidTransform([0.06, 0.0, 0.0]))
    door = make_affordance("door", "door", X_WD, width=0.88)
    X_WH = X_WD @ door.derived_frames()["hinge_axis"]
    door.set_pose(X_WH @ RigidTransform(RotationMatrix.MakeZRotation(math.radians(opened_deg))) @ X_WH.inverse()
                  @ X_WD)
    boxes = [BoxObstacle(f"{a.name} {k}", a.pose() @ X_BG, (shape.width(), shape.depth(), shape.height()))
             for a in (doorway, door) for k, (X_BG, shape) in enumerate(a.geometries())]
    return doorway, door, boxes


def robot_before_the_door(planner: PassagePlanner, posture: str) -> np.ndarray:
    """The robot standing 0.6 m before the door, 0.2 m to its left of the middle, in ``posture``."""
    plant, context = planner.plant, planner.plant_context
    q = plant.GetPositions(context).copy()
    for joint, value in POSTURES[posture].items():
        q[plant.GetJointByName(joint).position_start()] = value
    plant.SetPositions(context, q)
    base = plant.GetBodyByName(ROBOT.base_link)
    plant.SetFreeBodyPose(context, base, RigidTransform([0.84, 0.3, 0.86]))
    q = plant.GetPositions(context).copy()
    return q


def plan_through(opened_deg: float, posture: str = "arms_down"):
    doorway, _, boxes = door_and_frame(opened_deg)
    planner = PassagePlanner(ROBOT, boxes)
    q = robot_before_the_door(planner, posture)
    beyond = doorway.frame_pose("beyond")
    heading = math.atan2(beyond.rotation().col(0)[1], beyond.rotation().col(0)[0])
    plan = plan_passage(planner, q, Opening(doorway.pose(), 0.45), beyond.translation()[:2], heading,
                        ROBOT.balance.steps, 0.05)
    return planner, q, doorway, plan


def stances_along(steps, soles) -> list[RigidTransform]:
    """The mid-soles between the feet after each step (and halfway through each step's swing)."""
    out = []
    for step in steps:
        before = soles[step.side]
        soles = {**soles, step.side: step.X_WS}
        for s in (0.5, 1.0):
            p = {side: X.translation() for side, X in soles.items()}
            p[step.side] = (1 - s) * before.translation() + s * step.X_WS.translation()
            yaws = [math.atan2(X.rotation().matrix()[1, 0], X.rotation().matrix()[0, 0]) for X in soles.values()]
            yaw = yaws[0] + math.remainder(yaws[1] - yaws[0], 2 * math.pi) / 2
            out.append(RigidTransform(RotationMatrix.MakeZRotation(yaw), (p["left"] + p["right"]) / 2))
    return out


def test_the_robot_turns_sideways_and_keeps_5_cm_from_the_frame_and_the_open_door_along_its_footsteps():
    planner, q, doorway, plan = plan_through(95.0)
    assert abs(abs(math.degrees(plan.yaw)) - 90.0) < 1e-6  # sideways: its narrow side across the opening
    assert plan.clearance >= 0.05
    planner.set_posture(q)
    soles = planner.soles()
    checked = [planner.clearance_3d(X) for X in stances_along(plan.steps, soles)]
    assert min(checked) >= 0.045, min(checked)  # between the checked path's poses, within half a centimetre
    end = plan.steps[-1].X_WS.translation()
    assert (doorway.pose().inverse() @ end)[0] < -1.0  # the feet end over a metre past the wall's face


@pytest.mark.long
def test_a_door_open_only_70_degrees_leaves_no_way_through_and_the_planner_says_so():
    with pytest.raises(PassageBlocked, match="Open the door wider"):
        plan_through(70.0)


@pytest.mark.long
def test_with_the_hands_before_the_chest_the_robot_is_too_deep_to_keep_5_cm():
    with pytest.raises(PassageBlocked, match=r"the best, turned [+-]90 deg, comes within [0-4]\.\d cm"):
        plan_through(95.0, posture="arms_tucked")


# --- the fits -------------------------------------------------------------------------------
def wall_and_door_points(opened_deg: float, rng) -> np.ndarray:
    """A LIDAR's points, 1 cm apart with 3 mm noise: the wall's face 6 cm in front of the door's,
    its 0.9 m opening, the 0.88 m door open ``opened_deg`` about its hinge (seen from the robot's side)."""
    points = []
    for z in np.arange(0.05, 2.0, 0.01):
        for y in np.arange(-1.4, 1.4, 0.01):
            if abs(y) > 0.45:
                points.append([0.06, y, z])  # the wall's face, door coordinates
        # the leaf's front face: (0.04, -r) from the hinge line (x -0.04, y 0.45), turned open (toward -x)
        c, s = math.cos(math.radians(opened_deg)), math.sin(math.radians(opened_deg))
        for r in np.arange(0.05, 0.88, 0.01):
            points.append([-0.04 + 0.04 * c - r * s, 0.45 - 0.04 * s - r * c, z])
    local = np.array(points) + rng.normal(0.0, 0.003, (len(points), 3))
    return (X_WD.rotation().matrix() @ local.T).T + X_WD.translation()


def test_the_frame_is_measured_from_the_wall_around_the_shut_door():
    fit = fit_doorway(wall_and_door_points(0.0, np.random.default_rng(1)), X_WD.GetAsMatrix4(), 0.88)
    assert abs(fit.width - 0.90) < 0.015
    assert abs(fit.recess - 0.06) < 0.005
    assert abs(fit.door_offset) < 0.01


@pytest.mark.parametrize("opened", [0.0, 35.0, 88.0])
def test_how_far_the_door_stands_open_is_read_from_the_points_around_its_hinge(opened):
    door = make_affordance("door", "door", X_WD, width=0.88)
    X_WH = X_WD @ door.derived_frames()["hinge_axis"]
    fit = fit_door_swing(wall_and_door_points(opened, np.random.default_rng(2)), X_WH.GetAsMatrix4(), 0.88, 0.04)
    assert abs(math.degrees(fit.angle) - opened) < 2.0
