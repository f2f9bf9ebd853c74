"""A hand pushing along a direction with a force limit, in simulation: the
robot stands before the door scenario's door (moved within reach), its left
palm goes to the door's face and pushes 16 cm into it with at most 40 N.
The controller holds the arm compliant along the push and balances against
the force it expects back: on a latched door the hand presses with its
limit and the push reports it was held back, the robot standing; on a door
free to swing the push goes through and the door opens; the same hand path
as a stiff joint plan presses many times harder. Forces are the
simulator's contact forces between the robot and the door."""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.math import RigidTransform

from drake_director.app.in_process import InProcessSystem
from drake_director.comms.lcmtypes import plan_status_t
from drake_director.config.scenario import load_scenario
from drake_director.control.modes import PUSH_HELD_BACK
from drake_director.core.affordances import make_affordance
from drake_director.experiments.door_scenarios import door_truth
from drake_director.planning.client import PlannerClient

LIMIT = 40.0
"""N, the push's force limit."""
DOOR_AHEAD = 0.56
"""m, the door's face ahead of the robot: the palm reaches it with the arm alone."""


def door_within_reach(latched: bool) -> InProcessSystem:
    overrides = {"directives[door::door_frame].X_PC.translation": [DOOR_AHEAD, 0.1, 0.0]}
    if not latched:
        overrides["mechanisms.latches"] = []
    return InProcessSystem(load_scenario("door", overrides=overrides), app=False)


def door_contact_force(run: InProcessSystem) -> float:
    """|force| the robot's bodies press on the door's, from the simulator's contacts."""
    plant = run.sim.plant
    door = set(plant.GetBodyIndices(plant.GetModelInstanceByName("door")))
    results = plant.get_contact_results_output_port().Eval(run.plant_context())
    total = np.zeros(3)
    for k in range(results.num_point_pair_contacts()):
        info = results.point_pair_contact_info(k)
        a, b = info.bodyA_index() in door, info.bodyB_index() in door
        if a != b:
            total += info.contact_force() if b else -info.contact_force()
    return float(np.linalg.norm(total))


def plan(run: InProcessSystem, kind: str, **fields):
    msg = PlannerClient.request_from_state(run.messages.states.last, kind)
    for name, value in fields.items():
        setattr(msg, name, value)
    response = run.planner.plan(msg)
    assert response.ok, response.error
    return response.trajectory


def execute(run: InProcessSystem, trajectory, plan_id: int, limit: float = 12.0) -> tuple[plan_status_t, list]:
    """Runs a plan to its end; its final status and the door's contact force every 0.1 s."""
    trajectory.plan_id = plan_id
    run.publish_plan(trajectory)
    forces, start = [], run.time
    while run.time < start + limit:
        run.advance(0.1)
        forces.append(door_contact_force(run))
        status = run.messages.plan_status.last
        if status.plan_id == plan_id and status.status != plan_status_t.EXECUTING:
            return status, forces
    raise AssertionError(f"plan {plan_id} still running after {limit} s")


def palm_on_the_door(run: InProcessSystem) -> RigidTransform:
    """The left palm 6 cm before the door's push frame; returns that frame (world)."""
    run.advance(0.5)
    plant = run.sim.plant
    X_WD = plant.GetFrameByName("door", plant.GetModelInstanceByName("door")).CalcPoseInWorld(run.plant_context())
    push = make_affordance("door", "door", width=0.88).derived_frames()["push"]
    # Before the left shoulder: 0.18 m from the door's middle toward its handle (its -y), at the push's height.
    X_push = X_WD @ RigidTransform(push.rotation(), push.translation() + [0.0, -0.18, 0.0])
    X_pre = RigidTransform(X_push.rotation(), X_push.translation() - 0.06 * X_push.rotation().col(1))
    reach = plan(run, "reach", side="left", goal_position=list(X_pre.translation()),
                 goal_quaternion=list(X_pre.rotation().ToQuaternion().wxyz()), base_mode="fixed", back_mode="free")
    status, _ = execute(run, reach, 1)
    assert status.status == plan_status_t.SUCCEEDED, status.reason
    return X_push


