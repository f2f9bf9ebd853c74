"""Collision-aware reaching: keep a minimum distance from the world and itself.

The planner's world is the scenario geometry it is given plus boxes (the
affordances, once they exist). A reach becomes a chain of IK knots: every
knot keeps the minimum distance; the hand of the middle knots is pulled
toward the straight line to the goal by a cost rather than held on it, so
the path bends around obstacles; only the last knot must reach the goal.
The trajectory through the knots is then checked densely and refined where
it would cut a corner.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.geometry import Box, CollisionFilterDeclaration, GeometrySet
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, CoulombFriction
from pydrake.solvers import SnoptSolver
from pydrake.systems.framework import DiagramBuilder
from pydrake.trajectories import PiecewisePolynomial

from drake_director.planning.joint_plans import JointPlan
from drake_director.config.robot_config import RobotConfig
from drake_director.robot.plant import add_robot


@dataclass
class BoxObstacle:
    name: str
    X_WB: RigidTransform
    size: tuple[float, float, float]


class CollisionReach:
    def __init__(self, robot: RobotConfig, obstacles: list[BoxObstacle], *, min_distance: float = 0.03):
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
        self.instance = add_robot(plant, robot)
        for ob in obstacles:
            plant.RegisterCollisionGeometry(plant.world_body(), ob.X_WB, Box(*ob.size), ob.name,
                                            CoulombFriction(1.0, 1.0))
        plant.Finalize()
        # The feet stand on the ground and the sole points are on it: they
        # are not obstacles to reaching, so they do not take part.
        soles = GeometrySet()
        for foot in robot.feet.values():
            for gid in plant.GetCollisionGeometriesForBody(plant.GetBodyByName(foot.link)):
                soles.Add(gid)
        scene_graph.collision_filter_manager().Apply(
            CollisionFilterDeclaration().ExcludeWithin(soles))
        if not robot.floating_base:
            # A base fixed to the world stands where it is welded (an arm on
            # its table): it cannot move off what it stands on, so no
            # obstacle counts against it.
            base = GeometrySet(plant.GetCollisionGeometriesForBody(plant.GetBodyByName(robot.base_link)))
            world = GeometrySet(plant.GetCollisionGeometriesForBody(plant.world_body()))
            scene_graph.collision_filter_manager().Apply(CollisionFilterDeclaration().ExcludeBetween(base, world))
        self.diagram = builder.Build()
        self.context = self.diagram.CreateDefaultContext()
        self.plant = plant
        self.plant_context = plant.GetMyMutableContextFromRoot(self.context)
        self.robot = robot
        self.min_distance = min_distance
        self._solver = SnoptSolver()

    def distance(self, q: np.ndarray) -> float:
        """The smallest signed distance between any two unfiltered geometries."""
        return self.closest(q)[0]

    def closest(self, q: np.ndarray, max_distance: float = 1.0,
                involving: frozenset[str] | None = None) -> tuple[float, str]:
        """The smallest signed distance between any two unfiltered geometries
        (inf beyond ``max_distance``; with ``involving``, only pairs with one
        of those bodies) and the bodies it is between ("a|b")."""
        self.plant.SetPositions(self.plant_context, q)
        query = self.plant.get_geometry_query_input_port().Eval(self.plant_context)
        inspector = query.inspector()

        def bodies(pair) -> list[str]:
            return [self.plant.GetBodyFromFrameId(inspector.GetFrameId(g)).name() for g in (pair.id_A, pair.id_B)]

        pairs = [(p.distance, bodies(p)) for p in query.ComputeSignedDistancePairwiseClosestPoints(max_distance)]
        if involving is not None:
            pairs = [(d, names) for d, names in pairs if involving.intersection(names)]
        if not pairs:
            return np.inf, ""
        distance, names = min(pairs, key=lambda p: p[0])
        return float(distance), "|".join(names)

    def arm_bodies(self, side: str) -> frozenset[str]:
        """The bodies the arm of ``side`` moves (its links, the hand and its fingers)."""
        joints = [self.plant.GetJointByName(n).index() for n in self.robot.arm_joints(side)]
        return frozenset(self.plant.get_body(b).name() for b in self.plant.GetBodiesKinematicallyAffectedBy(joints))

    def _knot(self, seed, lock, hand_frame, target, goal_rotation, exact: bool, angle_tolerance: float = 0.05):
        plant = self.plant
        ik = InverseKinematics(plant, self.plant_context, with_joint_limits=True)
        q = ik.q()
        prog = ik.get_mutable_prog()
        for i in lock:
            prog.AddBoundingBoxConstraint(seed[i], seed[i], q[i])
        G = plant.GetFrameByName(hand_frame)
        # Knots keep a margin more, so the trajectory between them has slack.
        ik.AddMinimumDistanceLowerBoundConstraint(self.min_distance + 0.01, 0.05)
        if exact:
            ik.AddPositionConstraint(G, np.zeros(3), plant.world_frame(), target - 0.0025, target + 0.0025)
            ik.AddOrientationConstraint(G, RotationMatrix(), plant.world_frame(), goal_rotation, angle_tolerance)
        else:
            ik.AddPositionCost(G, np.zeros(3), plant.world_frame(), target, 10.0 * np.eye(3))
        prog.AddQuadraticErrorCost(np.eye(len(seed)), seed, q)
        prog.SetInitialGuess(q, seed)
        result = self._solver.Solve(prog)
        return result.GetSolution(q), result.is_success()

    def reach(self, q_now: np.ndarray, side: str, X_goal: RigidTransform, *, knots: int = 10,
              duration: float = 4.0, samples: int = 200, angle_tolerance: float = 0.05) -> tuple[JointPlan, float]:
        """An arm-only reach around the obstacles; returns the plan and the
        smallest distance found when checking it densely (the last knot's
        hand within ``angle_tolerance`` [rad] of the goal's orientation)."""
        plant = self.plant
        robot = self.robot
        arm = robot.arm_joints(side)
        arm_q = [plant.GetJointByName(n).position_start() for n in arm]
        q_now = np.array(q_now, dtype=float)
        q_now[:4] /= np.linalg.norm(q_now[:4])
        q_now = np.clip(q_now, plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits())
        lock = [i for i in range(plant.num_positions()) if i not in arm_q]
        frame = robot.hands[side].grasp_frame
        plant.SetPositions(self.plant_context, q_now)
        p0 = plant.GetFrameByName(frame).CalcPoseInWorld(self.plant_context).translation()
        path = [q_now]
        feasible = True
        for k in range(1, knots + 1):
            s = k / knots
            target = (1 - s) * p0 + s * X_goal.translation()
            q, ok = self._knot(path[-1], lock, frame, target, X_goal.rotation(), exact=(k == knots),
                               angle_tolerance=angle_tolerance)
            feasible &= ok
            path.append(q)
        for _ in range(10):  # refine the segments that cut a corner
            trajectory, times, bad = self._check(path, arm_q, duration, samples)
            if not bad:
                break
            for k in reversed(bad):
                seed = (path[k] + path[k + 1]) / 2
                seed[:4] /= np.linalg.norm(seed[:4])
                plant.SetPositions(self.plant_context, path[k])
                pa = plant.GetFrameByName(frame).CalcPoseInWorld(self.plant_context).translation()
                plant.SetPositions(self.plant_context, path[k + 1])
                pb = plant.GetFrameByName(frame).CalcPoseInWorld(self.plant_context).translation()
                q, ok = self._knot(seed, lock, frame, (pa + pb) / 2, X_goal.rotation(), exact=False)
                feasible &= ok
                path.insert(k + 1, q)
        trajectory, times, bad = self._check(path, arm_q, duration, samples)
        worst = self._worst
        qs = np.array([p[arm_q] for p in path])
        plan = JointPlan(list(arm), times, qs)
        plan.collision_free = feasible and not bad
        return plan, worst

    def _check(self, path, arm_q, duration, samples):
        """The trajectory through the knots, its knot times, and the segments
        where a densely sampled configuration comes closer than the minimum."""
        qs = np.array([p[arm_q] for p in path])
        times = np.linspace(0.0, duration, len(qs))
        trajectory = PiecewisePolynomial.CubicShapePreserving(times, qs.T, True)
        full = path[0].copy()
        bad = set()
        self._worst = np.inf
        for t in np.linspace(0.0, duration, samples):
            full[arm_q] = trajectory.value(t).ravel()
            d = self.distance(full)
            self._worst = min(self._worst, d)
            if d < self.min_distance - 1e-3:
                bad.add(min(int(np.searchsorted(times, t, side="right")) - 1, len(times) - 2))
        return trajectory, times, sorted(bad)
