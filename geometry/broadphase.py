"""Which of N vehicles collide: a uniform spatial grid, all pairs, and fcl's dynamic AABB tree.

All three return the same ``CollisionPairs``: every pair (i, j), i < j, of
vehicles whose closed polygons share a point, sorted. The grid and all-pairs
methods share one narrow phase: a bounding-circle prefilter
(|c_i - c_j| <= R_i + R_j), then the exact polygon test of
``motionlab.geometry.polygons`` (edge pairs, then containment). Between the two sits
a cheap axis-aligned bounding-box check of the placed polygons, which
removes most side-by-side neighbours in adjacent lanes (their circles
overlap, their boxes do not).

Spatial grid (uniform hashing; Teschner et al. 2003, "Optimized spatial
hashing for collision detection of deformable objects"). With spacing ``d``
a reference point (x, y) falls in cell (i, j) = (round(x/d), round(y/d)),
rounding halves up: i = floor(x/d + 1/2). Two vehicles can only touch when
their reference points are at most 2R apart (R = the fleet's largest
circumradius), and then their cell indices differ by at most
k = ceil(2R/d) on each axis: the candidates are the pairs in cells at most
k apart, a (2k + 1)^2 neighbourhood. The default d = 2R gives k = 1: the
cell and its 8 neighbours.

The neighbourhood is not scanned cell by cell. Cells are grouped into
super-cells of k x k cells; two cells at most k apart lie in the same or in
adjacent super-cells, so each vehicle looks up only the 3 x 3 super-cells
around its own (one ``searchsorted`` per offset, for all vehicles at once)
and keeps the partners whose cells are at most k apart. A super-cell is
k d wide, between 2R and 2R + d, so for d <= 2R a vehicle examines only
the vehicles within 3 (2R + d) <= 12 R of it, however small d is: the work
per vehicle does not grow with (2k + 1)^2. Candidates are handed to the
narrow phase in blocks of about ``PAIR_BLOCK`` pairs, so a coarse d (many
vehicles per cell) costs time, not memory.

Bounds, with r the fleet's smallest inradius, when no vehicles collide:

- *One vehicle per cell when d < r*sqrt(2).* Two reference points in one
  cell are less than d*sqrt(2) apart; with d*sqrt(2) < 2r their inscribed
  disks of radius r would overlap, so the vehicles would collide.
- *Packing bound on a W x H section.* The inscribed disks are disjoint and
  lie in the section grown by r on each side, so at most
  (W + 2r)(H + 2r) / (pi r^2) ~ W*H / (pi r^2) vehicles have their
  reference point in it. Applied to the 3 k d square of super-cells this bounds
  the vehicles examined per vehicle by a constant, so the grid's work is
  O(N) after an O(N log N) sort.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field

import fcl
import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.fcl_shapes import collision_request, fcl_geometry
from motionlab.geometry.polygons import padded_polygons_collide
from motionlab.geometry.shapes import ConvexPolygon
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import IntArray
from motionlab.geometry.validation import finite_array, positive_float, require_type
from motionlab.geometry.vehicles import Fleet

PAIR_BLOCK = 4_000_000
"""About how many candidate pairs one vectorized narrow-phase block holds, in ``all_pairs_collisions``
and ``SpatialGrid.collisions`` (bounds their memory: ~60-80 bytes per pair)."""

MAX_CELL_INDEX = 2.0**30
"""Largest cell index |i| the grid accepts: keys (index pairs) stay far inside int64, and x/d keeps
23 bits of fraction, so rounding never moves a vehicle to the wrong cell."""

SUPER_CELL_OFFSETS = ((0, 0), (0, 1), (1, -1), (1, 0), (1, 1))
"""Offsets (rows, columns) of the super-cells a vehicle's super-cell is paired with: itself and the
four after it in key order, so each pair of neighbouring super-cells is met once."""


@dataclass(frozen=True)
class CollisionPairs:
    """Colliding vehicle pairs and the work it took to find them.

    Attributes
    ----------
    pairs
        (P, 2) int64 rows (i, j) with i < j, sorted lexicographically.
    candidates
        Pairs the broadphase handed to the narrow phase.
    exact_tests
        Exact polygon tests made (candidates left after the circle and box
        prefilters; for fcl, the pairs whose AABBs overlap).
    """

    pairs: IntArray
    candidates: int
    exact_tests: int

    def as_set(self) -> set[tuple[int, int]]:
        """The pairs as a set of (i, j) tuples."""
        return {(int(i), int(j)) for i, j in self.pairs}


def _sorted_pairs(first: IntArray, second: IntArray) -> IntArray:
    pairs = np.stack([np.minimum(first, second), np.maximum(first, second)], axis=1).astype(np.int64)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]


def _narrow_phase(fleet: Fleet, poses: NDArray[np.float64], blocks: Iterable[tuple[IntArray, IntArray]]) -> CollisionPairs:
    """Circle prefilter, box prefilter, then the exact polygon test, on each block of pairs (first[p], second[p])."""
    polygons = fleet.polygons(poses)
    low, high = polygons.min(axis=1), polygons.max(axis=1)  # padding repeats real vertices
    found, candidates, exact_tests = [], 0, 0
    for first, second in blocks:
        offset = poses[first, :2] - poses[second, :2]
        reach = fleet.radii[first] + fleet.radii[second]
        close = np.einsum("pk,pk->p", offset, offset) <= reach * reach
        i, j = first[close], second[close]
        boxes_overlap = np.all((low[i] <= high[j]) & (low[j] <= high[i]), axis=1)
        i, j = i[boxes_overlap], j[boxes_overlap]
        hits = padded_polygons_collide(polygons[i], fleet.counts[i], polygons[j], fleet.counts[j])
        found.append(np.stack([i[hits], j[hits]], axis=1))
        candidates += len(first)
        exact_tests += len(i)
    pairs = np.concatenate(found) if found else np.empty((0, 2), dtype=np.int64)
    return CollisionPairs(_sorted_pairs(pairs[:, 0], pairs[:, 1]), candidates, exact_tests)


def _expand_ranges(owners: IntArray, lo: IntArray, hi: IntArray) -> tuple[IntArray, IntArray]:
    """(owners[n], position) for every position in [lo[n], hi[n]) of every n, vectorized."""
    counts = hi - lo
    first = np.cumsum(counts) - counts
    return np.repeat(owners, counts), np.repeat(lo - first, counts) + np.arange(int(counts.sum()))


@dataclass(frozen=True, init=False)
class SpatialGrid:
    """A uniform grid broadphase for vehicles (see the module docstring for the bounds).

    Parameters
    ----------
    circumradius
        R > 0: every vehicle lies within R of its reference point (m).
    inradius
        r, 0 < r <= R: every vehicle contains the disk of radius r about its
        reference point (m).
    spacing
        Cell size d > 0 (m); None picks d = 2R (3 x 3 neighbourhood).

    Raises
    ------
    InputError
        If R or r is not positive, R < r, or d <= 0.
    """

    circumradius: float
    inradius: float
    spacing: float
    """d (m), resolved at construction: never None on an instance."""
    reach: int = field(init=False)

    # A hand-written __init__ so that ``spacing`` may be None as an argument yet is a float on every
    # instance (the generated one would type the attribute float | None).
    def __init__(self, circumradius: float, inradius: float, spacing: float | None = None) -> None:
        circumradius = positive_float(circumradius, "grid.circumradius")
        inradius = positive_float(inradius, "grid.inradius")
        if circumradius < inradius:
            raise InputError(
                f"grid: circumradius R = {circumradius} is smaller than inradius r = {inradius}; "
                "a vehicle inside a circle of radius R cannot contain a disk of radius r > R"
            )
        spacing = 2.0 * circumradius if spacing is None else positive_float(spacing, "grid.spacing (d)")
        object.__setattr__(self, "circumradius", circumradius)
        object.__setattr__(self, "inradius", inradius)
        object.__setattr__(self, "spacing", spacing)
        object.__setattr__(self, "reach", math.ceil(2.0 * circumradius / spacing))

    @classmethod
    def for_fleet(cls, fleet: Fleet, spacing: float | None = None) -> SpatialGrid:
        """A grid sized from the fleet's largest circumradius and smallest inradius."""
        return cls(fleet.circumradius, fleet.inradius, spacing)

    @property
    def cells_checked(self) -> int:
        """(2 ceil(2R/d) + 1)^2: the cells around each vehicle's own cell whose vehicles are its candidates.

        The search examines 3 x 3 super-cells of k x k cells, not these cells one by one (module notes).
        """
        return (2 * self.reach + 1) ** 2

    @property
    def single_occupancy(self) -> bool:
        """Whether d < r sqrt(2), so a cell holds at most one vehicle when none collide."""
        return bool(self.spacing < self.inradius * math.sqrt(2.0))

    def max_vehicles(self, width: float, height: float) -> int:
        """Most non-colliding vehicles with reference points on a ``width`` x ``height`` section (m).

        floor((W + 2r)(H + 2r) / (pi r^2)): their inscribed disks are
        disjoint and lie in the section grown by r.
        """
        w = positive_float(width, "width")
        h = positive_float(height, "height")
        r = self.inradius
        return math.floor((w + 2 * r) * (h + 2 * r) / (math.pi * r * r))

    def cells(self, centers: NDArray[np.float64]) -> IntArray:
        """(N, 2) cell indices (floor(x/d + 1/2), floor(y/d + 1/2)) of reference points (N, 2).

        Raises
        ------
        InputError
            Naming ``grid.spacing (d)`` when an index would pass ``MAX_CELL_INDEX``:
            d is too fine for coordinates that large.
        """
        points = finite_array(centers, "centers", (None, 2))
        scaled = np.floor(points / self.spacing + 0.5)
        if len(scaled) and np.abs(scaled).max() > MAX_CELL_INDEX:
            largest = float(np.abs(points).max())
            raise InputError(
                f"d = {self.spacing:g} m is too fine for reference points up to {largest:g} m from the origin: "
                f"their cell indices would pass 2^30; use d >= {2.0 * largest / MAX_CELL_INDEX:.2g} m",
                field="grid.spacing (d)",
            )
        return scaled.astype(np.int64)

    def _partner_ranges(self, cells: IntArray) -> tuple[IntArray, IntArray, IntArray]:
        """Sort-based hashing of super-cells (module notes): (order, lo, hi).

        ``order`` sorts the vehicles by super-cell key. For offset o of
        ``SUPER_CELL_OFFSETS`` and the n-th vehicle in that order, its
        partners in that super-cell are order[lo[o, n]:hi[o, n]]; in its own
        super-cell only those after it, so each pair appears once.
        """
        n, k = len(cells), self.reach
        supers = cells // k
        rows = supers[:, 0] - supers[:, 0].min()
        columns = supers[:, 1] - supers[:, 1].min() + 1
        stride = int(columns.max()) + 2  # neighbouring keys never wrap into another row
        order = np.argsort(rows * stride + columns, kind="stable")
        keys = (rows * stride + columns)[order]
        targets = keys[None] + np.array([di * stride + dj for di, dj in SUPER_CELL_OFFSETS])[:, None]
        hi = np.searchsorted(keys, targets, side="right")
        lo = np.vstack([np.arange(1, n + 1), np.searchsorted(keys, targets[1:], side="left")])
        return order, lo, np.maximum(hi, lo)

    def _candidate_blocks(self, centers: NDArray[np.float64]) -> Iterator[tuple[IntArray, IntArray]]:
        """Unordered candidate pairs as blocks of two index arrays, about ``PAIR_BLOCK`` pairs each; each pair appears once.

        The partner ranges of ``_partner_ranges`` are expanded a run of
        vehicles at a time and cut down to the cells at most k apart.
        """
        cells = self.cells(centers)
        n, k = len(cells), self.reach
        if n < 2:
            return
        order, lo, hi = self._partner_ranges(cells)
        done = np.cumsum((hi - lo).sum(axis=0))
        start = 0
        while start < n:
            before = int(done[start - 1]) if start else 0
            stop = max(start + 1, int(np.searchsorted(done, before + PAIR_BLOCK, side="right")))
            owners = np.tile(order[start:stop], len(SUPER_CELL_OFFSETS))
            first, partner = _expand_ranges(owners, lo[:, start:stop].ravel(), hi[:, start:stop].ravel())
            second = order[partner]
            if k > 1:  # with k = 1 a super-cell is one cell, and neighbouring cells are 1 apart
                near = np.all(np.abs(cells[first] - cells[second]) <= k, axis=1)
                first, second = first[near], second[near]
            yield first, second
            start = stop

    def candidate_pairs(self, centers: NDArray[np.float64]) -> IntArray:
        """(P, 2) sorted pairs (i, j), i < j, of reference points (N, 2) in cells at most ``reach`` apart.

        Sort-based hashing over super-cells of k x k cells (module notes):
        one ``searchsorted`` per super-cell offset over all vehicles at once,
        whatever d; no loop over vehicles or cells.
        """
        runs = list(self._candidate_blocks(centers))
        if not runs:
            return np.empty((0, 2), dtype=np.int64)
        return _sorted_pairs(np.concatenate([f for f, _ in runs]), np.concatenate([s for _, s in runs]))

    def collisions(self, fleet: Fleet, poses: NDArray[np.float64]) -> CollisionPairs:
        """Colliding pairs of ``fleet`` at ``poses`` (N, 3): grid, circle prefilter, exact polygons.

        Raises
        ------
        InputError
            If the poses are malformed or the fleet has a vehicle larger than
            this grid's circumradius.
        """
        pose_array = fleet.check_poses(poses)
        if fleet.circumradius > self.circumradius:
            raise InputError(
                f"grid: built for circumradius {self.circumradius} m but the fleet has a vehicle of "
                f"circumradius {fleet.circumradius} m"
            )
        return _narrow_phase(fleet, pose_array, self._candidate_blocks(pose_array[:, :2]))


