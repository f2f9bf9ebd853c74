"""The robot screens every message on its command channels before a
controller sees it: plans must be of this session of the robot, fresh,
new and within bounds; whatever is refused is counted per channel and
reported for the plan it names."""

from __future__ import annotations

import pytest

from drake_director.comms.fuzzing import storm
from drake_director.comms.lcmtypes import joint_trajectory_t, plan_status_t, robot_stop_t
from drake_director.comms.refusals import Refusals
from drake_director.config.robot_config import Channels
from drake_director.control.command_screen import CommandBounds, CommandScreen
from drake_director.control.commands import FootstepCommand, JointTrajectoryCommand, StopCommand
from walking_helpers import footstep_message

SESSION = 4242
CHANNELS = Channels()


class Screen:
    def __init__(self, **bounds):
        self.refusals = Refusals()
        self.reports: list[tuple[int, str, int]] = []
        self.screen = CommandScreen(CHANNELS, SESSION, self.refusals, lambda *r: self.reports.append(r),
                                    CommandBounds(**bounds))
        self.screen.now = 100.0

    def plan(self, plan_id=1, *, session=SESSION, planned_at=99.0, knots=2, duration=2.0):
        msg = joint_trajectory_t()
        msg.plan_id, msg.session_id, msg.state_utime = plan_id, session, int(planned_at * 1e6)
        msg.num_joints, msg.joint_name = 1, ["neck_ay"]
        msg.num_knots = knots
        msg.times = [duration * k / max(1, knots - 1) for k in range(knots)]
        msg.positions = [[0.0] for _ in range(knots)]
        return self.screen.screen(CHANNELS.plan, msg.encode())

    def last_report(self):
        return self.reports[-1]


def test_a_fresh_plan_of_this_session_passes_typed():
    s = Screen()
    command = s.plan(7)
    assert isinstance(command, JointTrajectoryCommand) and command.plan_id == 7
    assert s.refusals.count() == 0 and not s.reports


@pytest.mark.parametrize("case, reason", [
    (dict(session=1), "planned in another session of the robot"),
    (dict(planned_at=100.0 - 121.0), "s old"),
    (dict(planned_at=101.0), "in the robot's future"),
])
def test_stale_plans_are_refused_and_reported_for_their_plan(case, reason):
    s = Screen()
    assert s.plan(8, **case) is None
    plan_id, why, code = s.last_report()
    assert (plan_id, code) == (8, plan_status_t.REASON_STALE) and reason in why
    assert s.refusals.count(CHANNELS.plan) == 1 and reason in s.refusals.snapshot()[0].last_reason


def test_a_plan_id_is_taken_once_so_a_replay_never_moves_the_robot():
    s = Screen()
    assert s.plan(9) is not None
    assert s.plan(9) is None
    assert s.last_report()[0] == 9 and "received before" in s.last_report()[1]


def test_the_max_plan_age_is_configurable():
    s = Screen(max_plan_age=5.0)
    assert s.plan(10, planned_at=94.0) is None
    assert s.plan(11, planned_at=96.0) is not None


@pytest.mark.parametrize("case, reason", [
    (dict(knots=6), "6 knots; a plan has 1 to 5"),
    (dict(duration=700.0), "lasts 700.0 s"),
])
def test_plans_past_the_bounds_are_refused(case, reason):
    s = Screen(max_knots=5)
    assert s.plan(12, **case) is None
    assert s.last_report()[2] == plan_status_t.REASON_OUT_OF_BOUNDS and reason in s.last_report()[1]


def test_footsteps_are_bounded_in_count_and_durations():
    s = Screen(max_steps=2)
    def send(plan_id, steps, **timing):
        msg = footstep_message(plan_id, steps, **timing)
        msg.session_id, msg.state_utime = SESSION, 99_000_000
        return s.screen.screen(CHANNELS.footsteps, msg.encode())
    step = ("left", [0.2, 0.1, 0.0], 0.0)
    assert isinstance(send(1, [step]), FootstepCommand)
    assert send(2, [step] * 3) is None and "3 steps" in s.last_report()[1]
    assert send(3, [step], step_duration=12.0) is None
    assert "step 0: step duration 12 s is above 10 s" in s.last_report()[1]
    assert send(4, [step], transfer=11.0) is None and "transfer duration 11 s" in s.last_report()[1]
    assert isinstance(send(5, [step], step_duration=0.05), FootstepCommand)  # the robot's own limits judge that


def test_stops_always_pass_with_their_id():
    s = Screen()
    stop = robot_stop_t()
    stop.stop_id, stop.reason = 5, "operator"
    assert s.screen.screen(CHANNELS.stop, stop.encode()) == StopCommand("operator", 5)


def test_a_storm_of_malformed_plans_is_refused_and_counted_never_raised():
    s = Screen()
    valid = joint_trajectory_t()
    valid.plan_id, valid.session_id, valid.state_utime = 1, SESSION, 99_000_000
    valid.num_joints, valid.joint_name, valid.num_knots = 1, ["neck_ay"], 2
    valid.times, valid.positions = [0.0, 1.0], [[0.0], [0.0]]
    passed = [c for data in storm(valid, 1000, seed=3) if (c := s.screen.screen(CHANNELS.plan, data)) is not None]
    assert s.refusals.count(CHANNELS.plan) == 1000 - len(passed)
    assert s.refusals.count(CHANNELS.plan) > 900
    assert all(isinstance(c, JointTrajectoryCommand) for c in passed)
