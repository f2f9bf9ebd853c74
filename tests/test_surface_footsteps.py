"""The footstep planner on fitted support surfaces: on random terrain fields
and stair flights every foothold is inside its top with the margin (or on
the ground clear of the tops), every step within the controller's limits,
the plan ends squared up at the goal; bad requests are refused saying what
to do; the planner service answers such requests with per-step normals."""

from __future__ import annotations

import math
import re
import threading

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from conftest import ROOT
from drake_director.comms.lcm_handle import make_lcm
from drake_director.control.plans import PlanRefused
from drake_director.control.walking import check_steps, sole_rotation, yaw_and_normal
from drake_director.planning.client import PlannerClient
from drake_director.planning.footsteps import footstep_message
from drake_director.planning.ik import IkSolver
from drake_director.planning.service import PlannerService
from drake_director.planning.surface_footsteps import (
    MAX_TOE_IN, TREAD_SLACK, SupportTop, box_top, plan_on_surfaces, sole_points_in_sole_frames, sole_rectangle)
from drake_director.config.robot_config import load_robot_config
from ik_helpers import standing_state
from surface_courses import Course, placed_at, running_board, soles_at, stair_flight, terrain_field

ROBOT = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
LIMITS = ROBOT.balance.steps
MARGIN = 0.02
OVERHANG = 0.06
TOL = 1e-6


@pytest.fixture(scope="module")
def sole():
    ik = IkSolver(ROBOT)
    return sole_points_in_sole_frames(ik.plant, ik.context, ROBOT.feet)


def _distance(a: np.ndarray, b: np.ndarray) -> float:
    """Horizontal distance between two convex polygons (0 when they overlap)."""
    def separated(p, q):
        for poly in (p, q):
            e = np.roll(poly, -1, axis=0) - poly
            for n in np.stack([-e[:, 1], e[:, 0]], axis=1):
                if (p @ n).max() < (q @ n).min() or (q @ n).max() < (p @ n).min():
                    return True
        return False

    if not separated(a, b):
        return 0.0

    def to_segments(pts, poly):
        out = []
        for s0, s1 in zip(poly, np.roll(poly, -1, axis=0)):
            d = s1 - s0
            t = np.clip((pts - s0) @ d / (d @ d), 0.0, 1.0)
            out.append(np.linalg.norm(pts - (s0 + t[:, None] * d), axis=1).min())
        return min(out)

    return min(to_segments(a, b), to_segments(b, a))


def assert_footholds_on_surfaces(steps, course: Course, sole: np.ndarray) -> None:
    """Each sole fully on one top, oriented to its tilt (a tread: the heel or
    toe may overhang its edge by OVERHANG), or on the ground clear of every top."""
    outline = np.concatenate([sole_rectangle(sole), np.zeros((4, 1))], axis=1)
    length = float(np.ptp(outline[:, 0]))
    for k, step in enumerate(steps):
        corners = np.array([step.X_WS @ c for c in outline])
        on = None
        for j, top in enumerate(course.tops):
            local = np.array([top.X_WT.inverse() @ c for c in corners])
            if np.all(np.abs(local[:, 2]) < 1e-6):
                on = (j, top, local)
                break
        if on is None:
            assert course.ground_z is not None and np.allclose(corners[:, 2], course.ground_z), f"step {k} floats"
            for j, top in enumerate(course.tops):
                assert _distance(corners[:, :2], top.corners()[:, :2]) >= MARGIN - TOL, (
                    f"step {k} on the ground touches top {j}")
            continue
        j, top, local = on
        half = np.array(top.size) / 2 - MARGIN
        yaw, normal = yaw_and_normal(step.X_WS.rotation())
        np.testing.assert_allclose(normal, top.normal, atol=1e-9)
        np.testing.assert_allclose(step.X_WS.rotation().matrix(), sole_rotation(yaw, top.normal).matrix(), atol=1e-9)
        for axis in (0, 1):
            limit = half[axis]
            if top.size[axis] < length + 2 * MARGIN:
                limit = top.size[axis] / 2 + OVERHANG  # a tread
            assert np.all(np.abs(local[:, axis]) <= limit + TOL), f"step {k} leaves top {j} along axis {axis}"
        for i, other in enumerate(course.tops):  # never under a higher top (the next riser), missed by TREAD_SLACK
            if i != j and other.corners()[:, 2].max() > step.X_WS.translation()[2] + 0.01:
                assert _distance(corners[:, :2], other.corners()[:, :2]) >= min(MARGIN, TREAD_SLACK) - TOL