def naive_segment_tests(vertex_counts: Sequence[int] | IntArray) -> int:
    """Segment tests the naive all-pairs check makes on N polygons with ``vertex_counts`` (m_1, ..., m_N).

    Every one of the N (N - 1) / 2 pairs is tested edge pair by edge pair
    (``motionlab.geometry.polygons.polygons_collide``: m_i m_j segment tests), so
    the total is sum_{i<j} m_i m_j = ((sum m)^2 - sum m^2) / 2, which is
    N (N - 1) m^2 / 2 when every polygon has m vertices. Containment tests
    (at most 2 per pair) and prefilters are not counted.

    Raises
    ------
    InputError
        If a count is not an integer >= 3.
    """
    counts = np.asarray(vertex_counts)
    if counts.ndim != 1 or not np.issubdtype(counts.dtype, np.integer) or np.any(counts < 3):
        raise InputError(f"vertex_counts: expected a list of integers >= 3 (polygon vertex counts), got {vertex_counts!r}")
    total, squares = int(counts.sum()), int(np.square(counts.astype(object)).sum())
    return (total * total - squares) // 2


def all_pairs_collisions(fleet: Fleet, poses: NDArray[np.float64]) -> CollisionPairs:
    """Colliding pairs by testing all N (N - 1) / 2 pairs (circle prefilter, exact polygons).

    O(N^2); the baseline the grid is checked and timed against.
    """
    pose_array = fleet.check_poses(poses)
    return _narrow_phase(fleet, pose_array, _all_pair_blocks(len(fleet)))


