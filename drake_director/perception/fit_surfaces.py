"""Support surfaces for walking: terrain cells, stair treads and landings,
blocks become box affordances that footsteps are placed on.

Crop to the search region; drop the ground (the lowest well-populated
height); estimate normals on a 2 cm cloud and keep the points facing up
within the tilt a foot can stand on. Abutting tops differ in tilt or height,
not in position, so the tops are segmented by plane, not by distance alone:

1. plane hypotheses from single points (the point and its normal), scored by
   the points near the plane whose normals agree; the best one is refined by
   least squares on its largest patch (its core); the core leaves the pool;
   repeat until no core is big enough. The band about a plane is set from the
   scatter measured about the first one (the range noise). Touching cores in
   one plane are merged (a landing seen sparsely breaks into several);
2. each 1 cm point goes to the plane its neighbourhood lies closest to, among
   the planes whose core is near it; thin strands are dropped; the planes are
   refit on what they got and the points assigned again;
3. each plane's largest group of points is one top: its normal the box's z;
   the smallest rectangle around them in the plane its heading, its sides
   where the points thin out (not at the farthest stray).

Tops smaller than a foot, or narrower than a sole (a handrail, a post, a roll
cage bar), are not support and are dropped. Abutting blocks in about one
plane (a row of cells tilted alike) are one top to the segmentation; where
the course is a field of blocks of a known size (``cell``), such a top is
split at the seams into its blocks and each gets its own plane from its own
points, since alike is not the same: 2 degrees and a centimetre apart put a
foot's edge 1.5 cm off its block. The box reaches down to the ground
along the normal, as a block or a stair's step does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import open3d as o3d
from pydrake.math import RigidTransform, RotationMatrix
from scipy import sparse
from scipy.spatial import ConvexHull, cKDTree

from drake_director.perception.clouds import FitError, check_cloud, clusters, crop_to_region, to_o3d

VOXEL = 0.01
"""Spacing [m] of the points the tops' extents come from."""
NORMAL_VOXEL = 0.02
NORMAL_RADIUS = 0.06
"""Normals from a 2 cm cloud over 6 cm: within ~5 degrees at 1 cm range noise."""
MAX_TILT_DEG = 20.0
"""Tops tilted more than this are not support surfaces (the DRC's are <= 15)."""
NORMAL_SLACK_DEG = 10.0
"""Normal noise: cores are looked for up to this much past MAX_TILT_DEG."""
PLANE_DISTANCE = 0.012
"""The least band [m] about a top's plane its points are looked for in."""
BAND_SIGMAS = 2.5
"""The band: this many times the measured scatter about a plane (range noise 2-10 mm)."""
MAX_BAND = 0.03
SMOOTHED = 0.5
"""A point's neighbourhood must lie within this fraction of the band on average:
a face crossing the plane (a neighbour's side seen through a gap) does not."""
NORMAL_AGREEMENT_DEG = 6.0
"""A core holds only points whose normal is this close to its plane's: abutting
cells differ by 8 degrees or more, or in height."""
LINK = 0.025
"""Neighbours [m] of a 1 cm point whose distances to a plane are averaged with its own."""
CLUSTER_LINK = 0.06
"""Points on one plane this close [m] are one top: bridges the LIDAR's lines
where they lie apart (the far half of a landing), not the gap between two blocks."""
REACH = 0.08
"""How far [m] past its core a top may extend (its edges, where normals bend, are not in the core)."""
MERGE_DEG = 4.0
"""Touching cores whose normals are this close, and in one plane, are one top."""
MIN_SAME = 0.4
"""Fraction of its neighbours a top's point shares its top with, at least."""
SECOND_TOP = 0.25
"""A second group of a plane's points is a top of its own from this fraction of the first's size."""
HYPOTHESES = 80
SCORED = 3000
"""Points a hypothesis is scored on (a random subset of the pool: the ranking is the same)."""
MIN_CORE = 20
MIN_POINTS = 40
MIN_AREA = 0.03
"""Smallest top [m^2] reported: about a foot's sole."""
MIN_WIDTH = 0.10
"""Narrowest top [m] reported: a sole is 0.13 m wide; a rail is 0.05."""
SLICE = 0.01
EDGE_DENSITY = 0.5
"""A top's side is where 1 cm slices across it hold less than this of the slices just inside."""
SEAM_SEARCH = 0.05
"""How far [m] from an equal division of a top a cell's seam is looked for."""
SEAM_CLEARANCE = 0.03
"""A cell's plane is fitted on its points this far [m] or more from its seams."""
MIN_CELL_PART = 0.5
"""A part cut from a top is a block when it spans this fraction of a cell both ways."""
CELL_SLACK = 0.15
"""Pieces are one block while together no longer than a cell and this fraction."""
"""A cell's plane is fitted on its points this far [m] or more from its seams."""
GROUND_CLEARANCE = 0.03
"""Points lower than this [m] above the ground are the ground."""


