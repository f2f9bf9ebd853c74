"""The DRC Finals locomotion courses as randomized scenarios: the terrain
field of cinder blocks, the stairs and the vehicle's running board (the
paper's terrain, stairs and egress tasks).

Each course is a scenario (diagrams/terrain|stairs|egress.scenario.yaml)
whose ``trials:`` names a factory here, as the valve's does
(experiments/valve_scenarios.py): ``terrain_trial_overrides(seed)`` draws a
trial and returns the overrides of the scenario's welds that build it, so
``load_scenario("terrain", trial=seed)`` is that trial's world and the same
seed is the same world. Every part is welded at the pose of what the fits
and the footstep planner care about (a top's centre, z its normal), so a
weld's pose is its ground truth (experiments/course_truth.py reads it back).

The robot stands at the origin facing +x. Trial values are drawn uniformly
from the ranges' spans; the ``*Trial.nominal()`` values are the scenario
files' own (no ``--trial``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, Literal

import numpy as np

from drake_director.app.world_models import STAIRS
from drake_director.config.scenario import Scenario, load_scenario
from drake_director.experiments.trial_ranges import check_spans, draw_spans

CourseName = Literal["terrain", "stairs", "egress"]
COURSES: tuple[CourseName, ...] = ("terrain", "stairs", "egress")

CellKind = Literal["F", "U", "D", "L", "R"]
"""A terrain cell's top: Flat, rising Up away from the robot (+x), rising
toward it (Down away), rising to the Left (+y) or to the Right."""

TERRAIN_PATTERNS: dict[str, tuple[str, ...]] = {
    "ridges": ("UUU", "DDD", "UUU", "DDD"),
    "valleys": ("DDD", "UUU", "DDD", "UUU"),
    "flat_ridge": ("FFF", "UUU", "DDD", "FFF"),
    "chevrons": ("LFR", "UUU", "DDD", "RFL"),
    "rolled": ("FFF", "LFR", "RFL", "FFF"),
}
"""The fields' tilts, a row per string from the near row, a cell per letter
from the robot's right (-y) to its left: ridges and valleys across the path
(the DRC Finals' pitched rows), and rolled cells that lean toward or away
from the middle."""


def _pose(translation, rpy_deg) -> dict[str, Any]:
    """The override values of a weld's X_PC (its rotation keeps the file's !Rpy tag)."""
    return {"translation": [round(float(v), 6) for v in translation],
            "rotation.deg": [round(float(v), 6) for v in rpy_deg]}


def _weld_overrides(child: str, translation, rpy_deg=(0.0, 0.0, 0.0)) -> dict[str, Any]:
    return {f"directives[{child}].X_PC.{key}": value for key, value in _pose(translation, rpy_deg).items()}


# -- terrain ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TerrainLayout:
    """The field's fixed shape: ``rows`` deep (along x), ``cols`` wide, cells
    on a ``pitch`` grid (the 0.4 m tops leave gaps of 0.5 cm flat, up to
    2 cm between tilted ones), tops ``height`` above the ground at their
    centres."""

    rows: int = 4
    cols: int = 3
    pitch: float = 0.405
    height: float = 0.15

    def cell_name(self, row: int, col: int) -> str:
        """Row 1 is the nearest; column 1 the robot's rightmost (-y)."""
        return f"terrain_cell_{row}_{col}"

    def cell_centre(self, row: int, col: int) -> tuple[float, float]:
        """(x, y) of a cell's top centre in the field frame (terrain::origin)."""
        return self.pitch * (row - 0.5), self.pitch * (col - (self.cols + 1) / 2)

    @property
    def depth(self) -> float:
        return self.rows * self.pitch


@dataclass(frozen=True)
class TerrainRanges:
    """Uniform ranges of a terrain trial (metres, degrees)."""

    distance: tuple[float, float] = (0.6, 0.9)
    """The field's near edge ahead of the robot."""
    lateral: tuple[float, float] = (-0.15, 0.15)
    """The field's middle left (+) of the robot's heading line."""
    yaw_deg: tuple[float, float] = (-10.0, 10.0)
    """The field turned about its near edge's middle."""
    tilt_deg: tuple[float, float] = (10.0, 15.0)
    """Each tilted cell's tilt."""
    height_jitter: tuple[float, float] = (-0.01, 0.01)
    """Each cell's top centre above or below the field's nominal height."""

    def __post_init__(self):
        check_spans("terrain", self)
        if self.tilt_deg[1] > 15.0 or self.tilt_deg[0] < 0.0:
            raise ValueError(f"terrain tilts must lie in [0, 15] degrees (the blocks' 0.35 m reach below a "
                             f"tilted top ends at 15), got {self.tilt_deg}")
        if self.distance[0] < 0.4:
            raise ValueError(f"the field must start at least 0.4 m ahead (the robot's toes), got {self.distance}")


