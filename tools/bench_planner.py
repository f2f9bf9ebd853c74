#!/usr/bin/env python3
"""Benchmark: the planner's solves, medians and p95 over a fixed set of goals.

- whole-body reach IK: 50 random reachable hand poses (from forward
  kinematics of random arm postures), feet fixed, balance on, from the
  nominal posture; reports the success rate too;
- reach trajectory: 10 reach plans (5 knots of IK each);
- a 10-step footstep plan (2.6 m forward);
- interactive drag: 200 ghost updates while a hand goal moves 30 cm;
- a collision-aware reach around a box that blocks the straight path;
- footsteps on support surfaces: across a DRC terrain field (4 x 3 cells,
  tilts up to 15 degrees, ground to ground) and up a 4-rise stair flight,
  10 random courses each (tests/surface_courses.py).
Prints one JSON object as its last line.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from pydrake.math import RigidTransform  # noqa: E402

from drake_director.planning.constraints import HandGoal, IkRequest  # noqa: E402
from drake_director.planning.collision import BoxObstacle, CollisionReach  # noqa: E402
from drake_director.planning.drag import ArmDrag  # noqa: E402
from drake_director.planning.footsteps import plan_footsteps  # noqa: E402
from drake_director.planning.surface_footsteps import plan_on_surfaces, sole_points_in_sole_frames  # noqa: E402
from drake_director.planning.ik import IkSolver  # noqa: E402
from drake_director.planning.joint_plans import JointPlanner  # noqa: E402
from drake_director.config.robot_config import load_robot_config  # noqa: E402
from drake_director.config.scenario import load_scenario  # noqa: E402
from drake_director.sim.builder import build_sim  # noqa: E402
from ik_helpers import random_reachable_pose  # noqa: E402
from surface_courses import placed_at, stair_flight, terrain_field  # noqa: E402


def main() -> int:
    robot = load_robot_config(ROOT / "models" / "atlas" / "robot.yaml")
    ik = IkSolver(robot)
    sim = build_sim(load_scenario("empty"), None, control="limp")
    q0 = sim.plant.GetDefaultPositions(sim.robot_instance)
    rng = np.random.default_rng(2026)
    ik_ms, ok = [], 0
    for k in range(50):
        side = ("left", "right")[k % 2]
        X = random_reachable_pose(ik, q0, side, rng)
        start = time.perf_counter()
        result = ik.solve(IkRequest(q_seed=q0, hands={side: HandGoal("pose", X, 0.005, 0.02)}))
        ik_ms.append(1e3 * (time.perf_counter() - start))
        ok += result.feasible
    servo = {j for hand in robot.hands.values() for j in hand.gripper_joints}
    planner = JointPlanner(ik, exclude=servo)
    reach_s = []
    for k in range(10):
        side = ("left", "right")[k % 2]
        X = random_reachable_pose(ik, q0, side, rng)
        start = time.perf_counter()
        planner.reach(q0, side, X)
        reach_s.append(time.perf_counter() - start)
    # A 10-step plan: 2.6 m forward in 9 steps of at most 0.3 m, then squaring up.
    plant, ctx = sim.plant, sim.plant.CreateDefaultContext()
    soles = {side: plant.GetFrameByName(f.sole_frame).CalcPoseInWorld(ctx) for side, f in robot.feet.items()}
    mid = (soles["left"].translation() + soles["right"].translation())[:2] / 2
    foot_ms = []
    for _ in range(20):
        start = time.perf_counter()
        steps = plan_footsteps(soles, mid + [2.6, 0.0], 0.0, robot.balance.steps)
        foot_ms.append(1e3 * (time.perf_counter() - start))
    assert len(steps) == 10, len(steps)
    # Interactive drag: 200 updates of a goal moving 30 cm.
    drag = ArmDrag(ik, "left")
    q = q0.copy()
    X0 = ik.frame_pose(q0, "l_grasp")
    drag_ms = []
    for k in range(1, 201):
        goal = RigidTransform(X0.rotation(), X0.translation() + (k / 200) * np.array([0.3, 0.0, 0.2]))
        start = time.perf_counter()
        q, _ = drag.update(q, goal)
        drag_ms.append(1e3 * (time.perf_counter() - start))
    # Collision-aware reach around a box in the way (3 runs).
    X0 = ik.frame_pose(q0, "l_grasp")
    box = BoxObstacle("box", RigidTransform(X0.translation() + [0.22, 0.0, 0.1]), (0.1, 0.3, 0.1))
    goal = RigidTransform(X0.rotation(), X0.translation() + [0.3, 0.0, 0.35])
    collision = CollisionReach(robot, [box])
    collision_s = []
    for _ in range(3):
        start = time.perf_counter()
        plan, _ = collision.reach(q0, "left", goal)
        collision_s.append(time.perf_counter() - start)
        assert plan.collision_free
    # Footsteps on support surfaces: 10 terrain fields and 10 stair flights, from the standing stance.
    sole = sole_points_in_sole_frames(plant, ctx, robot.feet)
    surface_s = {}
    for name, make in (("terrain", terrain_field), ("stairs", stair_flight)):
        surface_s[name] = []
        for seed in range(10):
            course = placed_at(make(np.random.default_rng(seed)), soles)
            start = time.perf_counter()
            steps, _ = plan_on_surfaces(soles, course.tops, course.goal_xy, course.goal_yaw, robot.balance.steps,
                                        sole, ground_z=course.ground_z)
            surface_s[name].append(time.perf_counter() - start)
            assert len(steps) >= 8, (name, seed, len(steps))
    out = {
        "ik_median_ms": round(float(np.median(ik_ms)), 2),
        "ik_p95_ms": round(float(np.percentile(ik_ms, 95)), 2),
        "ik_success_rate": ok / 50,
        "reach_plan_median_s": round(float(np.median(reach_s)), 3),
        "reach_plan_p95_s": round(float(np.percentile(reach_s, 95)), 3),
        "drag_update_median_ms": round(float(np.median(drag_ms)), 3),
        "collision_reach_median_s": round(float(np.median(collision_s)), 3),
        "footstep_plan_median_ms": round(float(np.median(foot_ms)), 3),
        "terrain_footsteps_median_s": round(float(np.median(surface_s["terrain"])), 3),
        "stairs_footsteps_median_s": round(float(np.median(surface_s["stairs"])), 3),
    }
    print(f"IK median {out['ik_median_ms']} ms (p95 {out['ik_p95_ms']}), success {out['ik_success_rate']:.0%}; "
          f"reach plan median {out['reach_plan_median_s']} s")
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