def assert_walkable(steps, soles, course: Course) -> None:
    check_steps(0, steps, soles, LIMITS)
    where = dict(soles)
    for k, step in enumerate(steps):  # the swing foot clears both its start and its goal
        assert abs(step.X_WS.translation()[2] - where[step.side].translation()[2]) <= LIMITS.max_height_change
        stance = where["right" if step.side == "left" else "left"]
        turn = yaw_and_normal(step.X_WS.rotation())[0] - yaw_and_normal(stance.rotation())[0]
        turn = (turn + math.pi) % (2 * math.pi) - math.pi
        toe_in = -turn if step.side == "left" else turn
        assert toe_in <= MAX_TOE_IN + 1e-9, f"step {k} turns {np.degrees(toe_in):.0f} deg in toward the stance foot"
        where[step.side] = step.X_WS
    mid = (where["left"].translation() + where["right"].translation())[:2] / 2
    np.testing.assert_allclose(mid, course.goal_xy, atol=0.02)
    assert {s.side for s in steps[-2:]} == {"left", "right"}
    for side in ("left", "right"):
        turn = yaw_and_normal(where[side].rotation())[0] - course.goal_yaw
        assert abs((turn + math.pi) % (2 * math.pi) - math.pi) < 1e-6


@pytest.mark.parametrize("seed", range(6))
def test_a_plan_crosses_a_random_terrain_field_on_the_blocks(seed, sole):
    course = terrain_field(np.random.default_rng(seed))
    soles = soles_at(0.0)
    steps, remaining = plan_on_surfaces(soles, course.tops, course.goal_xy, course.goal_yaw, LIMITS, sole,
                                        ground_z=course.ground_z)
    assert remaining == 0
    assert_walkable(steps, soles, course)
    assert_footholds_on_surfaces(steps, course, sole)
    field = (0.7 + 0.02, 0.7 + 1.6 - 0.02)
    on_field = [s for s in steps if field[0] < s.X_WS.translation()[0] < field[1]]
    assert on_field and all(s.X_WS.translation()[2] > 0.05 for s in on_field), "it walked the field, not round it"


@pytest.mark.parametrize("seed", range(6))
def test_a_plan_climbs_a_random_stair_flight_with_both_feet_on_each_tread(seed, sole):
    course = stair_flight(np.random.default_rng(seed))
    soles = soles_at(0.0)
    steps, _ = plan_on_surfaces(soles, course.tops, course.goal_xy, course.goal_yaw, LIMITS, sole,
                                ground_z=course.ground_z)
    assert_walkable(steps, soles, course)
    assert_footholds_on_surfaces(steps, course, sole)
    for tread in course.tops[:-1]:
        z = tread.X_WT.translation()[2]
        on = [s for s in steps if abs(s.X_WS.translation()[2] - z) < 1e-6]
        assert {s.side for s in on} == {"left", "right"}, "step-to: both feet on every tread"
        for s in on:  # centred along the tread: 1 cm from the riser ahead and the nosing behind
            assert abs((tread.X_WT.inverse() @ s.X_WS.translation())[0]) < 1e-6


def test_a_plan_turns_onto_the_stairs_from_a_stance_facing_away(sole):
    course = stair_flight(np.random.default_rng(7), start_gap=0.9)
    soles = soles_at(0.0, 0.3, yaw=-0.9)
    steps, _ = plan_on_surfaces(soles, course.tops, course.goal_xy, course.goal_yaw, LIMITS, sole,
                                ground_z=course.ground_z)
    assert_walkable(steps, soles, course)
    assert_footholds_on_surfaces(steps, course, sole)


