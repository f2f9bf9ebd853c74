"""The balance controller's modes, tick by tick: which mode it is in, what it
reports and with which reason code, after each command or change of state.

Most of these tick the controller by itself on made-up states (a robot whose
joints never move, one lying on its side), with typed commands and no LCM;
the landing after a stop needs the sim.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from drake_director.comms.lcmtypes import plan_status_t
from drake_director.config.robot_config import RobotConfig, load_robot_config
from drake_director.control.commands import JointTrajectoryCommand, LoadChange, StopCommand
from drake_director.control.controller import BalanceController
from drake_director.control.modes import Fallen, Landing, Standing, TrackingPlan, Walking
from drake_director.robot.joint_map import JointMap
from drake_director.app.in_process import InProcessSystem
from lcm_helpers import assert_plan_status
from walking_helpers import footstep_message, sole_poses

ARM = ("l_arm_shz", "l_arm_shx", "l_arm_ely", "l_arm_elx")
ARM_GOAL = [-0.1, -0.5, 1.0, 1.0]
PERIOD = 0.002


@dataclass(frozen=True)
class StandingRobot:
    """What a controller needs to be built and ticked on a standing robot."""

    robot: RobotConfig
    joints: JointMap
    x: np.ndarray
    q_arm: np.ndarray


@pytest.fixture(scope="module")
def standing() -> StandingRobot:
    run = InProcessSystem.sim_only(scenario="empty", base="floating", controller_process=False)
    run.advance(0.2)
    x = run.sim.plant.GetPositionsAndVelocities(run.plant_context(), run.sim.robot_instance).copy()
    return StandingRobot(load_robot_config(run.scenario.robot_path()), run.sim.joints, x, run.joints_now(ARM))


class Bench:
    """A controller of its own, ticked by hand on the standing robot's state,
    which stays as it is unless a tick is given another."""

    def __init__(self, standing: StandingRobot):
        self.x, self.q_arm, self.t = standing.x, standing.q_arm, 0.0
        self.sent: list[plan_status_t] = []
        self.controller = BalanceController(standing.robot, standing.joints,
                                            lambda _, data: self.sent.append(plan_status_t.decode(data)))

    def tick(self, seconds: float = PERIOD, x: np.ndarray | None = None) -> None:
        for _ in range(max(1, int(round(seconds / PERIOD)))):
            self.controller.tick(self.t, self.x if x is None else x)
            self.t += PERIOD

    def tick_torques(self, x: np.ndarray) -> np.ndarray:
        """One tick on state ``x``: the torques it answers."""
        tau = self.controller.tick(self.t, x).copy()
        self.t += PERIOD
        return tau

    def arm_plan(self, plan_id: int, duration: float = 0.5) -> JointTrajectoryCommand:
        return JointTrajectoryCommand(plan_id, ARM, np.array([0.0, duration]), np.array([self.q_arm, ARM_GOAL]))

    @property
    def mode(self):
        return self.controller.mode

    @property
    def last(self) -> plan_status_t:
        return self.sent[-1]

    def lying(self) -> np.ndarray:
        """The same posture turned on its side about the base: the base no
        higher than the feet."""
        x = self.x.copy()
        x[:4] = [np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0, 0.0]
        return x


@pytest.fixture
def bench(standing) -> Bench:
    return Bench(standing)


def assert_report(bench: Bench, plan_id: int, status: int, code: int, reason: str = "") -> None:
    last = bench.last
    assert (last.plan_id, last.status, last.reason_code) == (plan_id, status, code), last.reason
    assert reason in last.reason


def test_a_joint_plan_whose_joints_never_move_fails_short_of_its_posture_and_holds_them(bench):
    bench.tick()
    assert isinstance(bench.mode, Standing) and bench.mode.held is None
    assert bench.controller.references is bench.mode.refs
    bench.controller.receive(bench.arm_plan(1))
    bench.tick()
    assert isinstance(bench.mode, TrackingPlan) and bench.mode.plan_id == 1
    assert_report(bench, 1, plan_status_t.EXECUTING, plan_status_t.REASON_NONE)
    bench.controller.receive(bench.arm_plan(2))
    bench.tick()
    assert isinstance(bench.mode, TrackingPlan) and bench.mode.plan_id == 1
    assert_report(bench, 2, plan_status_t.FAILED, plan_status_t.REASON_BUSY, "the robot is executing plan 1")
    bench.tick(0.5 + 1.9)  # the plan's end, and nearly all of the grace after it
    assert isinstance(bench.mode, TrackingPlan)
    bench.tick(0.2)
    assert_report(bench, 1, plan_status_t.FAILED, plan_status_t.REASON_SHORT_OF_POSTURE,
                  "did not reach the final posture")
    mode = bench.mode
    assert isinstance(mode, Standing) and len(mode.held) == len(ARM)  # its joints hold where it ended,
    np.testing.assert_allclose(mode.refs.q_posture[mode.held], ARM_GOAL)
    limit = bench.controller.robot.balance.plan_posture_bias_limit
    assert np.max(np.abs(mode.refs.posture_bias[mode.held])) == pytest.approx(limit)  # pushing as hard as it may
    bench.controller.receive(LoadChange())
    bench.tick()
    assert np.max(np.abs(mode.refs.posture_bias[mode.held])) < 0.01 * limit  # a gripper moved: from zero again
    bench.controller.receive(StopCommand("operator"))
    bench.tick()
    assert isinstance(bench.mode, Standing) and bench.mode.held is None
    assert_report(bench, -1, plan_status_t.STOPPED, plan_status_t.REASON_NONE, "operator")


def test_a_fall_fails_the_plan_then_plans_are_refused_until_the_robot_is_back_up(bench):
    bench.tick()
    bench.controller.receive(bench.arm_plan(3, duration=2.0))
    bench.tick(0.1)
    assert isinstance(bench.mode, TrackingPlan)
    bench.tick(0.04, x=bench.lying())
    assert isinstance(bench.mode, Fallen)
    fell = next(m for m in bench.sent if m.reason_code == plan_status_t.REASON_FELL)
    assert (fell.plan_id, fell.status, fell.controller_ok) == (3, plan_status_t.FAILED, False)
    assert "the robot fell" in fell.reason
    bench.controller.receive(bench.arm_plan(4))
    bench.tick(x=bench.lying())
    assert_report(bench, 4, plan_status_t.FAILED, plan_status_t.REASON_FELL, "the robot has fallen")
    bench.controller.receive(StopCommand())
    bench.tick(x=bench.lying())
    assert isinstance(bench.mode, Fallen)  # a stop does not stand it up
    assert_report(bench, -1, plan_status_t.STOPPED, plan_status_t.REASON_NONE, "stop command")
    bench.tick(0.04)  # back up
    assert isinstance(bench.mode, Standing) and not isinstance(bench.mode, Fallen)
    assert bench.controller.status.controller_ok
    bench.controller.receive(bench.arm_plan(5))
    bench.tick()
    assert isinstance(bench.mode, TrackingPlan)
    assert_report(bench, 5, plan_status_t.EXECUTING, plan_status_t.REASON_NONE)


def test_anything_but_a_command_is_a_type_error_naming_the_commands(bench):
    with pytest.raises(TypeError, match=r"not a controller command: b'\\x00'; expected one of "
                                        r"JointTrajectoryCommand, FootstepCommand, StopCommand"):
        bench.controller.receive(b"\x00")


def test_a_stop_in_mid_swing_lands_the_foot_and_joint_plans_wait_for_it():
    run = InProcessSystem.sim_only(scenario="empty", base="floating", controller_process=False)
    run.advance(0.5)
    controller = run.sim.controller.core
    soles = sole_poses(run)
    x, yl = soles["left"].translation()[0], soles["left"].translation()[1]
    run.publish_plan(footstep_message(
        30, [("left", [x + 0.3, yl, 0.0], 0.0)], swing_height=0.1, step_duration=1.5))
    run.advance(1.1)  # mid-swing
    assert isinstance(controller.mode, Walking) and controller.mode.refs.swing
    run.stop("operator stop")
    run.advance(0.1)
    assert isinstance(controller.mode, Landing) and controller.mode.plan_id == 30
    assert_plan_status(run, 30, plan_status_t.STOPPED, "operator stop")
    names = list(ARM)
    run.send_plan(31, names, [0.0, 1.0], [run.joints_now(names), run.joints_now(names)])
    run.advance(0.1)
    assert_plan_status(run, 31, plan_status_t.FAILED, "putting a foot down after stopping plan 30")
    assert run.messages.plan_status.last.reason_code == plan_status_t.REASON_BUSY
    run.advance(2.0)
    assert type(controller.mode) is Standing  # landed: no success reported for the stopped plan
    assert_plan_status(run, 31, plan_status_t.FAILED)
    run.send_plan(32, names, [0.0, 1.0], [run.joints_now(names), run.joints_now(names)])
    run.advance(0.1)
    assert isinstance(controller.mode, TrackingPlan)
    assert_plan_status(run, 32, plan_status_t.EXECUTING)


def test_a_push_holds_the_hands_orientation_only_when_its_message_asks(bench):
    from drake_director.comms.lcmtypes import joint_trajectory_t
    from drake_director.control.command_decoding import joint_trajectory_command

    for plan_id, hold, guard in ((11, True, 0.0), (12, False, 0.0), (13, True, 0.02)):
        msg = joint_trajectory_t()
        msg.plan_id, msg.num_joints, msg.joint_name = plan_id, len(ARM), list(ARM)
        msg.num_knots, msg.times = 2, [0.0, 0.5]
        msg.positions = [list(bench.q_arm), list(bench.q_arm + [0.0, 0.0, 0.05, 0.0])]
        msg.push_side, msg.push_direction, msg.push_force = "left", [1.0, 0.0, 0.0], 40.0
        msg.push_guard, msg.push_hold_orientation = guard, hold
        bench.controller.receive(joint_trajectory_command(joint_trajectory_t.decode(msg.encode())))
        bench.tick()
        mode = bench.mode
        assert isinstance(mode, TrackingPlan) and mode.plan_id == plan_id
        # Held (a compliant push that asks): the plan's hand orientation is the QP's reference; a push
        # that does not ask leaves the wrist free, and a guarded one's arm is stiff on its plan anyway.
        assert (mode.push.R_des is not None) == (hold and guard == 0.0), (plan_id, hold, guard)
        bench.controller.receive(StopCommand("operator"))
        bench.tick(0.2)


def test_a_guarded_push_goes_on_from_a_held_load_with_the_arms_integral_action_undiluted(bench, standing):
    """A guarded move (an insertion with a plug in hand) starts from an arm
    whose integral action carries a load the model does not know: the push
    must leave that action to carry it, not share the load with hand rows
    that know nothing of it (they did, and the plug dropped 10 mm)."""
    from drake_director.comms.lcmtypes import joint_trajectory_t
    from drake_director.control.command_decoding import joint_trajectory_command

    q_hold = bench.q_arm + 0.005
    bench.controller.receive(JointTrajectoryCommand(31, ARM, np.array([0.0, 0.1]), np.array([bench.q_arm, q_hold])))
    bench.tick(0.1 + 2.2)  # the joints never move: the plan fails, its joints held with integral action built up
    assert isinstance(bench.mode, Standing) and bench.mode.held is not None
    x_hold = bench.x.copy()  # the arm where its plan put it: no error left, the integral's load still carried
    x_hold[[standing.joints.q_index[standing.joints.index[n]] for n in ARM]] = q_hold
    tau_hold = bench.tick_torques(x_hold)

    msg = joint_trajectory_t()
    msg.plan_id, msg.num_joints, msg.joint_name = 32, len(ARM), list(ARM)
    msg.num_knots, msg.times, msg.positions = 2, [0.0, 0.5], [list(q_hold), list(q_hold)]
    msg.push_side, msg.push_direction, msg.push_force, msg.push_guard = "left", [1.0, 0.0, 0.0], 40.0, 0.02
    bench.controller.receive(joint_trajectory_command(joint_trajectory_t.decode(msg.encode())))
    tau_push = bench.tick_torques(x_hold)
    assert isinstance(bench.mode, TrackingPlan) and bench.mode.plan_id == 32

    bench.controller.receive(LoadChange())  # the integral from zero: what the arm does without it
    tau_bare = bench.tick_torques(x_hold)
    arm = [standing.joints.actuated.index(n) for n in ARM]
    tau_hold, tau_push, tau_bare = tau_hold[arm], tau_push[arm], tau_bare[arm]
    carried = np.linalg.norm(tau_hold - tau_bare)
    assert carried > 1.0, carried  # the integral action carries a load worth newton-metres
    assert np.linalg.norm(tau_push - tau_hold) < 0.1 * carried, (tau_push - tau_hold, carried)