@dataclass(frozen=True)
class TerrainTrial:
    seed: int | None
    distance: float
    lateral: float
    yaw_deg: float
    pattern: str
    tilts_deg: tuple[tuple[float, ...], ...]
    """Each cell's tilt, by row (near first) and column (right first); 0 for a flat cell."""
    heights: tuple[tuple[float, ...], ...]
    """Each cell's top-centre height above the ground."""
    layout: TerrainLayout = TerrainLayout()

    @classmethod
    def nominal(cls) -> "TerrainTrial":
        """The scenario file's field: ridges of 15 degrees, 0.75 m ahead, square to the robot."""
        layout = TerrainLayout()
        pattern = TERRAIN_PATTERNS["ridges"]
        tilts = tuple(tuple(0.0 if kind == "F" else 15.0 for kind in row) for row in pattern)
        heights = tuple(tuple(layout.height for _ in row) for row in pattern)
        return cls(None, 0.75, 0.0, 0.0, "ridges", tilts, heights, layout)

    def cell_rpy_deg(self, row: int, col: int) -> tuple[float, float, float]:
        """A cell's top orientation in the field frame (roll about x, pitch about y)."""
        kind = TERRAIN_PATTERNS[self.pattern][row - 1][col - 1]
        tilt = self.tilts_deg[row - 1][col - 1]
        return {"F": (0.0, 0.0, 0.0), "U": (0.0, -tilt, 0.0), "D": (0.0, tilt, 0.0),
                "L": (tilt, 0.0, 0.0), "R": (-tilt, 0.0, 0.0)}[kind]


def draw_terrain(seed: int, ranges: TerrainRanges = TerrainRanges(),
                 layout: TerrainLayout = TerrainLayout()) -> TerrainTrial:
    """Terrain trial ``seed``'s values (the same seed, the same values)."""
    rng = np.random.default_rng(seed)
    distance, lateral, yaw = (float(rng.uniform(*span)) for span in (ranges.distance, ranges.lateral,
                                                                      ranges.yaw_deg))
    names = sorted(TERRAIN_PATTERNS)
    pattern = names[int(rng.integers(len(names)))]
    tilts = tuple(tuple(0.0 if kind == "F" else float(rng.uniform(*ranges.tilt_deg)) for kind in row)
                  for row in TERRAIN_PATTERNS[pattern])
    heights = tuple(tuple(layout.height + float(rng.uniform(*ranges.height_jitter)) for _ in row)
                    for row in TERRAIN_PATTERNS[pattern])
    return TerrainTrial(seed, distance, lateral, yaw, pattern, tilts, heights, layout)


def terrain_overrides(trial: TerrainTrial) -> dict[str, Any]:
    """The terrain scenario's data a trial changes (config/scenario.py: overrides)."""
    layout = trial.layout
    rows, cols = len(TERRAIN_PATTERNS[trial.pattern]), len(TERRAIN_PATTERNS[trial.pattern][0])
    if (rows, cols) != (layout.rows, layout.cols):
        raise ValueError(f"pattern '{trial.pattern}' is {rows} x {cols} cells; the field is "
                         f"{layout.rows} x {layout.cols}")
    out = _weld_overrides("terrain::origin", [trial.distance, trial.lateral, 0.0], [0.0, 0.0, trial.yaw_deg])
    for row in range(1, layout.rows + 1):
        for col in range(1, layout.cols + 1):
            x, y = layout.cell_centre(row, col)
            out |= _weld_overrides(f"{layout.cell_name(row, col)}::terrain_cell",
                                   [x, y, trial.heights[row - 1][col - 1]], trial.cell_rpy_deg(row, col))
    seed = "nominal" if trial.seed is None else f"trial {trial.seed}"
    tilts = [t for row in trial.tilts_deg for t in row if t]
    out["name"] = "terrain" if trial.seed is None else f"terrain (trial {trial.seed})"
    out["description"] = (f"terrain {seed}: a {layout.rows} x {layout.cols} field of cinder blocks "
                          f"({trial.pattern}, tilts {min(tilts, default=0):.0f}-{max(tilts, default=0):.0f} deg) "
                          f"{trial.distance:.2f} m ahead, {trial.lateral:+.2f} m lateral, yaw "
                          f"{trial.yaw_deg:+.1f} deg; cross it to the ground beyond")
    return out


def terrain_trial_overrides(seed: int) -> dict[str, Any]:
    """The terrain scenario's trial factory (its ``trials:``)."""
    return terrain_overrides(draw_terrain(seed))