def test_a_field_turned_from_the_robot_is_crossed_along_it(sole):
    field = terrain_field(np.random.default_rng(0))
    turn = RigidTransform(RollPitchYaw(0.0, 0.0, 0.5), [0.0, 0.0, 0.0])
    course = Course([SupportTop(turn @ t.X_WT, t.size) for t in field.tops],
                    (turn @ np.array([*field.goal_xy, 0.0]))[:2], 0.5, 0.0)
    soles = soles_at(0.0)
    steps, _ = plan_on_surfaces(soles, course.tops, course.goal_xy, course.goal_yaw, LIMITS, sole, ground_z=0.0)
    assert_walkable(steps, soles, course)
    assert_footholds_on_surfaces(steps, course, sole)


def test_a_plan_descends_the_stairs_from_the_landing(sole):
    course = stair_flight(np.random.default_rng(2))
    top = course.tops[-1].X_WT.translation()[2]
    soles = soles_at(course.goal_xy[0], yaw=math.pi, z=top)
    down = Course(course.tops, np.array([-0.3, 0.0]), math.pi, 0.0)
    steps, _ = plan_on_surfaces(soles, down.tops, down.goal_xy, down.goal_yaw, LIMITS, sole, ground_z=0.0)
    assert_walkable(steps, soles, down)
    assert_footholds_on_surfaces(steps, down, sole)
    heights = [s.X_WS.translation()[2] for s in steps]
    assert heights == sorted(heights, reverse=True) and heights[-1] == 0.0


@pytest.mark.parametrize("seed", range(6))
def test_a_plan_steps_off_a_random_running_board_from_its_edge(seed, sole):
    course = running_board(np.random.default_rng(seed))
    board = course.tops[0]
    soles = soles_at(0.0, z=board.X_WT.translation()[2])
    steps, remaining = plan_on_surfaces(soles, course.tops, course.goal_xy, course.goal_yaw, LIMITS, sole,
                                        ground_z=course.ground_z)
    assert remaining == 0
    assert_walkable(steps, soles, course)  # each drop within the controller's (shorter) drop travel
    assert_footholds_on_surfaces(steps, course, sole)
    # Step-to off the edge: both feet go to it first, so neither drop is a
    # long stride down, and the second lands beside the first.
    outline = np.concatenate([sole_rectangle(sole), np.zeros((4, 1))], axis=1)
    where = dict(soles)
    drops = []
    for step in steps:
        if step.X_WS.translation()[2] < where[step.side].translation()[2] - 0.05:
            toe_gap = board.size[0] / 2 - max((board.X_WT.inverse() @ (where[step.side] @ c))[0] for c in outline)
            drops.append((step, toe_gap))
        where[step.side] = step.X_WS
    assert len(drops) == 2
    for step, toe_gap in drops:
        assert toe_gap < MARGIN + 0.06, f"the {step.side} foot dropped from {toe_gap:.2f} m behind the edge"
    first, second = (d[0].X_WS.translation() for d in drops)
    assert abs((RigidTransform(board.X_WT.rotation(), first).inverse() @ second)[0]) < 0.1


def test_blocks_without_the_ground_are_crossed_block_to_block(sole):
    course = terrain_field(np.random.default_rng(3))
    # The robot stands on the first row's middle block; the goal is on the last row's.
    first, last = course.tops[1], course.tops[10]
    mid = first.X_WT.translation()
    soles = {s: RigidTransform(sole_rotation(0.0, first.normal), mid + first.X_WT.rotation() @ [0.0, y, 0.0])
             for s, y in (("left", 0.11), ("right", -0.11))}
    goal = last.X_WT.translation()[:2]
    course = Course(course.tops, goal, 0.0, None)
    steps, _ = plan_on_surfaces(soles, course.tops, goal, 0.0, LIMITS, sole)
    check_steps(0, steps, soles, LIMITS)
    assert_footholds_on_surfaces(steps, course, sole)


def test_max_steps_gives_the_first_steps_and_how_many_remain(sole):
    course = terrain_field(np.random.default_rng(1))
    args = (soles_at(0.0), course.tops, course.goal_xy, 0.0, LIMITS, sole)
    full, none_left = plan_on_surfaces(*args, ground_z=0.0)
    part, remaining = plan_on_surfaces(*args, ground_z=0.0, max_steps=4)
    assert none_left == 0 and len(part) == 4 and remaining == len(full) - 4
    for a, b in zip(part, full):
        assert a.side == b.side and np.allclose(a.X_WS.GetAsMatrix4(), b.X_WS.GetAsMatrix4())


