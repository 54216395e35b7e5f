"""Grid search on an SE(2) lattice with the differential drive's own moves: A* or Dijkstra.

The lattice is anchored at the start: positions ``start + (i, j) * resolution``
inside the workspace, and ``H`` headings ``2 pi k / H`` (H = 4 or 8). A start
heading between two lattice headings is first turned in place onto the
lattice (``motionlab.planning.lattice.connections``). From (i, j, k) the robot may

- drive forward or backward one cell along heading k, where heading k points
  at the neighbour cell ``(round(cos), round(sin))``, so diagonal headings move
  diagonally (cost: the distance, ``resolution`` or ``sqrt(2) resolution``);
- turn in place by +-2 pi / H (cost ``(L / 2) * 2 pi / H``, the wheel travel, so
  costs add up to ``SE2CSpace.path_length``).

Every vertex and every edge between two free vertices is checked, in
vectorized batches before the search (so the counts do not depend on the
algorithm; A* and Dijkstra differ in expansions). An edge is checked either
at ``edge_samples`` static configurations (``"sampled"``, may tunnel between
samples) or swept (``"swept"``: drives exactly, turns conservatively; see
``motionlab.geometry.footprint_kernels``). Either way the edges of the path
found are checked swept once more; a sampled edge that fails leaves the
lattice and the search repeats, so a path is never returned through an
obstacle.

The search leaves the lattice by one swept-checked turn-drive-turn motion
to the exact goal position (and heading, when the goal fixes one), tried
from every vertex in the 3 x 3 cells around the goal: a virtual goal node
behind them, at the cost of that motion. When none is free, the motion is
tried from every reachable vertex, cheapest first. When the exact start
lies in those cells, the same motion straight from it is a candidate too,
taken when it is cheaper (a start at the goal does not move). The result is
``"solved"`` only when the path ends at the goal position and every motion
of it passed the swept check. A* (Hart, Nilsson & Raphael 1968, "A formal
basis for the heuristic determination of minimum cost paths") uses the
straight-line distance to the goal position, a lower bound on the cost of
every move, the final motion included, hence admissible and consistent.
Dijkstra (1959) is A* with a zero heuristic.

Progress is reported in lattice vertices over ``PROGRESS_PASSES`` passes of
all N of them: the vertex checks, the drives (one report per heading), the
turns (one per heading), then the search (the vertices it has closed, at
most N per search). So ``progress(done, 4 N)``: ``done`` never decreases,
and a run that ends (the goal found early, or nothing left to search)
reports ``4 N`` last.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.budget import Cost, cells_text, require_grid_fits
from motionlab.geometry.errors import InputError
from motionlab.geometry.footprint_kernels import rotation_steps
from motionlab.geometry.shapes import Rectangle
from motionlab.geometry.validation import integer, progress_callback, require_type
from motionlab.geometry.types import Array, ProgressCallback
from motionlab.planning.cspace.protocol import require_valid_endpoints
from motionlab.planning.lattice.connections import GOAL_TOLERANCE, connect_to_goal, turn_onto_lattice
from motionlab.planning.problem import Scenario
from motionlab.planning.cspace.diff_drive import SE2CSpace
from motionlab.robots.diff_drive import ANGLE_EPS, DiffDrive, wrap_angle

Algorithm = Literal["astar", "dijkstra"]
EdgeCheck = Literal["sampled", "swept"]
Status = Literal["solved", "unreachable", "unverified"]


MAX_EDGE_SAMPLES = 1000
"""Most configurations per sampled edge: a lattice step divided a thousand times; beyond it the swept check
(``edge_check="swept"``), which is exact, is the better answer, and each sample adds to every edge's work
(``lattice_cost``)."""

DEFAULT_EDGE_SAMPLES = 10
"""``LatticeOptions.edge_samples`` by default, the count the per-vertex constants below were measured with."""


@dataclass(frozen=True)
class LatticeOptions:
    """Options of ``lattice_search``.

    Attributes
    ----------
    resolution
        Cell size (workspace units, > 0).
    headings
        Number of lattice headings, 4 or 8.
    algorithm
        ``"astar"`` or ``"dijkstra"``.
    edge_check
        ``"sampled"``: ``edge_samples`` static configurations per edge;
        ``"swept"``: swept-volume check (module notes).
    edge_samples
        Configurations per edge for ``"sampled"`` (2 to ``MAX_EDGE_SAMPLES``, endpoints included).
    """

    resolution: float = 0.1
    headings: int = 8
    algorithm: Algorithm = "astar"
    edge_check: EdgeCheck = "sampled"
    edge_samples: int = DEFAULT_EDGE_SAMPLES

    def __post_init__(self) -> None:
        r = self.resolution
        if isinstance(r, bool) or not isinstance(r, (int, float)) or not math.isfinite(r) or r <= 0:
            raise InputError(f"resolution: expected a positive cell size in workspace units, got {r!r}")
        if self.headings not in (4, 8) or not isinstance(self.headings, (int, np.integer)) or isinstance(self.headings, bool):
            raise InputError(f"headings: expected 4 or 8, got {self.headings!r}")
        if self.algorithm not in ("astar", "dijkstra"):
            raise InputError(f"algorithm: expected 'astar' or 'dijkstra', got {self.algorithm!r}")
        if self.edge_check not in ("sampled", "swept"):
            raise InputError(f"edge_check: expected 'sampled' or 'swept', got {self.edge_check!r}")
        if integer(self.edge_samples, "edge_samples", 2) > MAX_EDGE_SAMPLES:
            raise InputError(
                f"edge_samples: expected at most {MAX_EDGE_SAMPLES:,} configurations per edge (edge_check='swept' is exact), got {self.edge_samples:,}"
            )


@dataclass(frozen=True, eq=False)
class LatticeResult:
    """Outcome of a lattice search.

    Attributes
    ----------
    status
        ``"solved"`` if the path ends within ``GOAL_TOLERANCE`` of the goal
        position and every motion of it passed the swept check; else
        ``"unreachable"``, or ``"unverified"`` (see ``lattice_search``).
    path
        (k, 3) poses from the exact start: the turn onto the lattice (if the
        start heading is off it), lattice poses, then the exact goal. When
        unreachable, the path ends at the reachable vertex closest to the goal
        position (never through an obstacle).
    cost
        Path cost, the mean wheel travel (workspace units).
    goal_error
        Distance from the path's last position to the goal position (workspace units).
    note
        Why the path stops short of the goal (empty when solved).
    vertex_checks, edge_checks
        Lattice vertices and edges checked for collision.
    expansions
        Vertices the searches popped and expanded.
    repaired_edges
        Lattice edges of found paths that passed the lattice's own check but
        not the swept one, and were removed before searching again.
    seconds
        Wall time of checking plus search (s).
    free
        (nx, ny, H) vertex validity, for pictures.
    origin
        Position (x, y) of lattice cell (0, 0).
    """

    status: Status
    path: Array
    cost: float
    goal_error: float
    note: str
    vertex_checks: int
    edge_checks: int
    expansions: int
    repaired_edges: int
    seconds: float
    free: NDArray[np.bool_]
    origin: Array


BYTES_PER_CELL = 1500
"""Peak memory per lattice vertex of checking plus search, bytes (tracemalloc: ~1400 on the
built-in room at resolution 0.05 and 0.1, 4 and 8 headings)."""


CELL_S = 5e-5
"""Time per lattice vertex of checking plus search, seconds (measured ~38 us on the built-in room at 0.025)."""


BYTES_PER_CELL_VERTEX = 500
"""Peak memory per lattice vertex and footprint vertex, bytes, for footprints of many vertices
(tracemalloc: ~400 with a 100-vertex footprint in the built-in room at resolution 0.1 and 0.5)."""

CELL_VERTEX_S = 1e-5
"""Time per lattice vertex and footprint vertex, seconds (measured ~4.3 us with 100 vertices, ~7 us with 5)."""

OBSTACLE_S = 5e-3
"""Time per obstacle of the batched checks whatever the lattice size, seconds (measured ~3.8 ms with
2,005 obstacles at resolution 0.25 and 0.5: one Python pass over the obstacles per batch)."""

CELL_OBSTACLE_S = 2e-6
"""Time per lattice vertex and obstacle, seconds (measured at most ~1.6 us, setup included)."""

CELL_OBSTACLE_BYTES = 16
"""Peak memory per lattice vertex and obstacle, bytes (tracemalloc ~5 with 2,005 obstacles)."""


SWEPT_BATCH_ELEMENTS = 1 << 22
"""Most (point set, axis, point) projections one swept-check call of the footprint kernel computes at once
(~32 MB per float64 temporary). A swept drive tests the hull of 2k points (k footprint vertices) on its
k (2k - 1) pair axes, so a footprint of 100 vertices gets batches of 5 edges, the built-in one of 5 vertices
thousands; without that bound one call for every edge of a heading needed tens of GB."""


SWEPT_ELEMENT_S = 4e-9
"""Time per projection of a swept check (one point of a hull on one of its axes), seconds: measured 0.8-2.6 ns
(cpu time) with footprints of 24, 50 and 100 vertices between two walls, rounded up with a margin for a busy machine."""

SWEPT_ELEMENT_BYTES = 16
"""Peak memory per projection of one swept-check call, bytes: measured ~8.5 (541 MB for the 16 steps of one
90-degree turn of a 100-vertex footprint, the one-edge floor of ``swept_batch_size``), doubled."""

TURN_STEP = math.pi / 32
"""Largest rotation step of the swept turn check, rad (``FootprintKernel``'s default, which ``SE2CSpace`` uses)."""


def _hull_projections(footprint_vertices: int) -> int:
    """Projections of one swept hull: its 2k points on its k (2k - 1) pair axes (k footprint vertices)."""
    points = 2 * footprint_vertices
    return points * points * (points - 1) // 2


def swept_batch_size(footprint_vertices: int, sets_per_edge: int = 1) -> int:
    """Edges per swept-check call so that its projections stay within ``SWEPT_BATCH_ELEMENTS`` (at least one edge).

    ``sets_per_edge`` is the number of hulls one edge is tested as (a turn: its rotation steps).
    """
    return max(1, SWEPT_BATCH_ELEMENTS // max(1, sets_per_edge * _hull_projections(footprint_vertices)))


def _swept_cost(cells: float, headings: int, footprint_vertices: int) -> tuple[float, float]:
    """(peak bytes, seconds) of the swept checks of ``cells`` lattice vertices: one drive and one turn each."""
    steps = rotation_steps(2.0 * math.pi / headings, TURN_STEP)
    per_turn = steps * _hull_projections(footprint_vertices)
    peak = max(SWEPT_BATCH_ELEMENTS, per_turn) * SWEPT_ELEMENT_BYTES
    return float(peak), cells * (per_turn + _hull_projections(footprint_vertices)) * SWEPT_ELEMENT_S


def lattice_cost(
    workspace: Rectangle, options: LatticeOptions, field: str = "resolution", obstacles: int = 0, footprint_vertices: int = 0
) -> Cost:
    """Estimated cost of ``lattice_search`` over ``workspace`` with ``options`` (an upper bound on the vertex count),
    among ``obstacles`` obstacles with a footprint of ``footprint_vertices`` vertices (both grow the checks).

    Swept edges (``edge_check="swept"``) add ``_swept_cost``: cubic in the footprint's vertices, since a swept
    hull of 2k points is tested on all k (2k - 1) of its pair axes. Sampled edges with more than
    ``DEFAULT_EDGE_SAMPLES`` configurations add their extra checks (``_extra_samples``); the cost names
    ``edge_samples`` instead of ``field`` when those make most of the work."""
    res = float(options.resolution)
    counts = (math.floor((workspace.xmax - workspace.xmin) / res) + 2, math.floor((workspace.ymax - workspace.ymin) / res) + 2, options.headings)
    cells = math.prod(float(count) for count in counts)  # in floats: a tiny resolution gives inf, refused as such
    per_cell_bytes = max(BYTES_PER_CELL, BYTES_PER_CELL_VERTEX * footprint_vertices) + CELL_OBSTACLE_BYTES * obstacles
    per_cell_s = max(CELL_S, CELL_VERTEX_S * footprint_vertices) + CELL_OBSTACLE_S * obstacles
    swept_bytes, swept_s = _swept_cost(cells, options.headings, footprint_vertices) if options.edge_check == "swept" else (0.0, 0.0)
    samples_s = cells * per_cell_s * _extra_samples(options)
    memory = cells * per_cell_bytes + swept_bytes  # sampled edges are checked in batches of at most one pose per vertex
    work = cells * per_cell_s + obstacles * OBSTACLE_S + swept_s + samples_s
    named = "edge_samples" if samples_s > 0.5 * work else field
    return Cost(named, cells_text(counts, "lattice"), memory, work)


def _extra_samples(options: LatticeOptions) -> float:
    """The static checks per lattice vertex beyond those the per-vertex constants were measured with, as a fraction of them.

    A vertex is checked once, and its forward drive and its turn at ``edge_samples`` configurations each
    when sampled: 2 S + 1 poses against 2 ``DEFAULT_EDGE_SAMPLES`` + 1. Zero for swept edges and for S at
    most the default.
    """
    if options.edge_check != "sampled":
        return 0.0
    return max(0.0, (2 * options.edge_samples + 1) / (2 * DEFAULT_EDGE_SAMPLES + 1) - 1.0)


def any_hit_in_batches(hits: Callable[[Array, Array], NDArray[np.bool_]], a: Array, b: Array, size: int) -> NDArray[np.bool_]:
    """(N,) whether ``hits(a[s], b[s])``, a kernel's (n, M) obstacle hits, has a hit in row s, ``size`` rows per call."""
    if len(a) == 0:
        return np.zeros(0, dtype=bool)
    return np.concatenate([np.any(hits(a[s : s + size], b[s : s + size]), axis=1) for s in range(0, len(a), size)])


PROGRESS_PASSES = 4
"""Passes over the lattice vertices that ``lattice_search`` reports: vertex checks, drives, turns, search."""

PROGRESS_REPORTS = 100
"""Reports per pass of the search, at most (one per closed vertex would cost more than the search)."""


class _Progress:
    """A ``ProgressCallback`` fed monotone, bounded counts: ``PROGRESS_PASSES`` passes over ``vertices`` vertices."""

    def __init__(self, callback: ProgressCallback | None, vertices: int) -> None:
        self._callback, self.vertices = callback, vertices
        self.total = PROGRESS_PASSES * vertices
        self._done = -1
        self._stride = max(1, vertices // PROGRESS_REPORTS)

    def reach(self, done: int) -> None:
        """Report ``done`` of ``total``, clipped to [what was reported, total]; nothing if that is no further."""
        done = min(self.total, done)
        if self._callback is not None and done > self._done:
            self._done = done
            self._callback(done, self.total)

    def passed(self, passes: float) -> None:
        """Report ``passes`` whole passes (a fraction for part of one)."""
        self.reach(int(passes * self.vertices))

    def searched(self, closed: int) -> None:
        """Report the search's ``closed`` vertices, every ``PROGRESS_REPORTS``-th of a pass."""
        if closed % self._stride == 0:
            self.reach((PROGRESS_PASSES - 1) * self.vertices + closed)

    def finish(self) -> None:
        """Report ``total``."""
        self.reach(self.total)


def _axis(start: float, low: float, high: float, resolution: float) -> tuple[int, int]:
    """Index range [lo, hi] of lattice coordinates start + i * resolution inside [low, high]."""
    return math.ceil((low - start) / resolution - 1e-9), math.floor((high - start) / resolution + 1e-9)


class _Lattice:
    """Lattice geometry and vectorized validity of all vertices and edges."""

    def __init__(self, cspace: SE2CSpace, start: Array, start_heading: int, options: LatticeOptions, progress: ProgressCallback | None) -> None:
        self.options = options
        h, res = options.headings, float(options.resolution)
        ws = cspace.workspace
        ix, iy = _axis(start[0], ws.xmin, ws.xmax, res), _axis(start[1], ws.ymin, ws.ymax, res)
        self.origin = np.array([start[0] + ix[0] * res, start[1] + iy[0] * res])
        self.shape = (ix[1] - ix[0] + 1, iy[1] - iy[0] + 1, h)
        require_grid_fits(math.prod(self.shape), BYTES_PER_CELL, "resolution")
        self.progress = _Progress(progress, math.prod(self.shape))
        self.progress.reach(0)
        self.start = (-ix[0], -iy[0], start_heading)
        angles = 2.0 * math.pi * np.arange(h) / h
        self.theta = angles
        self.step = np.column_stack([np.round(np.cos(angles)), np.round(np.sin(angles))]).astype(np.int64)
        self.turn_cost = 0.5 * cspace.robot.wheel_base * 2.0 * math.pi / h
        i, j, k = np.meshgrid(*(np.arange(n) for n in self.shape), indexing="ij")
        self.poses = np.stack([self.origin[0] + i * res, self.origin[1] + j * res, angles[k]], axis=-1)
        self.free: NDArray[np.bool_] = ~np.any(cspace.kernel.pose_hits(self.poses.reshape(-1, 3)), axis=1).reshape(self.shape)
        self.progress.passed(1)
        self.forward_free, self.forward_checks = self._forward_edges(cspace)
        self.left_free, self.left_checks = self._left_edges(cspace)

    def pose(self, node: tuple[int, int, int]) -> Array:
        return self.poses[node]

    def nearest_cell(self, xy: Array) -> NDArray[np.int64]:
        """The (i, j) index of the lattice cell nearest the position ``xy`` (workspace units), clipped to the lattice."""
        cell = np.round((np.asarray(xy, dtype=float) - self.origin) / float(self.options.resolution)).astype(np.int64)
        return np.clip(cell, 0, np.array(self.shape[:2]) - 1)

    def near_goal(self, cell: tuple[int, ...], goal_cell: NDArray[np.int64]) -> bool:
        """Whether the cell of ``cell``, an (i, j) or a node (i, j, k), is within ``NEAR_GOAL_CELLS`` of ``goal_cell`` on each axis."""
        return max(abs(int(cell[0]) - int(goal_cell[0])), abs(int(cell[1]) - int(goal_cell[1]))) <= NEAR_GOAL_CELLS

    def _forward_edges(self, cspace: SE2CSpace) -> tuple[NDArray[np.bool_], int]:
        """(nx, ny, H): the edge from (i, j, k) forward to (i, j, k) + step[k] is free."""
        nx, ny, h = self.shape
        out = np.zeros(self.shape, dtype=bool)
        checks = 0
        for k in range(h):
            dx, dy = self.step[k]
            i0 = np.arange(max(0, -dx), nx - max(0, dx))
            j0 = np.arange(max(0, -dy), ny - max(0, dy))
            ii, jj = np.meshgrid(i0, j0, indexing="ij")
            both = self.free[ii, jj, k] & self.free[ii + dx, jj + dy, k]
            a = self.poses[ii[both], jj[both], k]
            b = self.poses[ii[both] + dx, jj[both] + dy, k]
            out[ii[both], jj[both], k] = self._check_translation(cspace, a, b)
            checks += len(a)
            self.progress.passed(1 + (k + 1) / h)
        return out, checks

    def _left_edges(self, cspace: SE2CSpace) -> tuple[NDArray[np.bool_], int]:
        """(nx, ny, H): the turn from heading k to k + 1 at (i, j) is free."""
        h = self.shape[2]
        both = self.free & np.roll(self.free, -1, axis=2)
        out = np.zeros(self.shape, dtype=bool)
        checks = 0
        for k in range(h):  # one heading per batch, for progress
            ii, jj = np.nonzero(both[:, :, k])
            out[ii, jj, k] = self._check_turn(cspace, self.poses[ii, jj, k], 2.0 * math.pi / h)
            checks += len(ii)
            self.progress.passed(2 + (k + 1) / h)
        return out, checks

    def _check_translation(self, cspace: SE2CSpace, a: Array, b: Array) -> NDArray[np.bool_]:
        if self.options.edge_check == "swept":
            return ~any_hit_in_batches(cspace.kernel.translation_hits, a, b, swept_batch_size(len(cspace.robot.footprint)))
        return self._samples_free(cspace, a, b - a)

    def _check_turn(self, cspace: SE2CSpace, a: Array, turn: float) -> NDArray[np.bool_]:
        if self.options.edge_check == "swept":
            steps = rotation_steps(turn, cspace.kernel.max_turn_step)
            size = swept_batch_size(len(cspace.robot.footprint), steps)
            return ~any_hit_in_batches(cspace.kernel.rotation_hits, a, np.full(len(a), turn), size)
        return self._samples_free(cspace, a, np.broadcast_to(np.array([0.0, 0.0, turn]), a.shape))

    def _samples_free(self, cspace: SE2CSpace, a: Array, delta: Array) -> NDArray[np.bool_]:
        """(E,) whether the ``edge_samples`` static poses ``a + t delta``, t in [0, 1], of each edge (E, 3) are all free.

        Edges are checked in batches of at most one pose per lattice vertex (at least one edge), so that
        no batch holds more poses than the vertex check did, whatever ``edge_samples``.
        """
        t = np.linspace(0.0, 1.0, self.options.edge_samples)

        def sample_hits(start: Array, step: Array) -> NDArray[np.bool_]:
            samples = start[:, None] + t[None, :, None] * step[:, None]
            return np.any(cspace.kernel.pose_hits(samples.reshape(-1, 3)), axis=1).reshape(len(start), len(t))

        return ~any_hit_in_batches(sample_hits, a, delta, max(1, math.prod(self.shape) // len(t)))

    def block(self, a: tuple[int, int, int], b: tuple[int, int, int]) -> None:
        """Remove the edge between neighbours ``a`` and ``b`` (either way round)."""
        h = self.shape[2]
        if a[2] != b[2]:
            low = a if (a[2] + 1) % h == b[2] else b  # the turn from heading low[2] to low[2] + 1
            self.left_free[low] = False
            return
        dx, dy = (int(v) for v in self.step[a[2]])
        forward = (b[0] - a[0], b[1] - a[1]) == (dx, dy)
        self.forward_free[a if forward else b] = False

    def neighbours(self, node: tuple[int, int, int]) -> list[tuple[tuple[int, int, int], float]]:
        """Free successors of ``node`` with their move costs."""
        i, j, k = node
        nx, ny, h = self.shape
        dx, dy = (int(v) for v in self.step[k])
        move = self.options.resolution * math.hypot(dx, dy)
        out = []
        if 0 <= i + dx < nx and 0 <= j + dy < ny and self.forward_free[i, j, k]:
            out.append(((i + dx, j + dy, k), move))
        if 0 <= i - dx < nx and 0 <= j - dy < ny and self.forward_free[i - dx, j - dy, k]:
            out.append(((i - dx, j - dy, k), move))
        if self.left_free[i, j, k]:
            out.append(((i, j, (k + 1) % h), self.turn_cost))
        if self.left_free[i, j, (k - 1) % h]:
            out.append(((i, j, (k - 1) % h), self.turn_cost))
        return out


GOAL = (-1, -1, -1)
"""The search's virtual goal node: reached from any lattice vertex near the goal by one swept-checked final motion."""


NEAR_GOAL_CELLS = 1
"""The final motion is tried from every vertex whose cell is within this many cells (each axis) of the
goal's nearest cell: the 3 x 3 block around it, every heading."""


@dataclass(frozen=True, eq=False)
class _Search:
    """Where an A* / Dijkstra run on the lattice ended."""

    nodes: list[tuple[int, int, int]]
    arrival: Array | None
    """The exact goal pose the final motion reaches from ``nodes[-1]``; None when no final motion is free."""
    expansions: int


class _FinalMotions:
    """The swept-checked final motion from each lattice vertex to the exact goal, checked once per ``lattice_search``.

    It depends on the vertex and the goal only, not on the lattice edges a
    repair round removes, so every round after the first reuses the answers.
    """

    def __init__(self, lattice: _Lattice, cspace: SE2CSpace, goal: Array) -> None:
        self._lattice, self._cspace, self._goal = lattice, cspace, goal
        self._known: dict[tuple[int, int, int], Array | None] = {}

    def from_vertex(self, node: tuple[int, int, int]) -> Array | None:
        """The goal pose the final motion from ``node`` reaches (``connect_to_goal``), or None if it collides."""
        if node not in self._known:
            self._known[node] = connect_to_goal(self._cspace, self._lattice.pose(node), self._goal)
        return self._known[node]


def _search(lattice: _Lattice, cspace: SE2CSpace, goal: Array, options: LatticeOptions, finals: _FinalMotions) -> _Search:
    """A* or Dijkstra from the lattice start to the exact goal, else to the reachable vertex closest to it.

    Every vertex of the cells around the goal (``NEAR_GOAL_CELLS``) is a way
    out: when the search pops one, the final motion from it is checked, and
    if free the virtual ``GOAL`` is queued at the cost through it. The
    heuristic is the straight-line distance to the goal position: every move,
    the final one included, costs at least the distance it covers, so it is
    admissible and consistent, and the first time ``GOAL`` is popped its path
    is the cheapest through those vertices. When no such final motion is free,
    every reachable vertex is tried (``_farther_arrival``).
    """
    goal_xy = goal[:2]
    goal_cell = lattice.nearest_cell(goal_xy)
    cell_xy = lattice.poses[:, :, 0, :2]
    gaps: list[list[float]] = np.hypot(cell_xy[..., 0] - goal_xy[0], cell_xy[..., 1] - goal_xy[1]).tolist()  # per cell, for fast lookups

    def h_cost(node: tuple[int, int, int]) -> float:
        return 0.0 if options.algorithm == "dijkstra" else gaps[node[0]][node[1]]

    start = lattice.start
    cost = {start: 0.0}
    parent: dict[tuple[int, int, int], tuple[int, int, int]] = {}
    arrivals: dict[tuple[int, int, int], Array] = {}
    closed: set[tuple[int, int, int]] = set()
    order = 0  # ties pop first-queued first, and nodes are never compared
    queue = [(h_cost(start), 0.0, order, start)]
    best, best_gap = start, math.inf
    while queue:
        _, g, _, node = heapq.heappop(queue)
        if node == GOAL:
            end = parent[GOAL]
            return _Search(_chain(parent, end), arrivals[end], len(closed))
        if node in closed:
            continue
        closed.add(node)
        lattice.progress.searched(len(closed))
        gap = gaps[node[0]][node[1]]
        if gap < best_gap - 1e-12:
            best, best_gap = node, gap
        if lattice.near_goal(node, goal_cell):
            arrival = finals.from_vertex(node)
            if arrival is not None:
                total = g + cspace.path_length(np.vstack([lattice.pose(node), arrival]))
                if total < cost.get(GOAL, math.inf) - 1e-12:
                    cost[GOAL], parent[GOAL], arrivals[node] = total, node, arrival
                    order += 1
                    heapq.heappush(queue, (total, total, order, GOAL))
        for nxt, step in lattice.neighbours(node):
            total = g + step
            if nxt not in closed and total < cost.get(nxt, math.inf) - 1e-12:
                cost[nxt] = total
                parent[nxt] = node
                order += 1
                heapq.heappush(queue, (total + h_cost(nxt), total, order, nxt))
    farther = _farther_arrival(lattice, cspace, goal, cost, closed, finals)
    if farther is not None:
        return _Search(_chain(parent, farther[0]), farther[1], len(closed))
    return _Search(_chain(parent, best), None, len(closed))


def _farther_arrival(
    lattice: _Lattice,
    cspace: SE2CSpace,
    goal: Array,
    cost: dict[tuple[int, int, int], float],
    closed: set[tuple[int, int, int]],
    finals: _FinalMotions,
) -> tuple[tuple[int, int, int], Array] | None:
    """The cheapest final motion from any reachable vertex, once none near the goal has one.

    The search has then closed every reachable vertex, each at its least
    cost. A final motion drives the footprint straight to the goal position,
    facing it or backing onto it, so a vertex whose both drives collide
    (one vectorized exact check each) has none. The others are tried in the
    order of the lower bound cost + distance, until that bound reaches the
    cheapest total found.
    """
    nodes = [n for n in cost if n in closed]  # in the order the search reached them
    poses = np.array([lattice.pose(n) for n in nodes])
    offset = goal[:2] - poses[:, :2]
    bearing = np.arctan2(offset[:, 1], offset[:, 0])
    ends = np.broadcast_to(goal[:2], poses[:, :2].shape)
    drive_free = np.zeros(len(nodes), dtype=bool)
    for heading in (bearing, bearing + math.pi):
        start = np.column_stack([poses[:, :2], heading])
        ends_at = np.column_stack([ends, heading])
        drive_free |= ~any_hit_in_batches(cspace.kernel.translation_hits, start, ends_at, swept_batch_size(len(cspace.robot.footprint)))
    bound = np.array([cost[n] for n in nodes]) + np.hypot(offset[:, 0], offset[:, 1])
    best: tuple[float, tuple[int, int, int], Array] | None = None
    for index in np.flatnonzero(drive_free)[np.argsort(bound[drive_free], kind="stable")]:
        if best is not None and bound[index] >= best[0]:
            break
        arrival = finals.from_vertex(nodes[index])
        if arrival is not None:
            total = cost[nodes[index]] + cspace.path_length(np.vstack([poses[index], arrival]))
            if best is None or total < best[0]:
                best = (total, nodes[index], arrival)
    return None if best is None else (best[1], best[2])


def _chain(parent: dict[tuple[int, int, int], tuple[int, int, int]], end: tuple[int, int, int]) -> list[tuple[int, int, int]]:
    nodes = [end]
    while nodes[-1] in parent:
        nodes.append(parent[nodes[-1]])
    return nodes[::-1]


def _where(xy: Array) -> str:
    return f"({xy[0]:.6g}, {xy[1]:.6g})"


MAX_REPAIRS = 100
"""Most searches of one ``lattice_search``: each removes the lattice edges of its path that the exact check refuses."""


def _refused_edges(cspace: SE2CSpace, lattice: _Lattice, nodes: list[tuple[int, int, int]]) -> list[tuple[tuple[int, int, int], tuple[int, int, int]]]:
    """The edges of a lattice path whose motion the exact swept check (``SE2CSpace.is_motion_valid``) refuses."""
    return [(a, b) for a, b in zip(nodes[:-1], nodes[1:]) if not cspace.is_motion_valid(lattice.pose(a), lattice.pose(b))]


def _direct_motion(cspace: SE2CSpace, lattice: _Lattice, start: Array, goal: Array) -> Array | None:
    """The path ``[start, goal pose]`` of one swept-checked turn-drive-turn motion from the exact start, or None.

    The exact start is a way out like the lattice vertices around the goal, so
    it is tried only when its cell is one of them (``NEAR_GOAL_CELLS``): a
    start at (or beside) the goal then neither turns onto the lattice nor
    leaves its cell. A start on a lattice heading is the lattice's start
    vertex, whose final motion the search tries itself.
    """
    on_lattice = abs(float(wrap_angle(lattice.pose(lattice.start)[2] - start[2]))) <= ANGLE_EPS
    if on_lattice or not lattice.near_goal(lattice.start, lattice.nearest_cell(goal[:2])):
        return None
    arrival = connect_to_goal(cspace, start, goal)
    return None if arrival is None else np.vstack([start, arrival])


def lattice_search(scenario: Scenario, options: LatticeOptions = LatticeOptions(), progress: ProgressCallback | None = None) -> LatticeResult:
    """Plan from the exact start to the exact goal position through the SE(2) lattice of ``scenario``.

    The start turns in place onto the lattice, the lattice search runs, and
    a final motion from a vertex near the goal drives to the goal position;
    both extra motions are swept-checked (module notes and
    ``motionlab.planning.lattice.connections``). Every edge of the path found
    is then checked swept as well: with ``edge_check="sampled"`` an edge may
    pass its samples and still collide between them, and such edges leave
    the lattice and the search repeats (at most ``MAX_REPAIRS`` times).

    Parameters
    ----------
    scenario
        A differential-drive scenario with a valid start and goal.
    options
        Lattice and search options.
    progress
        Called as ``progress(done, total)`` with ``total`` = ``PROGRESS_PASSES``
        times the lattice's vertex count, ``done`` never decreasing and
        ``total`` last (module notes).

    Returns
    -------
    LatticeResult
        ``status="solved"`` when the path ends within ``GOAL_TOLERANCE`` of
        the goal position and every motion of it passed the swept check;
        ``"unreachable"`` with the best reachable path and a ``note`` saying
        why; ``"unverified"`` when ``MAX_REPAIRS`` searches all found paths
        with refused edges. Never raises for those.

    Raises
    ------
    InputError
        A ``scenario`` that is not a ``Scenario`` or ``options`` not a ``LatticeOptions``, bad options,
        a ``progress`` that is not callable, or an invalid start
        or goal (``ScenarioError``; the message says what collides).
    """
    t0 = time.perf_counter()
    progress_callback(progress)
    require_type(scenario, Scenario, "scenario", "a Scenario")
    require_type(options, LatticeOptions, "options", "a LatticeOptions")
    if not isinstance(scenario.robot, DiffDrive):
        raise InputError("robot: lattice search needs a differential-drive robot")
    cspace = SE2CSpace(scenario)
    require_valid_endpoints(cspace, scenario.name, scenario.start, scenario.goal)
    start = np.asarray(scenario.start, dtype=float)
    goal = np.asarray(scenario.goal, dtype=float)
    goal_xy = goal[:2]
    heading = turn_onto_lattice(cspace, start, options.headings)
    lattice = _Lattice(cspace, start, 0 if heading is None else heading, options, progress)
    status: Status = "unreachable"
    repaired, expansions = 0, 0
    if heading is None:
        path = start[None].copy()
        note = f"the turn in place from the start heading {start[2]:.6g} rad to both adjacent lattice headings is blocked"
    else:
        finals = _FinalMotions(lattice, cspace, goal)
        for _ in range(MAX_REPAIRS):
            search = _search(lattice, cspace, goal, options, finals)
            expansions += search.expansions
            refused = _refused_edges(cspace, lattice, search.nodes)
            if not refused:
                break
            for a, b in refused:
                lattice.block(a, b)
            repaired += len(refused)
        path = np.vstack([start[None], [lattice.pose(n) for n in search.nodes]])
        gap = float(np.hypot(*(path[-1, :2] - goal_xy)))
        if refused:
            status = "unverified"
            note = f"{MAX_REPAIRS} searches found only paths through edges the swept check refuses ({repaired} removed); try --edge-check swept"
        elif search.arrival is not None:  # connect_to_goal ends exactly at the goal position
            path = np.vstack([path, search.arrival[None]])
            status, note = "solved", ""
        else:
            note = (
                f"no reachable lattice vertex reaches the goal {_where(goal_xy)} by one free turn-drive-turn motion; "
                f"the path ends at the reachable vertex closest to it, {_where(path[-1])}, {gap:.6g} away"
            )
    direct = _direct_motion(cspace, lattice, start, goal)
    if direct is not None and (status != "solved" or cspace.path_length(direct) < cspace.path_length(path) - 1e-12):
        path, status, note = direct, "solved", ""
    path[:, 2] = wrap_angle(path[:, 2])
    path = path[np.r_[True, np.any(np.abs(np.diff(path, axis=0)) > 1e-12, axis=1)]]  # drop repeated poses
    goal_error = float(np.hypot(*(path[-1, :2] - goal_xy)))
    lattice.progress.finish()
    return LatticeResult(
        status=status,
        path=path,
        cost=cspace.path_length(path),
        goal_error=goal_error,
        note=note,
        vertex_checks=int(lattice.free.size),
        edge_checks=lattice.forward_checks + lattice.left_checks,
        expansions=expansions,
        repaired_edges=repaired,
        seconds=time.perf_counter() - t0,
        free=lattice.free,
        origin=lattice.origin,
    )