@dataclass
class SupportSurface:
    X_WB: RigidTransform
    """Box centre; z along the top's normal, x along the rectangle's long side."""
    size: tuple[float, float, float]
    """The top's rectangle (x, y) in its own plane, and the height (z)."""
    top_height: float
    """Height [m] of the top's centre above the ground."""
    points: int
    rms: float
    """RMS distance [m] of the top's points from its plane."""

    @property
    def X_WT(self) -> RigidTransform:
        """The top's centre frame (the box's +z face)."""
        return self.X_WB @ RigidTransform([0.0, 0.0, self.size[2] / 2])

    @property
    def tilt_deg(self) -> float:
        """Angle of the top's normal from vertical."""
        return float(np.degrees(np.arccos(np.clip(self.X_WB.rotation().col(2)[2], -1.0, 1.0))))


def fit_support_surfaces(points: np.ndarray, *, region: tuple[np.ndarray, np.ndarray] | None = None,
                         ground_z: float | None = None, cell: float = 0.0) -> list[SupportSurface]:
    """``region``: (low, high) corners of a world box to search in; ``cell``:
    the blocks' size [m] on a field of them (0: each top as segmented), a top
    1.5 cells long or more is split into its cells. Returns the surfaces,
    highest first; raises FitError when there is none."""
    if not np.isfinite(cell) or cell < 0.0:
        raise ValueError(f"a cell's size is a length of 0 m (none) or more, got {cell}")
    points = check_cloud(points)
    points = crop_to_region(points, region, MIN_POINTS)
    if ground_z is None:
        ground_z = ground_height(points)
    # Off the ground first (most of a sweep), then normals on what is left.
    fine = to_o3d(points[points[:, 2] > ground_z + GROUND_CLEARANCE]).voxel_down_sample(VOXEL)
    if len(fine.points) < MIN_POINTS:
        raise FitError("nothing stands on the ground in the search region; take a sweep with the "
                       "blocks in view or place the surfaces by hand")
    coarse = fine.voxel_down_sample(NORMAL_VOXEL)
    coarse.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=NORMAL_RADIUS, max_nn=100))
    c, n = np.asarray(coarse.points), np.asarray(coarse.normals)
    n = n * np.where(n[:, 2] < 0, -1.0, 1.0)[:, None]
    up = n[:, 2] > np.cos(np.radians(MAX_TILT_DEG + NORMAL_SLACK_DEG))
    surfaces = []
    for top, plane in segment_tops(np.asarray(fine.points), c[up], n[up], cell=cell):
        surface = _box_from_top(top, ground_z, plane)
        if surface is not None:
            surfaces.append(surface)
    if not surfaces:
        raise FitError("nothing stands on the ground in the search region; take a sweep with the "
                       "blocks in view or place the surfaces by hand")
    return sorted(surfaces, key=lambda s: -s.top_height)


def ground_height(points: np.ndarray) -> float:
    """The lowest height bin holding at least half as many points as the
    fullest (a landing or a wide top seen up close can outnumber the ground)."""
    z = points[:, 2]
    counts, edges = np.histogram(z, bins=np.arange(z.min(), z.max() + 0.02, 0.01))
    k = int(np.flatnonzero(counts >= 0.5 * counts.max())[0])
    k = k + int(np.argmax(counts[k:k + 3]))  # the peak of that bin's neighbourhood
    return float(edges[k] + 0.005)


