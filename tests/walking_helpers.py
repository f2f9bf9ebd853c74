"""Footstep plans for tests (the footstep planner itself is the planner's job)."""

from __future__ import annotations

import numpy as np

from drake_director.comms.lcmtypes import footstep_plan_t


def footstep_message(plan_id: int, steps, swing_height=0.08, step_duration=0.8, transfer=0.6):
    """steps: (side, [x, y, z], yaw) or (side, [x, y, z], yaw, normal) in the
    order taken (no normal: level ground)."""
    msg = footstep_plan_t()
    msg.plan_id = plan_id
    msg.num_steps = len(steps)
    msg.side = [s[0] for s in steps]
    msg.position = [list(map(float, s[1])) for s in steps]
    msg.yaw = [float(s[2]) for s in steps]
    msg.normal = [list(map(float, s[3])) if len(s) > 3 else [0.0, 0.0, 1.0] for s in steps]
    n = len(steps)
    msg.swing_height = list(np.broadcast_to(swing_height, n).astype(float))
    msg.step_duration = list(np.broadcast_to(step_duration, n).astype(float))
    msg.transfer_duration = list(np.broadcast_to(transfer, n).astype(float))
    return msg


def sole_poses(run):
    plant, context = run.sim.plant, run.plant_context()
    return {side: plant.GetFrameByName(foot.sole_frame).CalcPoseInWorld(context)
            for side, foot in run.sim.robot.feet.items()}


def turn_in_place_steps(soles, angle: float, n_pairs: int):
    """Pairs of steps that turn the feet about the point between them."""
    middle = (soles["left"].translation() + soles["right"].translation()) / 2
    half = np.linalg.norm(soles["left"].translation()[:2] - soles["right"].translation()[:2]) / 2
    steps = []
    for k in range(1, n_pairs + 1):
        yaw = angle * k / n_pairs
        side_dir = np.array([-np.sin(yaw), np.cos(yaw), 0.0])
        first, second = ("left", "right") if angle > 0 else ("right", "left")
        for side in (first, second):
            sign = 1.0 if side == "left" else -1.0
            steps.append((side, middle + sign * half * side_dir, yaw))
    return steps
