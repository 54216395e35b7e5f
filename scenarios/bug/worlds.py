"""Load bug-algorithm worlds from ``.world`` text files.

Format: one item per line; ``#`` starts a comment; blank lines are ignored.
Coordinates are workspace units::

    bounds  0 0 20 10                 # xmin ymin xmax ymax
    start   1 5                       # x y
    goal    19 5                      # x y
    polygon wall  8 2  12 2  12 8  8 8
    polygon ring  2 2  6 2  6 6  2 6
    hole    ring  3 3  5 3  5 5  3 5  # a hole in the polygon named "ring"

``polygon NAME x1 y1 x2 y2 ...`` is a simple polygon (convex or not, at least
three vertices, either orientation). ``hole NAME ...`` cuts a hole in an
earlier polygon of that name. ``bounds``, ``start`` and ``goal`` appear
exactly once; a file holds at most ``MAX_POLYGONS`` (10,000) polygons. Numbers are plain decimals (``3``, ``-0.5``, ``1e-3``; not ``nan``
or ``inf``) within +-1e6. A polygon or hole whose bounding-box diagonal is below ``MIN_RELATIVE_SIZE`` (1e-7) of
the bounds' diagonal is refused (``motionlab.geometry.shapes.meaningful_polygon``). Every error names the file,
the line and the field, e.g.
``trap.world:4: polygon 'u': not simple: edges 0 and 2 intersect``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from motionlab.geometry.budget import Cost, require_affordable
from motionlab.geometry.polygons import PAIR_TEST_S, simple_polygon_cost
from motionlab.geometry.shapes import Rectangle, meaningful_polygon
from motionlab.geometry.errors import InputError, WorldFileError
from motionlab.geometry.validation import bounded_array, decimal_number, described
from motionlab.planning.bug.world import BugObstacle, BugWorld, box_sweep_pairs, ring_boxes
from motionlab.scenarios.problems.input_file import input_path, input_text, read_input_text

DATA = Path(__file__).parent / "data"

WORLDS = {
    "open": "bug_open.world",
    "maze": "bug_maze.world",
    "trap": "bug_trap.world",
    "enclosed": "bug_enclosed.world",
}
"""Built-in worlds by name (files under ``scenarios/bug/data``)."""


@dataclass
class _Polygon:
    line: int
    outer: np.ndarray
    holes: list[np.ndarray] = field(default_factory=list)
    hole_lines: list[int] = field(default_factory=list)


def _numbers(words: list[str], where: str, item: str, count: int | None) -> np.ndarray:
    try:
        values = [decimal_number(w, item) for w in words]
        if count is not None and len(values) != count:
            raise InputError(f"{item}: expected {count} numbers, got {len(values)}")
        return bounded_array(values, item, (len(values),))
    except InputError as error:
        raise WorldFileError(f"{where}: {error}") from None


def _vertices(words: list[str], where: str, item: str) -> np.ndarray:
    values = _numbers(words, where, item, None)
    if len(values) % 2:
        raise WorldFileError(f"{where}: {item}: expected x y pairs, got an odd count of {len(values)} numbers")
    return values.reshape(-1, 2)


MAX_POLYGONS = 10_000
"""Most ``polygon`` lines in one world file. Loading checks each polygon (simplicity, start and goal
against it: ~1.2 ms each, measured), so 10,000 load in ~12 s; more are refused naming the file."""

PAIR_CALL_S = 1e-3
"""Seconds per exact overlap test of two small polygons (measured 0.6 ms for triangles, rounded up);
their edge pairs add ``PAIR_TEST_S`` each."""


def _ring_pairs(rings: list[np.ndarray]) -> tuple[float, float]:
    """(pairs tested exactly, their edge pairs), upper bounds: the pairs whose boxes overlap on the sweep axis."""
    if len(rings) < 2:
        return 0.0, 0.0
    candidates = float(box_sweep_pairs(*ring_boxes(rings)))
    k = np.array([len(r) for r in rings], dtype=float)
    all_edge_pairs = (float(k.sum()) ** 2 - float(k @ k)) / 2.0
    return candidates, min(all_edge_pairs, candidates * float(k.max()) ** 2)


def world_costs(polygons: list[tuple[np.ndarray, list[np.ndarray]]], source: str) -> list[Cost]:
    """Estimated cost of validating a world's (outer, holes) polygons: each ring's simple-polygon check
    and the exact tests of the pairs of obstacles (and of holes of one obstacle) whose bounding
    boxes overlap (``motionlab.planning.bug.world.box_overlap_pairs``; the count of pairs that overlap
    on the sweep axis bounds them)."""
    rings = [len(r) for outer, holes in polygons for r in (outer, *holes)]
    tests, pairs = _ring_pairs([outer for outer, _ in polygons])
    for _, hs in polygons:
        more = _ring_pairs(list(hs))
        tests, pairs = tests + more[0], pairs + more[1]
    between = Cost(
        source,
        f"{len(polygons):,} polygons ({tests:,.0f} pairs with overlapping bounding boxes, {pairs:,.0f} edge pairs)",
        0.0,
        tests * PAIR_CALL_S + pairs * PAIR_TEST_S,
    )
    return [simple_polygon_cost(rings, source, "polygons"), between]


def _require_meaningful_sizes(polygons: dict[str, _Polygon], source: str, extent: float) -> None:
    """Raise ``InputError`` naming ``source:line`` for a polygon or hole whose bounding-box diagonal is below
    ``MIN_RELATIVE_SIZE`` of ``extent``, the bounds' diagonal (``meaningful_polygon``)."""
    for name, polygon in polygons.items():
        rings = [(polygon.line, "polygon", polygon.outer), *((line, "hole", hole) for line, hole in zip(polygon.hole_lines, polygon.holes))]
        for line, keyword, vertices in rings:
            meaningful_polygon(vertices, f"{source}:{line}: {keyword} {name!r}", extent, "the bounds' diagonal")


