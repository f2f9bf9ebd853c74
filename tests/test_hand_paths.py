"""Hand paths: arcs about an axis, solved as one continuous chain."""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from drake_director.planning.constraints import IkRequest
from drake_director.planning.hand_paths import arc_poses, solve_hand_path


# The grasp frame's +y (out of the palm) along +x, toward a wall ahead.
PALM_TOWARD_WALL = RotationMatrix(np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]))


def arm_only(ik, q0, side="left") -> IkRequest:
    arm = ik.robot.joint_groups[f"{side}_arm"]
    return IkRequest(q_seed=q0, base="fixed", feet={}, balance=False,
                     joint_locks=[n for n in ik.robot.joint_names if n not in arm])


def test_an_arc_carries_the_frame_rigidly_about_the_axis():
    X0 = RigidTransform(RotationMatrix.MakeYRotation(0.3), [0.6, 0.2, 1.1])
    center, axis = np.array([0.7, 0.2, 0.9]), np.array([1.0, 0.0, 0.0])
    poses = arc_poses(X0, center, 2 * axis, np.radians(-90), 6)
    assert len(poses) == 6
    r0 = X0.translation() - center
    for k, X in enumerate(poses, start=1):
        r = X.translation() - center
        assert abs(np.linalg.norm(r) - np.linalg.norm(r0)) < 1e-12
        assert abs(r @ axis - r0 @ axis) < 1e-12  # stays in its plane
        # The frame turns with the point: relative pose to the arm is fixed.
        turned = X.rotation() @ X0.rotation().inverse()
        angle_axis = turned.ToAngleAxis()
        assert abs(angle_axis.angle() - np.radians(90) * k / 6) < 1e-9
        np.testing.assert_allclose(angle_axis.axis(), -axis, atol=1e-9)  # negative angle
    np.testing.assert_allclose(poses[-1].translation(), center + [r0[0], r0[2], -r0[1]], atol=1e-12)
    with pytest.raises(ValueError, match="non-zero"):
        arc_poses(X0, center, [0.0, 0.0, 0.0], 1.0, 3)
    with pytest.raises(ValueError, match="at least one knot"):
        arc_poses(X0, center, axis, 1.0, 0)


def test_a_turn_in_front_of_the_robot_is_solved_continuously(ik, q0):
    frame = ik.robot.hands["left"].grasp_frame
    # A valve's rim in front of the left arm, palm toward it, grasped at the top.
    center = np.array([0.7, 0.3, 0.9])
    X_start = RigidTransform(PALM_TOWARD_WALL, center + [0.0, 0.0, 0.18])
    poses = [X_start, *arc_poses(X_start, center, [1.0, 0.0, 0.0], np.radians(-60), 6)]
    path = solve_hand_path(ik, q0, "left", poses, arm_only(ik, q0), max_joint_step=0.5)
    assert path.ok, path.problem
    assert len(path.q) == len(poses) and all(r.feasible for r in path.reports)
    moving = [ik.plant.GetJointByName(n).position_start() for n in ik.robot.joint_groups["left_arm"]]
    for X, q in zip(poses, path.q):
        assert np.linalg.norm(ik.frame_pose(q, frame).translation() - X.translation()) <= 0.005
    steps = [np.max(np.abs(b[moving] - a[moving])) for a, b in zip(path.q[1:], path.q[2:])]
    assert max(steps) <= 0.5
    locked = [i for i in range(7, len(q0)) if i not in moving]
    np.testing.assert_allclose(path.q[-1][locked], q0[locked], atol=1e-6)  # the rest held


def test_a_broken_chain_says_where_and_why(ik, q0):
    center = np.array([0.7, 0.3, 0.9])
    X_start = RigidTransform(PALM_TOWARD_WALL, center + [0.0, 0.0, 0.18])
    poses = [X_start, *arc_poses(X_start, center, [1, 0, 0], -1.0, 4)]
    # No joint may move at all between knots: every branch breaks at pose 1.
    path = solve_hand_path(ik, q0, "left", poses, arm_only(ik, q0), max_joint_step=1e-4, attempts=2)
    assert not path.ok and path.attempts == 2
    assert "pose 1" in path.problem and "would jump" in path.problem
    # A pose out of reach: the chain is infeasible there, with the constraint named.
    far = [X_start, RigidTransform(X_start.rotation(), X_start.translation() + [2.0, 0.0, 0.0])]
    path = solve_hand_path(ik, q0, "left", far, arm_only(ik, q0), attempts=2)
    assert not path.ok and "pose 1" in path.problem and "left hand position" in path.problem
    with pytest.raises(ValueError, match="at least one pose"):
        solve_hand_path(ik, q0, "left", [], arm_only(ik, q0))