@dataclass
class _Plane:
    normal: np.ndarray
    offset: float
    """n . x = offset on the plane."""
    core: np.ndarray
    """The coarse points (N x 3) that found it, their normals agreeing."""


def segment_tops(fine: np.ndarray, coarse: np.ndarray, normals: np.ndarray, seed: int = 0, cell: float = 0.0
                 ) -> list[tuple[np.ndarray, tuple[np.ndarray, float]]]:
    """The fine points of each planar top and its plane (normal, offset)
    (steps 1-3 of the module's docstring); ``coarse`` and ``normals``: the
    upward-facing points the planes are found from; ``cell``: the blocks' size
    on a field of them (0: none), a top spanning several is cut into them
    each round (``cells``), so each block gets its own plane.
    The band about a plane is set from the scatter about the first one found
    (the range noise; a top facing the sensor gets all of it)."""
    rng = np.random.default_rng(seed)
    first = _find_planes(coarse, normals, rng, PLANE_DISTANCE, limit=1)
    if not first:
        return []
    band = _band(coarse, first[0])
    planes = _merge_coplanar(_find_planes(coarse, normals, rng, band), band)
    band = _band(fine, planes[0])
    graph = _graph(fine)
    parts: list[tuple[int, np.ndarray, np.ndarray]] = []
    for _ in range(2):  # assign, refit a plane on each top found, assign again
        parts = [(k, part, clear) for k, top in _assign(fine, graph, planes, band)
                 for part, clear in (cells(fine, top, planes[k].normal, cell) if cell > 0.0 else [(top, top)])]
        if cell > 0.0:
            parts = _join_pieces(fine, parts, band, cell)
        planes = [_Plane(*_plane(fine[clear]), _core_of(planes[k].core, fine[part])) for k, part, clear in parts]
    return [(fine[part], (plane.normal, plane.offset)) for (_, part, _), plane in zip(parts, planes)]


def _join_pieces(points: np.ndarray, parts: list[tuple[int, np.ndarray, np.ndarray]], band: float,
                 cell: float) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """Pieces of one block as one part: touching parts whose planes agree
    (normals within MERGE_DEG, each's points within the band of the other's
    plane) and whose union is no bigger than a block. A
    block cut from a row whose far strip has a plane of its own would
    otherwise keep two planes competing for it, and end up short."""
    cos_merge = np.cos(np.radians(MERGE_DEG))
    planes = [_plane(points[clear]) for _, _, clear in parts]
    trees = [cKDTree(points[part]) for _, part, _ in parts]
    groups = [[i] for i in range(len(parts))]
    owner = list(range(len(parts)))
    for i in range(len(parts)):
        for j in range(i + 1, len(parts)):
            gi, gj = owner[i], owner[j]
            if gi == gj or planes[i][0] @ planes[j][0] < cos_merge:
                continue
            if not np.isfinite(trees[j].query(points[parts[i][1]], distance_upper_bound=LINK)[0]).any():
                continue
            off = max(np.median(np.abs(points[parts[i][2]] @ planes[j][0] - planes[j][1])),
                      np.median(np.abs(points[parts[j][2]] @ planes[i][0] - planes[i][1])))
            union = np.concatenate([parts[m][1] for m in groups[gi] + groups[gj]])
            if off < band and _span(points[union], planes[i][0]) <= (1.0 + CELL_SLACK) * cell:
                groups[gi] += groups[gj]
                for m in groups[gj]:
                    owner[m] = gi
                groups[gj] = []
    joined = []
    for group in groups:
        if group:
            biggest = max(group, key=lambda m: len(parts[m][1]))
            joined.append((parts[biggest][0], np.concatenate([parts[m][1] for m in group]),
                           np.concatenate([parts[m][2] for m in group])))
    return joined