def test_the_same_request_plans_the_same_steps(sole):
    course = terrain_field(np.random.default_rng(4))
    plans = [plan_on_surfaces(soles_at(0.0), course.tops, course.goal_xy, 0.0, LIMITS, sole, ground_z=0.0)[0]
             for _ in range(2)]
    assert [(s.side, *s.X_WS.translation()) for s in plans[0]] == [(s.side, *s.X_WS.translation()) for s in plans[1]]


def _block(x: float, z: float, size=(0.4, 0.4), rpy=(0.0, 0.0, 0.0)) -> SupportTop:
    return SupportTop(RigidTransform(RollPitchYaw(*rpy), [x, 0.0, z]), size)


@pytest.mark.parametrize("tops, goal, ground, message", [
    ([], (1.0, 0.0), None, "no surfaces and the ground is not allowed"),
    # A block to stand on, and the goal block 0.9 m beyond it, no ground between.
    ([_block(0.0, 0.0, (0.4, 0.6)), _block(1.3, 0.0)], (1.3, 0.0), None,
     r"from surface 0 \(at 0.00, 0.00, 0.00\) the next surface toward the goal, surface 1 \(at 1.30, 0.00, 0.00\), "
     r"is 0.90 m away and \+0.00 m up \(its nearest footholds 1.20 m away\); a step reaches 0.64 m"),
    # A block 0.45 m high: no step goes that far up.
    ([_block(1.0, 0.45)], (1.0, 0.0), 0.0, r"surface 0 \(at 1.00, 0.00, 0.45\), is 0\.\d\d m away and \+0.45 m up"),
    ([_block(1.0, 0.15, rpy=(0.0, math.radians(35.0), 0.0))], (1.0, 0.0), 0.0,
     "surface 0 tilts 35 degrees, more than the 25"),
    ([_block(1.0, 0.15)], (2.0, 0.0), None, "at the goal the left foot .* is on no surface"),
])
def test_bad_requests_are_refused_saying_what_to_do(sole, tops, goal, ground, message):
    with pytest.raises(PlanRefused, match=message):
        plan_on_surfaces(soles_at(0.0), tops, goal, 0.0, LIMITS, sole, ground_z=ground)


def test_a_surface_row_round_trips_and_bad_rows_are_named():
    top = _block(1.0, 0.15, rpy=(0.1, 0.2, 0.3))
    again = SupportTop.from_rows(*top.to_rows())
    assert again.X_WT.IsNearlyEqualTo(top.X_WT, 1e-12) and again.size == top.size
    with pytest.raises(ValueError, match="not a unit quaternion"):
        SupportTop.from_rows([0, 0, 0, 2, 0, 0, 0], [0.4, 0.4])
    with pytest.raises(ValueError, match="must be positive"):
        SupportTop.from_rows([0, 0, 0, 1, 0, 0, 0], [0.4, 0.0])
    with pytest.raises(ValueError, match="not finite"):
        SupportTop.from_rows([0, float("nan"), 0, 1, 0, 0, 0], [0.4, 0.4])


@pytest.mark.parametrize("rpy", [(0.0, 0.0, 0.3), (0.2, 0.0, 0.0), (math.pi / 2, 0.0, 0.0), (math.pi, 0.1, 0.0)])
def test_a_fitted_box_offers_its_upper_face(rpy):
    X_WB = RigidTransform(RollPitchYaw(*rpy), [1.0, 0.0, 0.1])
    size = (0.4, 0.2, 0.15)
    top = box_top(X_WB, size)
    assert top.normal[2] == pytest.approx(max(abs(X_WB.rotation().matrix()[2])))
    corners_B = np.array([X_WB.inverse() @ c for c in top.corners()])
    assert np.all(np.abs(corners_B) <= np.array(size) / 2 + 1e-9)  # the face's corners are the box's
    assert sorted(top.size) == sorted(s for s, c in zip(size, np.ptp(corners_B, axis=0)) if c > 1e-9)