# -- stairs -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class StairsRanges:
    """Uniform ranges of a stairs trial (metres, degrees)."""

    distance: tuple[float, float] = (0.5, 0.8)
    """The first riser ahead of the robot."""
    lateral: tuple[float, float] = (-0.1, 0.1)
    yaw_deg: tuple[float, float] = (-5.0, 5.0)
    rise: tuple[float, float] = (0.20, 0.23)

    def __post_init__(self):
        check_spans("stairs", self)
        reach = STAIRS["step_depth"] / (STAIRS["steps"] - 1)
        if self.rise[0] <= 0.0 or self.rise[1] > reach:
            raise ValueError(f"a rise must lie in (0, {reach:.2f}] m (the treads' boxes reach "
                             f"{STAIRS['step_depth']} m down), got {self.rise}")


@dataclass(frozen=True)
class StairsTrial:
    seed: int | None
    distance: float
    lateral: float
    yaw_deg: float
    rise: float

    @classmethod
    def nominal(cls) -> "StairsTrial":
        return cls(None, 0.6, 0.0, 0.0, 0.2)

    @property
    def slope(self) -> float:
        """The flight's pitch line above the horizontal [rad]."""
        return math.atan2(self.rise, STAIRS["run"])


def draw_stairs(seed: int, ranges: StairsRanges = StairsRanges()) -> StairsTrial:
    """Stairs trial ``seed``'s values (the same seed, the same values)."""
    return StairsTrial(seed, **draw_spans(np.random.default_rng(seed), ranges))


def stairs_overrides(trial: StairsTrial) -> dict[str, Any]:
    """The stairs scenario's data a trial changes. In the flight's frame
    (stairs::origin, the first riser's foot): tread k's top at height k x
    rise, the landing's at ``steps`` x rise, the handrail on the left with
    its rail ``rail_height`` above the nosings."""
    s, rise, run = STAIRS, trial.rise, STAIRS["run"]
    treads = s["steps"] - 1
    out = _weld_overrides("stairs::origin", [trial.distance, trial.lateral, 0.0], [0.0, 0.0, trial.yaw_deg])
    for k in range(1, treads + 1):
        out |= _weld_overrides(f"stair_step_{k}::stair_step", [(k - 0.5) * run, 0.0, k * rise])
    out |= _weld_overrides("stair_landing::stair_landing", [treads * run + s["landing_depth"] / 2, 0.0,
                                                            s["steps"] * rise])
    # The rail follows the pitch line through the nosings (x = (k - 1) run, z = k rise) and ends
    # above the landing's nosing; a level rail goes on along the landing.
    y = s["width"] / 2 + 0.06
    top = np.array([treads * run, y, s["steps"] * rise + s["rail_height"]])
    bottom = top - s["rail_length"] * np.array([math.cos(trial.slope), 0.0, math.sin(trial.slope)])
    end = top + [s["rail_length"], 0.0, 0.0]
    out |= _weld_overrides("handrail_rail_1::handrail_rail", bottom, [0.0, -math.degrees(trial.slope), 0.0])
    out |= _weld_overrides("handrail_rail_2::handrail_rail", top)
    for k, p in enumerate((bottom, top, end), start=1):
        out |= _weld_overrides(f"handrail_post_{k}::handrail_post", p)
    seed = "nominal" if trial.seed is None else f"trial {trial.seed}"
    out["name"] = "stairs" if trial.seed is None else f"stairs (trial {trial.seed})"
    out["description"] = (f"stairs {seed}: {s['steps']} steps of {rise:.3f} m rise and {run} m run, "
                          f"{trial.distance:.2f} m ahead, {trial.lateral:+.2f} m lateral, yaw {trial.yaw_deg:+.1f} "
                          f"deg, a handrail on the left; climb to the landing")
    return out


def stairs_trial_overrides(seed: int) -> dict[str, Any]:
    """The stairs scenario's trial factory (its ``trials:``)."""
    return stairs_overrides(draw_stairs(seed))


# -- egress -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class EgressRanges:
    """Uniform ranges of an egress trial (metres, degrees)."""

    height: tuple[float, float] = (0.18, 0.24)
    """The running board's top above the ground."""
    edge: tuple[float, float] = (0.22, 0.32)
    """The board's front edge ahead of the robot's stance (the board is 0.6 m deep)."""
    lateral: tuple[float, float] = (-0.1, 0.1)
    """The robot's stance left (+) of the board's middle, along its edge."""
    yaw_deg: tuple[float, float] = (-8.0, 8.0)
    """The edge turned from square to the robot's heading."""

    def __post_init__(self):
        check_spans("egress", self)
        if self.height[0] <= 0.0 or self.height[1] > 0.3:
            raise ValueError(f"the board's height must lie in (0, 0.3] m (its 0.3 m box reaches the ground), "
                             f"got {self.height}")