def _turned(points: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Points in a plane's axes turned to the smallest rectangle about them, (N, 2)."""
    u, v = _in_plane_axes(normal)
    uv = np.column_stack([points @ u, points @ v])
    angle = _min_area_rectangle(uv)
    c, s = np.cos(angle), np.sin(angle)
    return uv @ np.array([[c, -s], [s, c]])


def _span(points: np.ndarray, normal: np.ndarray) -> float:
    """The longer side [m] of the smallest rectangle about points in a plane,
    but for the outermost percent each way (strays; where the points thin
    out, as a top's sides are found, would stop at a block denser than its
    neighbour)."""
    return float(np.ptp(np.percentile(_turned(points, normal), [1, 99], axis=0), axis=0).max())


def cells(points: np.ndarray, top: np.ndarray, normal: np.ndarray, cell: float
          ) -> list[tuple[np.ndarray, np.ndarray]]:
    """The blocks of ``cell`` size a top spans (``top``: indices into
    ``points``, ``normal``: its plane's): along each side of its rectangle
    1.5 cells long or more, cut into that many parts at the seams (the
    emptiest slice near each equal division: a gap between blocks). A part
    narrower than half a cell is not a block but where a tilted block's top
    crosses this plane, or a sliver of one with a plane of its own. Each
    part as (its indices, those clear of its cuts, which its plane is fitted
    on: a neighbour's edge would tilt it)."""
    turned = _turned(points[top], normal)
    lo, hi = np.percentile(turned, [1, 99], axis=0)
    counts = [max(1, round(side / cell)) if side >= 1.5 * cell else 1 for side in hi - lo]
    if counts == [1, 1]:
        return [(top, top)]
    index, clear = np.zeros((len(top), 2), dtype=int), np.ones(len(top), dtype=bool)
    for axis, count in enumerate(counts):
        side = (hi - lo)[axis] / count
        cuts = [_seam(turned[:, axis], lo[axis] + k * side) for k in range(1, count)]
        index[:, axis] = np.searchsorted(cuts, turned[:, axis])
        for cut in cuts:
            clear &= np.abs(turned[:, axis] - cut) > SEAM_CLEARANCE
    parts = []
    for i in range(counts[0]):
        for j in range(counts[1]):
            mine = (index[:, 0] == i) & (index[:, 1] == j)
            spans = np.ptp(np.percentile(turned[mine], [2, 98], axis=0), axis=0) if mine.sum() else (0.0,)
            if mine.sum() >= MIN_POINTS and min(spans) >= MIN_CELL_PART * cell:
                parts.append((top[mine], top[mine & clear] if (mine & clear).sum() >= MIN_POINTS else top[mine]))
    return parts


def _core_of(core: np.ndarray, top: np.ndarray) -> np.ndarray:
    """The part of a plane's core under one of its tops (a top grows from
    its core by REACH at most, whatever the rounds)."""
    near = np.isfinite(cKDTree(top).query(core, distance_upper_bound=LINK)[0])
    return core[near] if near.sum() >= MIN_CORE else top


def _band(points: np.ndarray, plane: _Plane) -> float:
    """BAND_SIGMAS x the robust scatter [m] of ``points`` about ``plane``
    where its core is, within [PLANE_DISTANCE, MAX_BAND]."""
    near = np.unique(np.concatenate(cKDTree(points).query_ball_point(plane.core, LINK)))
    d = points[near] @ plane.normal - plane.offset
    d = d[np.abs(d) < 2 * MAX_BAND]
    sigma = 1.4826 * float(np.median(np.abs(d - np.median(d)))) if len(d) else 0.0
    return float(np.clip(BAND_SIGMAS * sigma, PLANE_DISTANCE, MAX_BAND))


def _graph(points: np.ndarray) -> sparse.csr_matrix:
    """Symmetric adjacency of the points closer than LINK."""
    pairs = cKDTree(points).query_pairs(LINK, output_type="ndarray")
    ones = np.ones(len(pairs), dtype=np.float32)
    A = sparse.coo_matrix((ones, (pairs[:, 0], pairs[:, 1])), shape=(len(points),) * 2)
    return (A + A.T).tocsr()


def _largest_cluster(points: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """The largest group of ``nodes`` linked by gaps under CLUSTER_LINK."""
    groups = clusters(points[nodes], eps=CLUSTER_LINK, min_points=1)
    return nodes[groups[0]] if groups else nodes[:0]


def _find_planes(p: np.ndarray, n: np.ndarray, rng: np.random.Generator, band: float,
                 limit: int | None = None) -> list[_Plane]:
    """Step 1: one plane per top (``limit`` at most), from its core of agreeing
    normals within ``band`` [m] of it."""
    cos_agree = np.cos(np.radians(NORMAL_AGREEMENT_DEG))
    pool = np.ones(len(p), dtype=bool)
    planes: list[_Plane] = []
    while pool.sum() >= MIN_CORE and (limit is None or len(planes) < limit):
        free = np.flatnonzero(pool)
        seeds = rng.choice(free, size=min(HYPOTHESES, len(free)), replace=False)
        scored = free if len(free) <= SCORED else rng.choice(free, size=SCORED, replace=False)
        # Every hypothesis at once: points near its plane whose normals agree.
        ns, ps = n[seeds].astype(np.float32), p[seeds].astype(np.float32)
        q, m = p[scored].astype(np.float32), n[scored].astype(np.float32)
        dist = np.abs(np.einsum("kj,nj->kn", ns, q) - np.einsum("kj,kj->k", ns, ps)[:, None])
        score = ((dist < band) & (np.einsum("kj,nj->kn", ns, m) > cos_agree)).sum(axis=1)
        best = seeds[int(np.argmax(score))]
        normal, offset = n[best], float(n[best] @ p[best])
        core = np.zeros(0, dtype=int)
        for _ in range(3):  # the connected patch around the seed, refit, regather
            near = free[(np.abs(p[free] @ normal - offset) < band) & (n[free] @ normal > cos_agree)]
            core = _largest_cluster(p, near)
            if len(core) < MIN_CORE:
                break
            normal, offset = _plane(p[core])
        if len(core) < MIN_CORE:
            if score.max() * len(free) / len(scored) < 2 * MIN_CORE:
                break  # what is left is scatter
            pool[best] = False  # scatter about this plane: do not draw it again
            pool[near] = False
            continue
        pool[core] = False
        planes.append(_Plane(normal, offset, p[core]))
    return planes


def _merge_coplanar(planes: list[_Plane], band: float) -> list[_Plane]:
    """One plane for cores that touch and lie in one plane: a deep top seen
    sparsely (a landing's far half) breaks into several cores; abutting
    tops in one plane are one surface to any sensor anyway."""
    cos_merge = np.cos(np.radians(MERGE_DEG))
    trees = [cKDTree(plane.core) for plane in planes]
    parent = list(range(len(planes)))

    def root(i: int) -> int:
        while parent[i] != i:
            i = parent[i]
        return i

    for i, a in enumerate(planes):
        for j in range(i + 1, len(planes)):
            b = planes[j]
            if a.normal @ b.normal < cos_merge or root(i) == root(j):
                continue
            if not np.isfinite(trees[j].query(a.core, distance_upper_bound=2 * LINK)[0]).any():
                continue
            if max(np.median(np.abs(a.core @ b.normal - b.offset)),
                   np.median(np.abs(b.core @ a.normal - a.offset))) < band / 2:
                parent[root(j)] = root(i)
    merged = []
    for r in sorted({root(i) for i in range(len(planes))}):
        core = np.concatenate([planes[i].core for i in range(len(planes)) if root(i) == r])
        merged.append(_Plane(*_plane(core), core))
    return merged


def _assign(p: np.ndarray, graph: sparse.csr_matrix, planes: list[_Plane], band: float
            ) -> list[tuple[int, np.ndarray]]:
    """Step 2: each point to the plane its neighbourhood lies closest to on
    average, among the planes whose core is within REACH; each group of
    points a plane got is a top: (the plane's index, the top's points). Where two planes cross (a tilted cell
    beside a flat one at its height) a single point's distance cannot tell
    them apart; its neighbourhood, on one side or the other, can."""
    residual = np.full((len(p), len(planes)), 3 * band)
    for k, plane in enumerate(planes):
        box = np.flatnonzero(np.all((p > plane.core.min(axis=0) - REACH) & (p < plane.core.max(axis=0) + REACH), axis=1))
        near = box[np.isfinite(cKDTree(plane.core).query(p[box], distance_upper_bound=REACH)[0])]
        residual[near, k] = np.minimum(np.abs(p[near] @ plane.normal - plane.offset), 3 * band)
    degree = np.asarray(graph.sum(axis=1)).ravel() + 1.0
    smooth = (graph @ residual + residual) / degree[:, None]
    label = np.argmin(smooth, axis=1)
    rows = np.arange(len(p))
    label[~((residual[rows, label] < band) & (smooth[rows, label] < SMOOTHED * band))] = -1
    # A strand a voxel or two wide along other tops' edges (where four cells
    # meet) is not part of this top: keep the points most of whose neighbours share their label.
    coo = graph.tocoo()
    same = np.bincount(coo.row, weights=(label[coo.row] == label[coo.col]), minlength=len(p))
    label[same < MIN_SAME * np.bincount(coo.row, minlength=len(p))] = -1
    # A plane can hold two tops apart (two flat blocks with a tilted one
    # between); a scrap beside a top (noise at its edge) is not another.
    tops = []
    for k in range(len(planes)):
        nodes = np.flatnonzero(label == k)
        groups = clusters(p[nodes], eps=CLUSTER_LINK, min_points=MIN_POINTS)
        tops += [(k, nodes[g]) for g in groups if len(g) >= SECOND_TOP * len(groups[0])]
    return tops


def _seam(x: np.ndarray, nominal: float) -> float:
    """Where the seam near ``nominal`` lies along a top's axis: the middle of
    the emptiest run of 1 cm slices within SEAM_SEARCH of it (a gap between
    blocks; no gap seen, the nominal cut)."""
    edges = np.arange(nominal - SEAM_SEARCH, nominal + SEAM_SEARCH + SLICE / 2, SLICE)
    counts = np.histogram(x, bins=edges)[0]
    centres = (edges[:-1] + edges[1:]) / 2
    if counts.max() == 0 or counts.min() > EDGE_DENSITY * np.median(counts):
        return nominal
    emptiest = np.flatnonzero(counts == counts.min())
    k = int(emptiest[np.argmin(np.abs(centres[emptiest] - nominal))])
    lo, hi = k, k  # the run of empty slices it is in
    while lo > 0 and counts[lo - 1] == counts[k]:
        lo -= 1
    while hi < len(counts) - 1 and counts[hi + 1] == counts[k]:
        hi += 1
    return float((centres[lo] + centres[hi]) / 2)


def _plane(points: np.ndarray) -> tuple[np.ndarray, float]:
    """Least-squares plane: upward unit normal and offset (n . x = offset)."""
    centre = points.mean(axis=0)
    _, _, vt = np.linalg.svd(points - centre, full_matrices=False)
    normal = vt[2] if vt[2][2] > 0 else -vt[2]
    return normal, float(normal @ centre)


def _box_from_top(top: np.ndarray, ground_z: float, plane: tuple[np.ndarray, float] | None = None
                  ) -> SupportSurface | None:
    """The box under a top's points; ``plane``: its plane when not fitted on all of them."""
    normal, offset = _plane(top) if plane is None else plane
    if normal[2] < np.cos(np.radians(MAX_TILT_DEG)):
        return None
    rms = float(np.sqrt(np.mean((top @ normal - offset) ** 2)))
    u, v = _in_plane_axes(normal)
    angle, lo, hi = _rectangle(np.column_stack([top @ u, top @ v]))
    extent = hi - lo
    if extent[0] * extent[1] < MIN_AREA or extent.min() < MIN_WIDTH:
        return None
    if extent[1] > extent[0] + 0.02:  # x along the long side (a square keeps the side nearest world x)
        angle, lo, hi = angle + np.pi / 2, np.array([lo[1], -hi[0]]), np.array([hi[1], -lo[0]])
        extent = hi - lo
    c, s = np.cos(angle), np.sin(angle)
    mid = (lo + hi) / 2
    x = c * u + s * v
    centre = (c * mid[0] - s * mid[1]) * u + (s * mid[0] + c * mid[1]) * v
    centre = centre + (offset - centre @ normal) * normal  # on the plane
    height = float(centre[2] - ground_z)
    R = RotationMatrix(np.column_stack([x, np.cross(normal, x), normal]))
    X_WB = RigidTransform(R, centre - normal * height / 2)
    return SupportSurface(X_WB, (float(extent[0]), float(extent[1]), height), height, len(top), rms)


def _in_plane_axes(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Axes in a plane: u the world x projected onto it, v = normal x u."""
    u = np.array([1.0, 0.0, 0.0]) - normal[0] * normal
    u /= np.linalg.norm(u)
    return u, np.cross(normal, u)


def _rectangle(uv: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """A top's rectangle from its points' in-plane coordinates: its angle and
    its sides (low and high corners in the frame turned by it), where the
    points thin out; found again on the points inside the first one."""
    for _ in range(2):
        angle = _min_area_rectangle(uv)
        c, s = np.cos(angle), np.sin(angle)
        turned = uv @ np.array([[c, -s], [s, c]])
        (lo0, hi0), (lo1, hi1) = _sides(turned[:, 0]), _sides(turned[:, 1])
        lo, hi = np.array([lo0, lo1]), np.array([hi0, hi1])
        inside = np.all((turned >= lo - VOXEL) & (turned <= hi + VOXEL), axis=1)
        if inside.all() or inside.sum() < MIN_POINTS:
            break
        uv = uv[inside]
    return angle, lo, hi


def _sides(x: np.ndarray) -> tuple[float, float]:
    """Where a top's points end along one of its axes: walking out from the
    middle in slices, where the count per slice (smoothed over three) falls
    below EDGE_DENSITY of the fullest of the five slices just inside. Range
    noise blurs an edge by a centimetre and strays scatter past it, a strand
    along another top's edge adds a thin tail: few points either way. Where
    the LIDAR's lines lie apart (a far or deep top) the empty slices between
    them, and the seam between two coplanar blocks, are stepped over, up to
    CLUSTER_LINK."""
    edges = np.arange(x.min() - 2 * SLICE, x.max() + 3 * SLICE, SLICE)
    counts = np.convolve(np.histogram(x, bins=edges)[0], np.ones(3) / 3, mode="same")
    centres = (edges[:-1] + edges[1:]) / 2
    mid = int(np.clip(np.searchsorted(centres, np.median(x)), 0, len(counts) - 1))

    def walk(step: int) -> float:
        seen, i = [mid], mid
        while 0 <= i + step < len(counts):
            j = i + step
            while 0 <= j < len(counts) and counts[j] == 0 and abs(j - i) * SLICE <= CLUSTER_LINK:
                j += step
            if not 0 <= j < len(counts) or counts[j] == 0:
                break
            threshold = EDGE_DENSITY * counts[seen[-5:]].max()
            if counts[j] < threshold:
                # A dip the count comes back from is a seam between coplanar
                # blocks (one surface to the fit): step over it.
                ahead = [k for k in range(j, j + step * int(CLUSTER_LINK / SLICE), step)
                         if 0 <= k < len(counts) and counts[k] >= threshold]
                if not ahead:  # the edge: where the count crosses the threshold
                    fraction = (counts[i] - threshold) / max(counts[i] - counts[j], 1e-9)
                    return float(centres[i] + (j - i) * SLICE * min(fraction, 1.0))
                j = ahead[0]
            seen.append(j)
            i = j
        return float(centres[i])

    return walk(-1), walk(1)


def _min_area_rectangle(xy: np.ndarray) -> float:
    """The angle in [-pi/4, pi/4) of the smallest rectangle around 2D points."""
    hull = xy[ConvexHull(xy).vertices]
    best = None
    for a, b in zip(hull, np.roll(hull, -1, axis=0)):
        angle = float(np.arctan2(b[1] - a[1], b[0] - a[0]))
        angle = (angle + np.pi / 4) % (np.pi / 2) - np.pi / 4  # the same rectangle, turned by quarter turns
        c, s = np.cos(angle), np.sin(angle)
        turned = hull @ np.array([[c, -s], [s, c]])  # rows: points in the turned frame
        lo, hi = turned.min(axis=0), turned.max(axis=0)
        area = float(np.prod(hi - lo))
        if best is None or area < best[0]:
            best = (area, angle, lo, hi)
    return best[1]