def parse_world(text: str, source: str = "<string>", force: bool = False) -> BugWorld:
    """Parse ``.world`` text (module docstring) into a validated ``BugWorld``.

    Parameters
    ----------
    text
        File contents.
    source
        File name used in error messages.
    force
        Validate the polygons even when that is estimated to exceed the work
        limit (``motionlab.geometry.budget``); memory is bounded anyway.

    Raises
    ------
    WorldFileError
        Naming ``source:line`` and the field for any malformed or inconsistent item, or naming ``text``
        if it is not a string.
    InputError
        Naming ``source``, if validating the polygons would exceed the work limit.
    """
    singles: dict[str, tuple[int, np.ndarray]] = {}
    polygons: dict[str, _Polygon] = {}
    counts = {"bounds": 4, "start": 2, "goal": 2}
    for number, raw in enumerate(input_text(text, "world file", WorldFileError).splitlines(), start=1):
        words = raw.split("#", 1)[0].split()
        if not words:
            continue
        where, keyword = f"{source}:{number}", words[0]
        if keyword in counts:
            if keyword in singles:
                raise WorldFileError(f"{where}: {keyword}: already given on line {singles[keyword][0]}")
            singles[keyword] = (number, _numbers(words[1:], where, keyword, counts[keyword]))
        elif keyword in ("polygon", "hole"):
            if len(words) < 2:
                raise WorldFileError(f"{where}: {keyword}: expected a name and vertices")
            name = words[1]
            vertices = _vertices(words[2:], where, f"{keyword} {name!r}")
            if keyword == "polygon":
                if name in polygons:
                    raise WorldFileError(f"{where}: polygon {name!r}: name already used on line {polygons[name].line}")
                polygons[name] = _Polygon(number, vertices)
            elif name not in polygons:
                raise WorldFileError(f"{where}: hole {name!r}: no earlier polygon named {name!r}")
            else:
                polygons[name].holes.append(vertices)
                polygons[name].hole_lines.append(number)
        else:
            raise WorldFileError(
                f"{where}: unknown keyword {keyword!r}; expected bounds, start, goal, polygon or hole"
            )
    for keyword in counts:
        if keyword not in singles:
            raise WorldFileError(f"{source}: {keyword}: missing (expected one '{keyword}' line)")
    if len(polygons) > MAX_POLYGONS:
        raise WorldFileError(f"{source}: {len(polygons):,} polygons: expected at most {MAX_POLYGONS:,}")
    require_affordable(world_costs([(p.outer, p.holes) for p in polygons.values()], source), force)
    xmin, ymin, xmax, ymax = (float(v) for v in singles["bounds"][1])
    try:
        bounds = Rectangle(xmin, ymin, xmax, ymax)
    except InputError as error:
        raise WorldFileError(f"{source}:{singles['bounds'][0]}: bounds: {error}") from None
    try:
        obstacles = tuple(
            BugObstacle(name, p.outer, tuple(p.holes), label=f"{source}:{p.line}: polygon {name!r}")
            for name, p in polygons.items()
        )
        _require_meaningful_sizes(polygons, source, math.hypot(xmax - xmin, ymax - ymin))  # simple polygons, before the pairs are tested
        return BugWorld(
            bounds,
            singles["start"][1],
            singles["goal"][1],
            obstacles,
            start_label=f"{source}:{singles['start'][0]}: start",
            goal_label=f"{source}:{singles['goal'][0]}: goal",
        )
    except WorldFileError:
        raise
    except InputError as error:
        raise WorldFileError(str(error)) from None


def load_world(path: str | Path, force: bool = False) -> BugWorld:
    """Read and parse a ``.world`` file.

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    WorldFileError
        If ``path`` is neither a string nor a path (naming ``path``), or the file is not a regular file of
        at most 16 MiB of UTF-8 text (the message names the file) or malformed (file, line and field).
    """
    file = input_path(path, "world file", WorldFileError)
    text = read_input_text(file, "world file", WorldFileError)
    return parse_world(text, file.name, force)


def builtin_world(name: str) -> BugWorld:
    """A built-in world by name (a key of ``WORLDS``); an ``InputError`` naming ``name`` for a non-string."""
    if not isinstance(name, str):
        raise InputError(f"name: expected the name of a built-in world ({', '.join(WORLDS)}), got {described(name)}")
    if name not in WORLDS:
        raise InputError(f"world: unknown {name!r}; expected one of {', '.join(WORLDS)}")
    return load_world(DATA / WORLDS[name])