def push_into_door(run: InProcessSystem, X_push: RigidTransform):
    return plan(run, "push", side="left", push_direction=list(X_push.rotation().col(1)), push_distance=0.16,
                push_force=LIMIT)


def standing(run: InProcessSystem) -> bool:
    return run.base_height() > 0.8


@pytest.mark.long
def test_a_push_on_a_latched_door_presses_with_its_limit_and_reports_it_was_held_back():
    run = door_within_reach(latched=True)
    try:
        X_push = palm_on_the_door(run)
        push = push_into_door(run, X_push)
        assert push.push_side == "left" and push.push_force == LIMIT
        status, forces = execute(run, push, 2)
        assert status.status == plan_status_t.FAILED and PUSH_HELD_BACK in status.reason, status.reason
        held = forces[-11:-1]  # the second before it gave up: the hand held back, pressing
        assert min(held) > 0.8 * LIMIT and max(held) < 1.15 * LIMIT, forces
        assert door_truth(run.sim.plant, run.plant_context()).opened_deg < 1.5  # the latch held
        assert standing(run)
    finally:
        run.close()


@pytest.mark.long
def test_a_push_on_a_door_free_to_swing_goes_through_and_opens_it():
    run = door_within_reach(latched=False)
    try:
        status, forces = execute(run, push_into_door(run, palm_on_the_door(run)), 2)
        assert status.status == plan_status_t.SUCCEEDED, status.reason
        assert door_truth(run.sim.plant, run.plant_context()).opened_deg > 8.0  # 16 cm at 0.6 m from the hinge
        assert max(forces) < 1.5 * LIMIT
        assert standing(run)
    finally:
        run.close()


@pytest.mark.long
def test_the_same_hand_path_as_a_stiff_joint_plan_presses_many_times_harder():
    run = door_within_reach(latched=True)
    try:
        X_push = palm_on_the_door(run)
        X_in = RigidTransform(X_push.rotation(), X_push.translation() + 0.1 * X_push.rotation().col(1))
        stiff = plan(run, "reach", side="left", goal_position=list(X_in.translation()),
                     goal_quaternion=list(X_in.rotation().ToQuaternion().wxyz()), base_mode="fixed",
                     back_mode="free")
        assert not stiff.push_side
        _, forces = execute(run, stiff, 2)
        assert max(forces) > 4 * LIMIT, forces
    finally:
        run.close()


def _palm_turn_deg(run: InProcessSystem, hold: bool) -> float:
    """How far [deg] the left palm turns pushing on the latched door, its orientation held or free."""
    X_push = palm_on_the_door(run)
    grasp = run.sim.plant.GetFrameByName("l_grasp")
    R0 = grasp.CalcPoseInWorld(run.plant_context()).rotation()
    push = plan(run, "push", side="left", push_direction=list(X_push.rotation().col(1)), push_distance=0.16,
                push_force=LIMIT, push_hold_orientation=hold)
    assert push.push_hold_orientation == hold
    execute(run, push, 2)
    R1 = grasp.CalcPoseInWorld(run.plant_context()).rotation()
    return float(np.degrees((R0.inverse() @ R1).ToAngleAxis().angle()))


@pytest.mark.long
def test_a_push_that_holds_the_hands_orientation_keeps_the_palm_square_where_a_free_one_turns():
    turned = {}
    for hold in (False, True):
        run = door_within_reach(latched=True)
        try:
            turned[hold] = _palm_turn_deg(run, hold)
            assert standing(run)
        finally:
            run.close()
    # Measured: free 1.5 degrees, held 0.2 (an object in hand pulled or pushed in along a line needs the latter).
    assert turned[True] < 0.5 and turned[False] > 2 * turned[True], turned