def _all_pair_blocks(n: int) -> Iterator[tuple[IntArray, IntArray]]:
    """All pairs (i, j), i < j, of n vehicles as runs of rows i, about ``PAIR_BLOCK`` pairs each."""
    rows_per_block = max(1, PAIR_BLOCK // max(n, 1))
    for start in range(0, max(n - 1, 0), rows_per_block):
        rows = np.arange(start, min(start + rows_per_block, n - 1))
        yield _expand_ranges(rows, rows + 1, np.full(len(rows), n))


class FclBroadphase:
    """fcl's ``DynamicAABBTreeCollisionManager`` over a fleet of convex vehicles.

    Each vehicle is an fcl ``Convex`` prism (``motionlab.geometry.fcl_shapes``) with its
    own geometry object, so contacts identify vehicles. Construction
    registers the objects; ``collisions`` updates their transforms and the
    tree and collides the manager with itself.

    Raises
    ------
    InputError
        Naming ``fleet`` if it is not a ``Fleet``, or a vehicle shape that is not strictly convex
        (fcl's ``Convex`` needs that).
    """

    def __init__(self, fleet: Fleet) -> None:
        require_type(fleet, Fleet, "fleet", "a Fleet")
        self.fleet = fleet
        prisms = []
        for shape in fleet.shapes:
            try:
                prisms.append(ConvexPolygon(shape.local_vertices))
            except InputError as error:
                raise InputError(f"{shape.name}: the fcl broadphase needs convex vehicles ({error})") from None
        self._geometries = [fcl_geometry(prisms[kind])[0] for kind in fleet.kinds]
        self._index = {id(geometry): n for n, geometry in enumerate(self._geometries)}
        self.objects = [fcl.CollisionObject(geometry) for geometry in self._geometries]
        self.manager = fcl.DynamicAABBTreeCollisionManager()
        self.manager.registerObjects(self.objects)
        self.manager.setup()

    def collisions(self, poses: NDArray[np.float64]) -> CollisionPairs:
        """Colliding pairs at ``poses`` (N, 3): update transforms and tree, then self-collide."""
        pose_array = self.fleet.check_poses(poses)
        cos, sin = np.cos(pose_array[:, 2]), np.sin(pose_array[:, 2])
        rotations = np.zeros((len(pose_array), 3, 3))
        rotations[:, 0, 0], rotations[:, 0, 1], rotations[:, 1, 0], rotations[:, 1, 1] = cos, -sin, sin, cos
        rotations[:, 2, 2] = 1.0
        translations = np.column_stack([pose_array[:, :2], np.zeros(len(pose_array))])
        for obj, rotation, translation in zip(self.objects, rotations, translations):
            obj.setTransform(fcl.Transform(rotation, translation))
        self.manager.update()
        request = collision_request(num_max_contacts=1, enable_contact=True)
        found: list[tuple[int, int]] = []
        tested = 0

        def record(o1: fcl.CollisionObject, o2: fcl.CollisionObject, _: object) -> bool:
            nonlocal tested
            tested += 1
            result = fcl.CollisionResult()
            if fcl.collide(o1, o2, request, result):
                contact = result.contacts[0]
                found.append((self._index[id(contact.o1)], self._index[id(contact.o2)]))
            return False

        self.manager.collide(None, record)
        pairs = np.array(found, dtype=np.int64).reshape(-1, 2)
        return CollisionPairs(_sorted_pairs(pairs[:, 0], pairs[:, 1]), tested, tested)


def fcl_manager_collisions(fleet: Fleet, poses: NDArray[np.float64]) -> CollisionPairs:
    """Colliding pairs by fcl's ``DynamicAABBTreeCollisionManager``: register, update, collide.

    Builds a fresh ``FclBroadphase`` each call; keep one ``FclBroadphase``
    to reuse the registered objects across time steps.
    """
    return FclBroadphase(fleet).collisions(poses)
