"""What a headless run of a locomotion course needs of the simulated world
(app/headless_run.RunSupport): gauges read from the sim's ground truth,
never from the fits. ``at goal`` is 1 while the robot stands at the
course's goal (course_truth.course_outcome), ``touches`` counts the 0.1 s
samples in which a body other than the feet touched the course or the
ground. The sequences give it (task_sequences/terrain.py, stairs.py,
egress.py: make_run_support); the task experiment scores its trials with
``CourseWatch.outcome``.
"""

from __future__ import annotations

from drake_director.app.headless_run import Gauge, HeadlessRun, RunSupport
from drake_director.experiments.course_truth import Contact, CourseOutcome, course_contacts, course_outcome
from drake_director.experiments.courses import COURSES, CourseName


class CourseWatch:
    """Watches one run of a course: the contacts it saw, and its outcome."""

    def __init__(self, task: CourseName):
        if task not in COURSES:
            raise ValueError(f"no course '{task}'; courses are {', '.join(COURSES)}")
        self.task = task
        self.touched: set[Contact] = set()
        self.touch_samples = 0

    def _has_course(self, run: HeadlessRun) -> bool:
        plant = run.system.sim.plant
        return plant.HasModelInstanceNamed({"terrain": "terrain", "stairs": "stairs", "egress": "vehicle"}[self.task])

    def at_goal(self, run: HeadlessRun) -> float | None:
        if not self._has_course(run):
            return None
        return 1.0 if self.outcome(run).success else 0.0

    def touches(self, run: HeadlessRun) -> float | None:
        if not self._has_course(run):
            return None
        robot = run.system.sim.robot
        feet = {foot.link for foot in robot.feet.values()}
        bad = {c for c in course_contacts(run.system.sim.plant, run.plant_context(), robot) if c.robot_body not in feet}
        if bad:
            self.touched |= bad
            self.touch_samples += 1
        return float(self.touch_samples)

    def outcome(self, run: HeadlessRun) -> CourseOutcome:
        """Whether the robot stands at the goal, touching nothing but with its
        feet all run long (as far as the samples saw)."""
        return course_outcome(self.task, run.system.sim.plant, run.plant_context(), robot=run.system.sim.robot,
                              touched=self.touched)

    def support(self) -> RunSupport:
        return RunSupport(gauges=[Gauge("at goal", "", self.at_goal), Gauge("touches", "samples", self.touches)])


def course_run_support(task: CourseName) -> RunSupport:
    """The gauges of a run of ``task``'s course (a fresh watch)."""
    return CourseWatch(task).support()


__all__ = ["CourseWatch", "course_run_support"]
