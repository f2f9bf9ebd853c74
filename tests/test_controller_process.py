"""The balance controller in its own process moves the robot as in the
sim's process (to rounding), says why when it cannot start, and ends with
the sim."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import drake_director.sim.builder as builder

from drake_director.control.controller import BalanceController
from drake_director.control.controller_process import ControllerProcess
from drake_director.comms.lcmtypes import plan_status_t
from drake_director.config.robot_config import BalanceSettings, load_robot_config
from drake_director.app.in_process import InProcessSystem
from walking_helpers import footstep_message, sole_poses


def _session(controller_process: bool) -> tuple[list[np.ndarray], list[tuple]]:
    """Stand, reach, close a gripper, stop the reach, then take two steps:
    the plant's state every 0.1 s and every plan status published."""
    run = InProcessSystem.sim_only(scenario="empty", base="floating", controller_process=controller_process)
    states = []

    def advance(seconds: float) -> None:
        for _ in range(int(round(seconds / 0.1))):
            run.advance(0.1)
            states.append(run.sim.plant.GetPositionsAndVelocities(run.plant_context()).copy())

    advance(0.5)
    run.send_plan(1, ["l_arm_shz", "l_arm_shx"], [0.0, 1.0], [run.joints_now(["l_arm_shz", "l_arm_shx"]),
                                                               [-0.1, -0.4]])
    advance(0.5)
    run.gripper("right", True)
    run.stop()
    advance(0.5)
    soles = sole_poses(run)
    x0 = soles["left"].translation()[0]
    steps = [(side, [x0 + 0.1, soles[side].translation()[1], 0.0], 0.0) for side in ("left", "right")]
    run.publish_plan(footstep_message(2, steps))
    advance(5.0)
    statuses = [(m.utime, m.plan_id, m.status, m.progress, m.plan_type, m.reason, m.reason_code, m.controller_ok)
                for m in run.messages.plan_status.messages]
    assert run.messages.plan_status.last.status == plan_status_t.SUCCEEDED, run.messages.plan_status.last.reason
    assert run.sim.controller.status.plan_id == 2
    run.sim.controller.close()
    return states, statuses


@pytest.mark.parametrize("delay", [0.001, pytest.param(0.0, marks=pytest.mark.long)])  # 0: not the robot's
def test_its_own_process_moves_the_robot_as_in_the_sims(delay, monkeypatch):
    """With the control delay (the robot's default) the sim collects each
    tick's torques a plant step later; with none it waits for them."""
    load = builder.load_robot_config

    def with_delay(path):
        robot = load(path)
        assert robot.balance.control_delay == 0.001
        return dataclasses.replace(robot, balance=dataclasses.replace(robot.balance, control_delay=delay))

    monkeypatch.setattr(builder, "load_robot_config", with_delay)
    inline_states, inline_statuses = _session(False)
    states, statuses = _session(True)
    assert len(states) == len(inline_states) == 65
    # Rounding only: two runs in one process differ by as much (1e-12 once
    # the walk's QPs reach proxqp, whose sums depend on memory alignment).
    for k, (x, x_inline) in enumerate(zip(states, inline_states)):
        assert np.max(np.abs(x - x_inline)) < 1e-9, f"the state differs at {0.1 * (k + 1):.1f} s"
    assert statuses == inline_statuses
    # The session did what it says: a stopped reach and a finished walk.
    kinds = [s[2] for s in statuses]
    assert plan_status_t.STOPPED in kinds and kinds[-1] == plan_status_t.SUCCEEDED


def test_it_answers_for_the_controller_and_ends_with_the_sim():
    run = InProcessSystem.sim_only(scenario="empty", base="floating")
    controller = run.sim.controller
    controller.wait_until_started()
    assert controller.timings()["calls"] == 0
    run.advance(0.2)
    assert controller.core is None
    timings = controller.timings()
    assert len(timings["tick_ms"]) == 100 and timings["calls"] == 100  # t = 0 to 0.198 s
    assert controller.status.controller_ok
    process = controller.process
    assert process.poll() is None
    controller.close()
    assert process.poll() == 0
    with pytest.raises(RuntimeError, match="was closed; build the sim again"):
        run.advance(0.01)


def test_a_controller_that_cannot_start_says_why():
    run = InProcessSystem.sim_only(scenario="empty", base="floating", controller_process=False)
    process = ControllerProcess(load_robot_config(run.scenario.robot_path()), run.sim.joints, None,
                                solver="no_such_solver")
    with pytest.raises(RuntimeError, match="did not start: .*no_such_solver"):
        process.tick(0.0, np.zeros(run.sim.joints.num_positions + run.sim.joints.num_velocities))
    process.close()


def test_anything_but_a_command_is_refused_before_it_reaches_the_process():
    run = InProcessSystem.sim_only(scenario="empty", base="floating")
    with pytest.raises(TypeError, match="not a controller command: 'dance'; expected one of JointTrajectoryCommand"):
        run.sim.controller.receive("dance")
    run.sim.controller.close()


def test_state_and_torques_over_the_connection_match_the_shared_block():
    """The way the state travels where the machine's stores are not seen in
    order gives the same torques as the shared block, and as the controller
    in this process."""
    run = InProcessSystem.sim_only(scenario="empty", base="floating", controller_process=False)
    run.advance(0.2)
    robot = load_robot_config(run.scenario.robot_path())
    x = run.sim.plant.GetPositionsAndVelocities(run.plant_context(), run.sim.robot_instance)
    shared, piped = (ControllerProcess(robot, run.sim.joints, None, shared_state=s) for s in (True, False))
    here = BalanceController(robot, run.sim.joints, None)
    for k in range(50):
        x_k = x.copy()
        x_k[-1] += 0.01 * k  # a moving state, so each tick's answer differs
        tau = here.tick(0.002 * k, x_k).copy()
        assert np.any(tau != 0.0)
        np.testing.assert_allclose(shared.tick(0.002 * k, x_k), tau, rtol=0, atol=1e-9)
        np.testing.assert_allclose(piped.tick(0.002 * k, x_k), tau, rtol=0, atol=1e-9)
    shared.close()
    piped.close()


def test_a_control_delay_of_a_whole_period_or_more_is_refused():
    with pytest.raises(Exception, match="control_delay.*outside \\[0, control_period"):
        BalanceSettings(control_delay=0.002).validate()
