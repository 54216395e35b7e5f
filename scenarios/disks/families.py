"""Course-style random problem families: N disks cross the unit square, or make way for each other among trees.

Every problem is defined by (family, N, seed), is reproducible, and can be
saved as TOML (``motionlab.scenarios.problems.toml_format.scenario_to_toml``).
Its name is ``FAMILY@SEED`` for four disks and ``FAMILY:N@SEED`` otherwise,
e.g. ``crossing-corridor@1000`` or ``crossing-circle:6@3``; the command line
accepts these names wherever it accepts a built-in scenario.

The crossing
------------
N disks with radii drawn from [0.03, 0.08] start near the walls (within
``WALL_BAND`` of a wall) of one half of the unit square and must reach
goals near the walls of the other half, so every disk has to cross. Starts
and goals keep ``PLACEMENT_MARGIN`` of clearance. The whole problem is then
turned by a random multiple of 90 degrees.

==============================  ============================================================
family                          obstacles
==============================  ============================================================
``crossing-corridor``           two blocks across the middle leaving one corridor, its width
                                in [1.1 d1, d1 + d2) (d1 >= d2 the two largest diameters, so
                                those two cannot pass side by side) and its length in [0.15, 0.5]
``crossing-circle``             a central disk leaving gaps along the walls of 1.05 to 1.5 d1
``crossing-doors``              a wall across the middle, its thickness in [0.05, 0.15], with two
                                doors, each of width in [1.05 d1, 1.25 d1], centred in [0.15, 0.35]
                                and in [0.65, 0.85] along it
``crossing-zigzag``             an S-route: two walls across the middle, each of thickness in
                                [0.03, 0.06], a channel between them of height in [1.3 d1, 2.2 d1],
                                and one door in each, of width in [1.1 d1, 1.4 d1], at opposite
                                ends (a door's outer edge 0.05 to 0.2 from the side wall)
``crossing-forest``             ``FOREST_TREES`` (14) disk trees, radii in [0.03, 0.08], anywhere in the band
                                0.3 <= y <= 0.7 and ``FOREST_SPACING`` apart, thinned until the largest
                                disk alone, grown by ``FOREST_SLACK`` (5%), can cross: a random tree of the
                                group that joins wall to wall is removed until none does, then the removed
                                trees are put back, in random order, wherever one closes no such group
``crossing-open``               none
``thicket``                     20 small trees anywhere, starts and goals among them (below)
``crossing-corridor-parked``    the corridor (sized for the movers), but only the first ``PARKED_MOVERS``
                                (2) disks cross; the others are parked (their start is their goal)
                                anywhere in the square
``crossing-corridor-blocked``   the same, with the first parked disk in the middle of the corridor,
                                too wide for a mover to pass beside it: it has to get out of the way
``crossing-corridor-infeasible`` the corridor narrowed below the smallest diameter
``crossing-circle-infeasible``  the circle grown until every gap is below the smallest diameter
``crossing-doors-infeasible``   both doors narrowed below the smallest diameter
``crossing-zigzag-infeasible``  both doors of the S-route narrowed below the smallest diameter
``crossing-forest-infeasible``  all 14 trees drawn (before thinning), every one grown by the least amount
                                (none if they already do) that closes a chain of gaps below 0.95 times
                                the smallest diameter from wall to wall
==============================  ============================================================

The thicket
-----------
``thicket`` is not a crossing. ``THICKET_TREES`` (20) disk trees with radii in ``THICKET_TREE_RADII``
([0.02, 0.05]) stand anywhere in the square, ``FOREST_SPACING`` apart. Starts and goals lie anywhere among
them (not only near the walls), clear of the trees, the walls and each other by ``PLACEMENT_MARGIN``, and
each goal at least ``THICKET_TRAVEL`` (0.4) from its start. A goal may lie where another disk starts, so
disks have to make way for each other. A draw is kept only if its generator finds a witness: a path on
which the disks move one at a time in some order (the first of ``THICKET_ORDERS`` random orders that
works), each along a grid route among the trees and the waiting disks that provably collides with nothing
(``motionlab.scenarios.disks.witness``). So every thicket problem is feasible by construction, and
``thicket_problem`` returns that path with the problem. It has no infeasible twin.

An infeasible twin has exactly the radii, starts and goals of the feasible
problem with the same seed (they are drawn valid against both obstacle sets).
It is infeasible by construction: every passage between the two halves is
narrower than the smallest disk, so no disk can cross at all.

The forest's crossing test: a disk of radius r can get past trees of radii
r_i in the band exactly when no chain of trees joins the left wall to the
right one, where two trees are joined when the gap between them is below
2r, and a tree joins a wall when its gap to the wall is below 2r (the free
space of its centre is then cut in two; above and below the band it is
open). ``_wall_to_wall_group`` finds the group of trees that such a chain
belongs to with a union-find over the trees.

Parked disks: in ``crossing-corridor-parked`` every parked disk keeps a gap of at least ``PARKED_GAP``
(1.1) times the largest mover's diameter to every other parked disk, to the walls, to the blocks and
to each mover's start and goal. So a mover passes between any two of them, and no parked disk ever
has to move: the problem is as feasible as ``crossing-corridor`` with two disks, in a space of 2N
dimensions. In ``crossing-corridor-blocked`` the first parked disk (the blocker) sits in the middle of
the corridor instead, its radius drawn so that no mover fits beside it (``BLOCKER_RANGE``): it has to
leave the corridor and come back. That it can is not proved by construction; the README's runs solved
every problem they tried.

How many disks fit: the corridor, doors, zigzag, forest and open families place up to ``MAX_DISKS``.
Around the circle the wall bands are short, so it places 6 disks for every
seed tried, 8 for about half the seeds, and 10 for none. The parked families
need at least 3 disks; with their wide gaps ``crossing-corridor-parked`` places
7 for every seed of both ranges and 8 for 141 of their 150, and
``crossing-corridor-blocked`` 8 for all 150. ``thicket`` places 6 for all 150, and 7 and 8
for every seed tried. A seed that cannot be placed is a
``PlacementError`` (an ``InputError``) naming the scenario.

Seed ranges
-----------
Defaults are tuned on ``TUNING_SEEDS`` only. Results are reported on
``EVALUATION_SEEDS``, which nothing is tuned against. ``crossing-doors`` was
added after every default was chosen, as a held-out check: nothing has been
tuned on any of its seeds. ``crossing-zigzag`` was added later still, after an outside
evaluator's doors-in-series problems defeated the tree planners; its defaults were looked at
on its tuning seeds only. Nothing has been tuned on ``crossing-forest``. ``thicket`` came last; only PRM's
neighbours were tuned on its tuning seeds.
"""

