"""Arm-only inverse kinematics for tests that need reach plans (the planning
service of a later issue does this properly, whole-body and collision-aware)."""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.solvers import Solve

from drake_director.scenario import make_package_map


class ArmIk:
    def __init__(self, robot):
        self.robot = robot
        self.plant = MultibodyPlant(0.0)
        parser = Parser(self.plant)
        parser.package_map().AddMap(make_package_map())
        parser.AddModels(robot.model_path())
        self.plant.Finalize()

    def solve(self, q_now: np.ndarray, arm: list[str], frame: str, X_WG: RigidTransform,
              q_seed: np.ndarray | None = None, angle_tol: float = 0.03) -> np.ndarray:
        """Arm joint positions putting ``frame`` at X_WG with everything else
        held at q_now (the model's full positions); raises if infeasible."""
        plant = self.plant
        q_now = np.array(q_now, dtype=float)
        q_now[:4] /= np.linalg.norm(q_now[:4])  # the base quaternion, exactly unit
        # Measured joints may sit a hair outside their limits (contact with the stops).
        q_now = np.clip(q_now, plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits())
        ik = InverseKinematics(plant, with_joint_limits=True)
        q = ik.q()
        prog = ik.get_mutable_prog()
        free = set()
        for name in arm:
            free.add(plant.GetJointByName(name).position_start())
        for i in range(plant.num_positions()):
            if i not in free:
                prog.AddBoundingBoxConstraint(q_now[i], q_now[i], q[i])
        G = plant.GetFrameByName(frame)
        p = X_WG.translation()
        ik.AddPositionConstraint(G, np.zeros(3), plant.world_frame(), p - 1e-3, p + 1e-3)
        ik.AddOrientationConstraint(G, RotationMatrix(), plant.world_frame(), X_WG.rotation(), angle_tol)
        seeds = [q_now.copy() if q_seed is None else np.asarray(q_seed, dtype=float)]
        rng = np.random.default_rng(0)
        lower, upper = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
        for _ in range(8):  # local solver: retry from random arm postures
            seed = q_now.copy()
            for i in free:
                seed[i] = rng.uniform(lower[i], upper[i])
            seeds.append(seed)
        for seed in seeds:
            prog.SetInitialGuess(q, seed)
            result = Solve(prog)
            if result.is_success():
                return result.GetSolution(q)
        raise AssertionError(f"arm IK found no solution for {frame} at {p}")

    def joint_values(self, q: np.ndarray, names: list[str]) -> np.ndarray:
        return np.array([q[self.plant.GetJointByName(n).position_start()] for n in names])


def random_reachable_pose(ik, q0: np.ndarray, side: str, rng: np.random.Generator,
                          spread: float = 0.6) -> RigidTransform:
    """A hand pose the robot can reach: forward kinematics of a random arm
    posture near q0 (used by IK tests and the planner benchmark)."""
    q = np.array(q0, dtype=float)
    for name in ik.robot.joint_groups[f"{side}_arm"]:
        j = ik.plant.GetJointByName(name)
        i = j.position_start()
        q[i] = np.clip(q0[i] + rng.uniform(-spread, spread), j.position_lower_limits()[0],
                       j.position_upper_limits()[0])
    return ik.frame_pose(q, ik.robot.hands[side].grasp_frame)