@dataclass(frozen=True)
class EgressTrial:
    seed: int | None
    height: float
    edge: float
    lateral: float
    yaw_deg: float

    @classmethod
    def nominal(cls) -> "EgressTrial":
        return cls(None, 0.2, 0.3, 0.0, 0.0)


def draw_egress(seed: int, ranges: EgressRanges = EgressRanges()) -> EgressTrial:
    """Egress trial ``seed``'s values (the same seed, the same values)."""
    return EgressTrial(seed, **draw_spans(np.random.default_rng(seed), ranges))


def egress_overrides(trial: EgressTrial) -> dict[str, Any]:
    """The egress scenario's data a trial changes: the vehicle (its frame on
    the ground under the board's edge, x into the vehicle) placed so the
    robot stands ``edge`` behind the edge, facing out; the board at its
    height; the robot on it."""
    yaw = math.radians(trial.yaw_deg)
    # The robot at (edge, -lateral) in the vehicle frame (whose y runs to the robot's right).
    origin = [trial.edge * math.cos(yaw) + trial.lateral * math.sin(yaw),
              trial.edge * math.sin(yaw) - trial.lateral * math.cos(yaw), 0.0]
    out = _weld_overrides("vehicle::vehicle", origin, [0.0, 0.0, 180.0 + trial.yaw_deg])
    out |= _weld_overrides("platform::platform", [0.0, 0.0, trial.height])
    out["robot_pose.translation"] = [0.0, 0.0, round(trial.height, 6)]
    seed = "nominal" if trial.seed is None else f"trial {trial.seed}"
    out["name"] = "egress" if trial.seed is None else f"egress (trial {trial.seed})"
    out["description"] = (f"egress {seed}: standing on a {trial.height:.3f} m running board, its edge "
                          f"{trial.edge:.2f} m ahead (yaw {trial.yaw_deg:+.1f} deg), the vehicle behind; step off "
                          f"and walk clear")
    return out


def egress_trial_overrides(seed: int) -> dict[str, Any]:
    """The egress scenario's trial factory (its ``trials:``)."""
    return egress_overrides(draw_egress(seed))


# -- all three ----------------------------------------------------------------------------------
CourseTrial = TerrainTrial | StairsTrial | EgressTrial


def draw_course(task: CourseName, seed: int) -> CourseTrial:
    """Trial ``seed`` of a course, with the default ranges."""
    draws = {"terrain": draw_terrain, "stairs": draw_stairs, "egress": draw_egress}
    if task not in draws:
        raise ValueError(f"no course named '{task}'; valid choices are {', '.join(COURSES)}")
    return draws[task](seed)


def course_overrides(trial: CourseTrial) -> dict[str, Any]:
    if isinstance(trial, TerrainTrial):
        return terrain_overrides(trial)
    if isinstance(trial, StairsTrial):
        return stairs_overrides(trial)
    return egress_overrides(trial)


def course_scenario(task: CourseName, seed: int | None, base: str | None = None) -> tuple[Scenario, CourseTrial]:
    """A course's scenario of trial ``seed`` (None: the scenario file's own)
    with the values drawn; the same world as ``load_scenario(task, trial=seed)``."""
    if task not in COURSES:
        raise ValueError(f"no course named '{task}'; valid choices are {', '.join(COURSES)}")
    if seed is None:
        trial = {"terrain": TerrainTrial, "stairs": StairsTrial, "egress": EgressTrial}[task].nominal()
        return load_scenario(task, base=base), trial
    trial = draw_course(task, seed)
    return load_scenario(task, base=base, overrides=course_overrides(trial)), trial


def trial_summary(trial: CourseTrial) -> dict[str, Any]:
    """A trial's values as plain data (for logs and experiment tables)."""
    return {k: v for k, v in asdict(trial).items() if k != "layout"}


__all__ = ["COURSES", "CourseName", "CourseTrial", "EgressRanges", "EgressTrial", "StairsRanges", "StairsTrial",
           "TERRAIN_PATTERNS", "TerrainLayout", "TerrainRanges", "TerrainTrial", "course_overrides",
           "course_scenario", "draw_course", "draw_egress", "draw_stairs", "draw_terrain", "egress_overrides",
           "egress_trial_overrides", "stairs_overrides", "stairs_trial_overrides", "terrain_overrides",
           "terrain_trial_overrides", "trial_summary"]