from __future__ import annotations

import math
import re
import zlib
from dataclasses import dataclass

import numpy as np

from motionlab.geometry.errors import InputError, PlacementError
from motionlab.geometry.shapes import Disk, Pose2, Rectangle, Shape
from motionlab.geometry.types import Array, IntArray
from motionlab.geometry.validation import integer
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet

UNIT_SQUARE = Rectangle(0.0, 0.0, 1.0, 1.0)
RADIUS_RANGE = (0.03, 0.08)
"""Disk radii are drawn uniformly from this interval (workspace units)."""
WALL_BAND = 0.12
"""Starts and goals lie within this distance of a wall of their half (beyond their radius)."""
PLACEMENT_MARGIN = 0.01
"""Clearance every start and goal keeps from walls, obstacles and the other disks."""
TUNING_SEEDS = range(0, 100)
"""Seeds that defaults may be tuned on."""
EVALUATION_SEEDS = range(1000, 1050)
"""Seeds results are reported on; never tuned against."""
MAX_DISKS = 12
"""Most disks a family problem may have (more do not fit near the walls of half the square)."""
PLACEMENT_CANDIDATES = 4000
"""Candidate centres drawn per disk when placing starts or goals."""
PROBLEM_ATTEMPTS = 200
"""Fresh draws of radii and obstacles before a seed is declared unplaceable."""
PARKED_MOVERS = 2
"""Disks that cross in ``crossing-corridor-parked`` and ``crossing-corridor-blocked``; the others are parked."""
PARKED_GAP = 1.1
"""Smallest gap around a parked disk, in largest mover diameters (module notes)."""
FOREST_TREES = 14
"""Trees drawn for ``crossing-forest`` (thinning keeps some of them; the twin has all)."""
FOREST_BAND = (0.3, 0.7)
"""The band of the square (before the quarter turn) that holds every tree whole (workspace units); starts and goals lie outside it."""
FOREST_SPACING = 0.02
"""Smallest gap between two trees (workspace units)."""
FOREST_SLACK = 1.05
"""The largest disk grown by this factor can still cross a feasible forest."""
FOREST_TWIN_GAP = 0.95
"""Every crossing of an infeasible forest has a gap below this fraction of the smallest diameter."""
GROWTH_TOLERANCE = 1e-9
"""How closely the twin's growth is bisected (workspace units): it is at most this much above the least that blocks."""
THICKET_TREES = 20
"""Trees of the thicket."""
THICKET_TREE_RADII = (0.02, 0.05)
"""Range of a thicket tree's radius."""
THICKET_TRAVEL = 0.4
"""Least distance from each thicket disk's start to its goal."""
THICKET_ORDERS = 24
"""Random orders of the disks tried for a thicket's sequential witness before the draw is dropped."""
WITNESS_CELL = 0.004
"""Cell side (workspace units) of the grid the witness routes each disk on (``motionlab.scenarios.disks.witness``)."""
BLOCKER_RANGE = (0.25, 0.75)
"""Where the blocker's radius falls between the smallest that leaves no mover room beside it,
(corridor width - smallest mover diameter) / 2, and the largest that fits the corridor with
``PLACEMENT_MARGIN`` to spare."""


