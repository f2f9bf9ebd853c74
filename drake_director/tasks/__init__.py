"""The task library: the steps operator task sequences are made of, by concept.

Each task is a dataclass: its fields are the parameters the task panel
shows, and any of them may be ``Param("name")`` to read the sequence's
parameter at run time. Tasks reach the robot, the planner and the world
through ``ctx.app`` (see drake_director.core.app) and hand each other
plans, fits and hints through ``ctx.store`` (core.task_context.TaskStore).
Planning and fitting run off the task loop's thread, so nothing blocks.

- flow: UserPrompt, Delay, WaitFor, SetParameter, RunSequence
- perception: FitAffordance (and place_fit, which the UI uses too)
- stages: fit_walk_refit, let_go, stand, add_stage_params (what the manipulation
  sequences share)
- planning: PlanReach, PlanRetract, PlanPush (a hand pushing with a force limit), PlanLookAt, PlanPosture,
  PlanFootsteps, PlanPassage (footsteps through a door's frame, the body clear of it)
- turning: PlanTurn, FinishTurn (a wheel, handle or lever about its axis), FollowTurn (the
  affordance moved as the turn moved the object), TurnInGrasps
  (a turn longer than one grasp reaches: the regrasp cycle)
- execution: ApprovePlan, CommitPlan, WaitForExecution, approve_and_execute, PlanApproveCommit
  (planned again and approved again when the robot moved while it was approved)
- locomotion: CrossSurfaces (rounds of fit, plan a few steps, approve, walk)
- holding: HoldInHand (the object's pose in the grasp), FollowHand (the affordance where the
  hand carried it), CheckCarried (the held object at a frame: a plug seated)
- robot: Gripper, StopRobot
- teleop: PlanTeleopGoal (a hand's teleop goal where the operator puts it, the whole-body IK's
  solution the plan), TeleopTurn (a turn in teleop steps and grasps: feature set 1)
"""

from drake_director.tasks.execution import (ApprovePlan, CommitPlan, PlanApproveCommit, WaitForExecution,
                                            approve_and_execute, planned_and_executed)
from drake_director.tasks.locomotion import CrossSurfaces
from drake_director.tasks.flow import Delay, RunSequence, SetParameter, UserPrompt, WaitFor
from drake_director.tasks.holding import CheckCarried, FollowHand, HoldInHand
from drake_director.tasks.perception import FitAffordance, place_fit
from drake_director.tasks.stages import add_stage_params, fit_walk_refit, let_go, stage_macros, stand
from drake_director.tasks.planning import (PUSH_HANDS, ChoosePushHand, PlanFootsteps, PlanLookAt, PlanPassage, PlanPosture, PlanPush,
                                          PlanReach, PlanRetract)
from drake_director.tasks.robot import Gripper, StopRobot
from drake_director.tasks.teleop import PlanTeleopGoal, TeleopTurn
from drake_director.tasks.turning import FinishTurn, FollowTurn, PlanTurn, TurnInGrasps

__all__ = ["PUSH_HANDS", "ApprovePlan", "CheckCarried", "ChoosePushHand", "CommitPlan", "CrossSurfaces", "Delay",
           "FinishTurn", "FitAffordance", "FollowHand", "FollowTurn", "Gripper", "HoldInHand", "PlanApproveCommit",
           "PlanFootsteps", "PlanLookAt", "PlanPassage", "PlanPosture", "PlanPush", "PlanReach", "PlanRetract",
           "PlanTeleopGoal", "TeleopTurn", "PlanTurn", "RunSequence", "SetParameter", "StopRobot", "TurnInGrasps",
           "UserPrompt", "WaitFor", "WaitForExecution", "add_stage_params", "approve_and_execute", "fit_walk_refit",
           "let_go", "place_fit", "planned_and_executed", "stage_macros", "stand"]