def test_the_footstep_message_carries_each_steps_heading_and_normal(sole):
    course = terrain_field(np.random.default_rng(2))
    steps, _ = plan_on_surfaces(soles_at(0.0), course.tops, course.goal_xy, 0.0, LIMITS, sole, ground_z=0.0)
    msg = footstep_message(5, steps)
    for step, yaw, normal in zip(steps, msg.yaw, msg.normal):
        np.testing.assert_allclose(sole_rotation(yaw, normal).matrix(), step.X_WS.rotation().matrix(), atol=1e-9)
    assert any(n[2] < 0.99 for n in msg.normal) and msg.normal[-1] == pytest.approx([0.0, 0.0, 1.0])


# --- over the planner service ---------------------------------------------------------------

@pytest.fixture(scope="module")
def service():
    handle = make_lcm("memq://")
    service = PlannerService(ROBOT, handle)
    stop = threading.Event()
    worker = threading.Thread(target=service.answer_requests, args=(stop,), daemon=True)
    worker.start()
    client = PlannerClient(handle, service.robot.channels)
    yield service, client
    stop.set()
    client.close()
    worker.join(timeout=5)


def _stance(service: PlannerService, state):
    plant, ctx = service.ik.plant, service.ik.context
    plant.SetPositions(ctx, service.ik.q_from_state(state))
    return {side: plant.GetFrameByName(f.sole_frame).CalcPoseInWorld(ctx) for side, f in ROBOT.feet.items()}


def _field_at(stance) -> Course:
    """A terrain field set out ahead of the stance."""
    return placed_at(terrain_field(np.random.default_rng(5)), stance)


def test_the_service_answers_footsteps_on_surfaces_with_normals(service):
    service, client = service
    state, _ = standing_state()
    course = _field_at(_stance(service, state))
    response = client.surface_footsteps(state, course.tops, course.goal_xy, 0.0, ground_z=course.ground_z,
                                        max_steps=5).result(timeout=60)
    assert response.ok, response.error
    plan = response.footsteps
    assert plan.num_steps == 5 and response.steps_remaining > 0
    assert f"{response.steps_remaining} more to the goal" in response.summary
    assert len(plan.normal) == 5 and any(n[2] < 0.99 for n in plan.normal[1:])  # onto the tilted blocks
    whole = client.surface_footsteps(state, course.tops, course.goal_xy, 0.0,
                                     ground_z=course.ground_z).result(timeout=60)
    assert whole.ok and whole.steps_remaining == 0 and whole.footsteps.num_steps == 5 + response.steps_remaining


@pytest.mark.parametrize("edit, error", [
    (lambda m: m.surface_pose[0].__setitem__(3, 2.0), "support surface 0: .* not a unit quaternion"),
    (lambda m: m.surface_size[1].__setitem__(0, -0.4), "support surface 1: .* must be positive"),
    (lambda m: m.surface_pose[2].__setitem__(0, float("inf")), "support surface 2: .* not finite"),
    (lambda m: setattr(m, "ground_z", float("nan")), "ground_z nan is not finite"),
    (lambda m: setattr(m, "max_steps", -1), "max_steps must be >= 0"),
    (lambda m: (m.surface_pose[0].__setitem__(2, 2.0), m.goal_position.__setitem__(slice(0, 2), m.surface_pose[0][:2])),
     r"no path to the goal: .* surface 0 \(at .*, 2.00\), is 0.\d\d m away and \+\d.\d\d m up"),
])
def test_bad_surface_requests_get_error_responses(service, edit, error):
    service, client = service
    state, _ = standing_state()
    course = _field_at(_stance(service, state))
    msg = PlannerClient.request_from_state(state, "footsteps")
    msg.goal_position = [*course.goal_xy, 0.0]
    rows = [t.to_rows() for t in course.tops]
    msg.num_surfaces = len(rows)
    msg.surface_pose = [p for p, _ in rows]
    msg.surface_size = [s for _, s in rows]
    msg.ground_allowed, msg.ground_z = True, course.ground_z
    keep = [1, 4, 7, 10]
    msg.num_surfaces, msg.surface_pose, msg.surface_size = 4, [msg.surface_pose[k] for k in keep], \
        [msg.surface_size[k] for k in keep]
    edit(msg)
    response = client.request(msg).result(timeout=60)
    assert not response.ok
    assert re.search(error, response.error), response.error