@dataclass(frozen=True)
class Family:
    """A problem family: its obstacle layout, whether it is the infeasible twin, and whether all but two disks are parked."""

    layout: str
    infeasible: bool
    parked: bool = False
    blocked: bool = False


FAMILIES: dict[str, Family] = {
    "crossing-corridor": Family("corridor", False),
    "crossing-circle": Family("circle", False),
    "crossing-doors": Family("doors", False),
    "crossing-zigzag": Family("zigzag", False),
    "crossing-forest": Family("forest", False),
    "crossing-open": Family("open", False),
    "thicket": Family("thicket", False),
    "crossing-corridor-parked": Family("corridor", False, parked=True),
    "crossing-corridor-blocked": Family("corridor", False, parked=True, blocked=True),
    "crossing-corridor-infeasible": Family("corridor", True),
    "crossing-circle-infeasible": Family("circle", True),
    "crossing-doors-infeasible": Family("doors", True),
    "crossing-zigzag-infeasible": Family("zigzag", True),
    "crossing-forest-infeasible": Family("forest", True),
}
"""Family name -> layout."""

_NAME = re.compile(r"^(?P<family>[a-z-]+)(?::(?P<disks>\d+))?@(?P<seed>\d+)$", re.ASCII)


def family_name(family: str, seed: int, disks: int = 4) -> str:
    """The scenario name of a family problem, e.g. ``crossing-corridor@1000``."""
    return f"{family}@{seed}" if disks == 4 else f"{family}:{disks}@{seed}"


def parse_family_name(name: str) -> tuple[str, int, int] | None:
    """``"crossing-circle:6@3"`` -> ``("crossing-circle", 3, 6)``; None when ``name`` is not of that form."""
    match = _NAME.match(name)
    if match is None or match["family"] not in FAMILIES:
        return None
    return match["family"], int(match["seed"]), int(match["disks"] or 4)


def _rng(spec: Family, disks: int, seed: int) -> np.random.Generator:
    """The same stream for a family and its infeasible twin (keyed by layout, not by name), another with parked disks."""
    key = spec.layout + ("-parked" if spec.parked else "") + ("-blocked" if spec.blocked else "")
    return np.random.default_rng(np.random.SeedSequence([zlib.crc32(key.encode()), disks, seed]))


def _quarter_turns(points: Array, turns: int) -> Array:
    p = np.asarray(points, dtype=float).reshape(-1, 2) - 0.5
    for _ in range(turns % 4):
        p = np.column_stack([-p[:, 1], p[:, 0]])
    return p + 0.5


def _mirrored(shapes: tuple[Shape, ...]) -> tuple[Shape, ...]:
    """``shapes`` reflected in the line y = 0.5 (goals are placed in the start half, then reflected)."""
    reflected: list[Shape] = []
    for shape in shapes:
        if isinstance(shape, Disk):
            reflected.append(Disk(shape.radius, Pose2(shape.pose.x, 1.0 - shape.pose.y)))
        else:
            assert isinstance(shape, Rectangle)
            reflected.append(Rectangle(shape.xmin, 1.0 - shape.ymax, shape.xmax, 1.0 - shape.ymin))
    return tuple(reflected)


def _turned(shape: Shape, turns: int) -> Shape:
    if isinstance(shape, Disk):
        x, y = _quarter_turns(shape.center, turns)[0]
        return Disk(shape.radius, Pose2(float(x), float(y)))
    assert isinstance(shape, Rectangle)
    corners = _quarter_turns(np.array([[shape.xmin, shape.ymin], [shape.xmax, shape.ymax]]), turns)
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    return Rectangle(float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


@dataclass(frozen=True)
class _Layout:
    """The obstacles of the feasible problem and of its twin, and the top of the start half."""

    feasible: tuple[Shape, ...]
    infeasible: tuple[Shape, ...]
    names: tuple[str, ...]
    half_top: float
    passage: tuple[float, float] | None = None
    """The corridor's centre x (its centre y is 0.5, before the quarter turn) and its width."""
    twin_names: tuple[str, ...] | None = None
    """The twin's obstacle names where it has other obstacles than the feasible problem (the forest's unthinned trees)."""

    def obstacle_names(self, infeasible: bool) -> tuple[str, ...]:
        """The names of the twin's obstacles if ``infeasible``, else of the feasible problem's."""
        return self.twin_names if infeasible and self.twin_names is not None else self.names


def _wall(low: float, high: float, centres: tuple[float, ...], widths: tuple[float, ...]) -> tuple[Rectangle, ...]:
    """The pieces of a wall across the square between heights ``low`` and ``high``, with doors of ``widths`` at x = ``centres`` (increasing)."""
    edges = [0.0, *(x for c, w in zip(centres, widths) for x in (c - w / 2, c + w / 2)), 1.0]
    return tuple(Rectangle(edges[i], low, edges[i + 1], high) for i in range(0, len(edges), 2))


def _layout(layout: str, rng: np.random.Generator, diameters: Array) -> _Layout | None:
    largest = np.sort(diameters)[::-1]
    smallest = float(largest[-1])
    if layout == "corridor":
        length = rng.uniform(0.15, 0.5)
        wide_enough = rng.uniform(1.1 * largest[0], largest[0] + (largest[1] if len(largest) > 1 else largest[0]))
        too_narrow = rng.uniform(0.5, 0.95) * smallest
        centre = rng.uniform(0.3, 0.7)
        low, high = 0.5 - length / 2, 0.5 + length / 2
        return _Layout(
            _wall(low, high, (centre,), (wide_enough,)), _wall(low, high, (centre,), (too_narrow,)), ("left_block", "right_block"), low,
            (centre, wide_enough),
        )
    if layout == "circle":
        wide_enough = rng.uniform(1.05, 1.5) * largest[0]
        too_narrow = rng.uniform(0.6, 0.95) * smallest
        circle = ("circle",)
        return _Layout((Disk(0.5 - wide_enough, Pose2(0.5, 0.5)),), (Disk(0.5 - too_narrow, Pose2(0.5, 0.5)),), circle, 0.5)
    if layout == "doors":
        thickness = rng.uniform(0.05, 0.15)
        # A door is at most 1.25 * 2 * 0.08 = 0.2 wide (RADIUS_RANGE), so these centres leave every piece >= 0.05 wide.
        centres = (rng.uniform(0.15, 0.35), rng.uniform(0.65, 0.85))
        open_widths = rng.uniform(1.05, 1.25, size=2) * largest[0]
        shut_widths = rng.uniform(0.5, 0.95, size=2) * smallest
        low, high = 0.5 - thickness / 2, 0.5 + thickness / 2
        names = ("divider_0", "divider_1", "divider_2")
        return _Layout(_wall(low, high, centres, tuple(open_widths)), _wall(low, high, centres, tuple(shut_widths)), names, low)
    if layout == "zigzag":
        return _zigzag(rng, float(largest[0]), smallest)
    if layout == "forest":
        return _forest(rng, float(largest[0]), smallest)
    return _Layout((), (), (), 0.5)


def _zigzag(rng: np.random.Generator, largest: float, smallest: float) -> _Layout:
    """Two walls around y = 0.5 with a door at opposite ends of each (module notes); its twin's doors too narrow for any disk."""
    thickness = rng.uniform(0.03, 0.06)
    channel = rng.uniform(1.3, 2.2) * largest
    open_widths = rng.uniform(1.1, 1.4, size=2) * largest
    shut_widths = rng.uniform(0.5, 0.95, size=2) * smallest
    edges = rng.uniform(0.05, 0.2, size=2)  # each door's outer edge from its side wall
    first, second = edges[0] + open_widths[0] / 2, 1.0 - edges[1] - open_widths[1] / 2
    if rng.random() < 0.5:  # the S or its mirror image
        first, second = 1.0 - first, 1.0 - second
    lower, upper = (0.5 - channel / 2 - thickness, 0.5 - channel / 2), (0.5 + channel / 2, 0.5 + channel / 2 + thickness)

    def walls(widths: Array) -> tuple[Rectangle, ...]:
        return _wall(*lower, (first,), (float(widths[0]),)) + _wall(*upper, (second,), (float(widths[1]),))

    names = ("lower_wall_0", "lower_wall_1", "upper_wall_0", "upper_wall_1")
    return _Layout(walls(open_widths), walls(shut_widths), names, lower[0])


def _forest(rng: np.random.Generator, largest: float, smallest: float) -> _Layout | None:
    """``FOREST_TREES`` trees thinned until the largest disk crosses with ``FOREST_SLACK`` to spare, and the twin's grown
    trees (module notes); None if the trees could not be spaced."""
    drawn = _draw_trees(rng, FOREST_TREES, RADIUS_RANGE, FOREST_BAND)
    if drawn is None:
        return None
    kept = _thinned(rng, drawn, FOREST_SLACK * largest / 2.0)
    grown = _closing_growth(drawn, FOREST_TWIN_GAP * smallest / 2.0)
    names = tuple(f"tree_{k}" for k in range(len(drawn)))
    return _Layout(
        _tree_shapes(drawn[kept], 0.0), _tree_shapes(drawn, grown), tuple(names[k] for k in kept), FOREST_BAND[0], twin_names=names
    )


def _draw_trees(rng: np.random.Generator, count: int, radius_range: tuple[float, float], band: tuple[float, float]) -> Array | None:
    """(``count``, 3) trees as (x, y, radius), radii in ``radius_range``, whole inside the band ``band`` of y and
    ``FOREST_SPACING`` apart, or None.

    Each tree is the first of ``PLACEMENT_CANDIDATES`` draws that keeps the spacing to the trees before it.
    """
    r = rng.uniform(*radius_range, PLACEMENT_CANDIDATES)
    x, y = rng.uniform(r, 1.0 - r), rng.uniform(band[0] + r, band[1] - r)
    spaced = np.ones(PLACEMENT_CANDIDATES, dtype=bool)
    trees = []
    for _ in range(count):
        free = np.flatnonzero(spaced)
        if len(free) == 0:
            return None
        k = free[0]
        trees.append((x[k], y[k], r[k]))
        spaced &= np.hypot(x - x[k], y - y[k]) - r - r[k] >= FOREST_SPACING  # drops k itself
    return np.array(trees)


def _thinned(rng: np.random.Generator, trees: Array, radius: float) -> IntArray:
    """Indices of the ``trees`` kept so that a disk of ``radius`` can cross, and so that any one tree left out would block it.

    Random trees of the wall-to-wall group are removed until there is none; then the removed trees are
    put back, in random order, each one that closes no such group.
    """
    kept = np.arange(len(trees), dtype=np.int64)
    while len(group := _wall_to_wall_group(trees[kept], radius)):
        kept = np.delete(kept, rng.choice(group))
    for k in rng.permutation(np.setdiff1d(np.arange(len(trees)), kept)):
        candidate = np.sort(np.append(kept, k))
        if not len(_wall_to_wall_group(trees[candidate], radius)):
            kept = candidate
    return kept


def _wall_to_wall_group(trees: Array, radius: float) -> IntArray:
    """Indices of the trees (x, y, r rows) of the group joined to both walls x = 0 and x = 1 by gaps below 2 ``radius``;
    empty if there is none.

    Two trees are joined when the gap between them is below 2 ``radius``, a tree and a wall when its gap to
    the wall is. A disk of ``radius`` can cross the band exactly when this is empty (module notes); the
    group holds a wall-to-wall chain of trees, and maybe other trees hanging from it.
    """
    count = len(trees)
    parent = list(range(count + 2))  # the trees, then the two walls

    def root(k: int) -> int:
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    reach = 2.0 * radius
    for i, (x, y, r) in enumerate(trees):
        if x - r < reach:
            parent[root(i)] = root(count)
        if 1.0 - x - r < reach:
            parent[root(i)] = root(count + 1)
        for j in range(i):
            if math.hypot(x - trees[j, 0], y - trees[j, 1]) - r - trees[j, 2] < reach:
                parent[root(i)] = root(j)
    if root(count) != root(count + 1):
        return np.zeros(0, dtype=np.int64)
    return np.array([k for k in range(count) if root(k) == root(count)], dtype=np.int64)


def _closing_growth(trees: Array, radius: float) -> float:
    """The least growth of every tree's radius (workspace units, within ``GROWTH_TOLERANCE`` above it) after which the
    ``trees`` block a disk of ``radius``: 0 if they already do.

    A growth of 1 blocks any disk: every tree then reaches both walls.
    """
    if len(_wall_to_wall_group(trees, radius)):
        return 0.0
    low, high = 0.0, 1.0
    while high - low > GROWTH_TOLERANCE:
        middle = (low + high) / 2.0
        low, high = (low, middle) if len(_wall_to_wall_group(trees + [0.0, 0.0, middle], radius)) else (middle, high)
    return high


def _tree_shapes(trees: Array, growth: float) -> tuple[Disk, ...]:
    """The (x, y, r) ``trees`` as disk obstacles, each radius grown by ``growth`` (workspace units)."""
    return tuple(Disk(float(r + growth), Pose2(float(x), float(y))) for x, y, r in trees)


def _clearance(centres: Array, radius: float, obstacles: tuple[Shape, ...]) -> Array:
    """(M,) clearance of a disk of ``radius`` at each of ``centres`` (M, 2) to the walls of the unit square and ``obstacles``.

    The compiled disk checker is imported here, on the first problem made, so that reading or refusing a
    scenario name or file (``resolve_scenario``) loads no numba.
    """
    from motionlab.planning.cspace.disk_fleet import DiskFleetChecker

    checker = DiskFleetChecker(UNIT_SQUARE, DiskFleet(np.array([radius])), obstacles, [f"o{i}" for i in range(len(obstacles))])
    return checker.state_clearance(np.ascontiguousarray(centres))


def _place(
    rng: np.random.Generator,
    radii: Array,
    half_top: float,
    obstacle_sets: tuple[tuple[Shape, ...], ...],
    near_walls: bool = True,
    away_from: Array | None = None,
    travel: float = 0.0,
) -> Array | None:
    """Centres (N, 2) in the strip y <= ``half_top``, within ``WALL_BAND`` of a wall if ``near_walls``, clear of each
    other and of every obstacle set by ``PLACEMENT_MARGIN``, and each at least ``travel`` from its row of
    ``away_from`` (N, 2) if given."""
    centres: list[Array] = []
    for k, r in enumerate(radii):
        if half_top - r <= r:
            return None
        candidates = np.column_stack(
            [rng.uniform(r, 1.0 - r, PLACEMENT_CANDIDATES), rng.uniform(r, half_top - r, PLACEMENT_CANDIDATES)]
        )
        wall_gap = np.minimum(np.minimum(candidates[:, 0] - r, 1.0 - r - candidates[:, 0]), candidates[:, 1] - r)
        ok = wall_gap <= (WALL_BAND if near_walls else math.inf)
        if away_from is not None:
            ok &= np.linalg.norm(candidates - away_from[k], axis=1) >= travel
        for j, other in enumerate(centres):
            ok &= np.linalg.norm(candidates - other, axis=1) >= r + radii[j] + PLACEMENT_MARGIN
        for obstacles in obstacle_sets:
            ok &= _clearance(candidates, radii[k], obstacles) >= PLACEMENT_MARGIN
        chosen = np.flatnonzero(ok)
        if len(chosen) == 0:
            return None
        centres.append(candidates[chosen[0]])
    return np.array(centres)


def _place_parked(
    rng: np.random.Generator, radii: Array, taken: Array, taken_radii: Array, obstacles: tuple[Shape, ...], gap: float
) -> Array | None:
    """Centres (P, 2) anywhere in the unit square, each ``gap`` clear of the walls, the obstacles, each other and the ``taken`` disks."""
    centres, centre_radii = [*taken], [*taken_radii]
    for r in radii:
        candidates = rng.uniform(r + gap, 1.0 - r - gap, size=(PLACEMENT_CANDIDATES, 2))
        ok = _clearance(candidates, r + gap, obstacles) >= 0.0  # the disk grown by the gap is clear of every obstacle
        for other, other_r in zip(centres, centre_radii):
            ok &= np.linalg.norm(candidates - other, axis=1) >= r + other_r + gap
        chosen = np.flatnonzero(ok)
        if len(chosen) == 0:
            return None
        centres.append(candidates[chosen[0]])
        centre_radii.append(r)
    return np.array(centres[len(taken) :]).reshape(-1, 2)


def _blocker(rng: np.random.Generator, layout: _Layout, smallest_mover: float) -> tuple[float, Array]:
    """The blocker's radius and centre: in the middle of the corridor, too wide for a mover of diameter ``smallest_mover`` beside it."""
    assert layout.passage is not None
    centre, width = layout.passage
    low, high = (width - smallest_mover) / 2.0, width / 2.0 - PLACEMENT_MARGIN
    return float(low + rng.uniform(*BLOCKER_RANGE) * (high - low)), np.array([centre, 0.5])


def _parked_centres(rng: np.random.Generator, spec: Family, layout: _Layout, radii: Array, starts: Array, goals: Array) -> Array | None:
    """Centres of the parked disks ``radii[PARKED_MOVERS:]``, the blocker first if ``spec.blocked``; None if they do not fit.

    The movers' ``starts`` and ``goals`` are placed. The blocker's radius is drawn here and written into ``radii``.
    """
    movers = len(starts)
    gap = PARKED_GAP * 2.0 * float(radii[:movers].max())
    taken, taken_radii = np.concatenate([starts, goals]), np.concatenate([radii[:movers], radii[:movers]])
    if not spec.blocked:
        return _place_parked(rng, radii[movers:], taken, taken_radii, layout.feasible, gap)
    radii[movers], blocker = _blocker(rng, layout, 2.0 * float(radii[:movers].min()))
    taken, taken_radii = np.concatenate([taken, blocker[None, :]]), np.append(taken_radii, radii[movers])
    others = _place_parked(rng, radii[movers + 1 :], taken, taken_radii, layout.feasible, gap)
    return None if others is None else np.concatenate([blocker[None, :], others])


@dataclass(frozen=True)
class _Drawn:
    """One draw of a problem's obstacles, starts and goals (N, 2), and a witness path where the family builds one."""

    obstacles: tuple[Shape, ...]
    names: tuple[str, ...]
    starts: Array
    goals: Array
    witness: Array | None = None


def _crossing(rng: np.random.Generator, spec: Family, radii: Array) -> _Drawn | None:
    """A crossing problem of ``spec`` for disks of ``radii`` (the module notes), or None if this draw did not fit."""
    movers = PARKED_MOVERS if spec.parked else len(radii)
    layout = _layout(spec.layout, rng, 2.0 * radii[:movers])
    if layout is None:
        return None
    both = (layout.feasible, layout.infeasible)
    starts = _place(rng, radii[:movers], layout.half_top, both)
    # Goals are drawn in the same band and reflected into the other half, so they are checked against the
    # reflected obstacles (the S-route's doors are not where its reflection has them).
    goals = _place(rng, radii[:movers], layout.half_top, tuple(_mirrored(shapes) for shapes in both))
    if starts is None or goals is None:
        return None
    goals[:, 1] = 1.0 - goals[:, 1]
    if spec.parked:
        parked = _parked_centres(rng, spec, layout, radii, starts, goals)
        if parked is None:
            return None
        starts, goals = np.concatenate([starts, parked]), np.concatenate([goals, parked])
    turns = int(rng.integers(4))
    obstacles = layout.infeasible if spec.infeasible else layout.feasible
    return _Drawn(
        tuple(_turned(shape, turns) for shape in obstacles),
        layout.obstacle_names(spec.infeasible),
        _quarter_turns(starts, turns),
        _quarter_turns(goals, turns),
    )


def _thicket(rng: np.random.Generator, radii: Array) -> _Drawn | None:
    """A thicket problem for disks of ``radii`` with its sequential witness (the module notes), or None if this draw
    did not fit or no order of ``THICKET_ORDERS`` tried gave a witness.

    The witness search (scipy) is imported here, as the checker is in ``_clearance``.
    """
    from motionlab.scenarios.disks.witness import sequential_witness

    trees = _draw_trees(rng, THICKET_TREES, THICKET_TREE_RADII, (0.0, 1.0))
    if trees is None:
        return None
    shapes = _tree_shapes(trees, 0.0)
    starts = _place(rng, radii, 1.0, (shapes,), near_walls=False)
    if starts is None:
        return None
    goals = _place(rng, radii, 1.0, (shapes,), near_walls=False, away_from=starts, travel=THICKET_TRAVEL)
    if goals is None:
        return None
    orders = [rng.permutation(len(radii)) for _ in range(THICKET_ORDERS)]
    witness = sequential_witness(radii, starts, goals, trees, orders, WITNESS_CELL)
    return None if witness is None else _Drawn(shapes, tuple(f"tree_{k}" for k in range(len(trees))), starts, goals, witness)


def _generate(family: str, seed: int, disks: int) -> tuple[Scenario, Array | None]:
    """Problem ``seed`` of ``family`` with ``disks`` disks, and its witness path (None for the crossing families)."""
    if not isinstance(family, str) or family not in FAMILIES:
        raise InputError(f"family: unknown family {family!r}; expected one of: {', '.join(FAMILIES)}")
    seed = integer(seed, "seed", minimum=0)
    disks = integer(disks, "disks", minimum=1)
    if disks > MAX_DISKS:
        raise InputError(f"disks: expected at most {MAX_DISKS} disks for a family problem, got {disks}")
    spec = FAMILIES[family]
    if spec.parked and disks <= PARKED_MOVERS:
        raise InputError(f"disks: expected more than {PARKED_MOVERS} disks for {family} (the movers and a parked one), got {disks}")
    rng = _rng(spec, disks, seed)
    for _ in range(PROBLEM_ATTEMPTS):
        radii = rng.uniform(*RADIUS_RANGE, size=disks)
        drawn = _thicket(rng, radii) if spec.layout == "thicket" else _crossing(rng, spec, radii)
        if drawn is not None:
            scenario = Scenario(
                name=family_name(family, seed, disks),
                workspace=UNIT_SQUARE,
                robot=DiskFleet(radii),
                obstacles=drawn.obstacles,
                obstacle_names=drawn.names,
                start=drawn.starts.reshape(-1),
                goal=drawn.goals.reshape(-1),
            )
            return scenario, drawn.witness
    raise PlacementError(
        f"could not place {disks} disks for {family_name(family, seed, disks)} in {PROBLEM_ATTEMPTS} attempts; "
        "try another seed or fewer disks",
        field="scenario",
    )


def family_scenario(family: str, seed: int, disks: int = 4) -> Scenario:
    """Problem ``seed`` of ``family`` with ``disks`` disks (see the module notes).

    Raises
    ------
    InputError
        For an unknown family, a seed that is not a non-negative integer, or a
        disk count outside [1, ``MAX_DISKS``]; a ``PlacementError`` for a seed
        whose disks could not be placed.
    """
    return _generate(family, seed, disks)[0]


def thicket_problem(seed: int, disks: int = 4) -> tuple[Scenario, Array]:
    """Problem ``seed`` of ``thicket`` with ``disks`` disks, and the (K, 2N) collision-free path from its start to its
    goal that its generator proved it feasible with: the disks move one at a time (the module notes on the thicket).

    Raises
    ------
    InputError
        As ``family_scenario``.
    """
    scenario, witness = _generate("thicket", seed, disks)
    if witness is None:
        raise AssertionError("the thicket generator returns a witness with every problem")
    return scenario, witness
