"""The loops that bound the free space of a bug world, in walking order (obstacle on the right).

The world border is a wall like any obstacle boundary. An obstacle that does not
touch it contributes its outer boundary (walked clockwise) and its holes (walked
counter-clockwise) as loops of their own. An obstacle whose outer boundary touches
the border (a vertex within the tolerance of a side) merges with it: its edges along
the border bound no free space and drop out, and the rest of its outer boundary
splits into *arcs* from border point to border point. A merged loop follows an arc
to its end, then the border counter-clockwise (free space on the left) to the next
arc start, and so on until it closes. A wall spanning the world thus splits the
border into one loop per side of the wall, and a pocket between an obstacle and
the border gets a loop of its own.

Where an obstacle meets the border at a single vertex the free space pinches to a
point: a merged loop passes that vertex twice, once on each side, and the robot
may not cross from one side to the other there (``pinch_visits``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import Rectangle
from motionlab.geometry.types import Array
from motionlab.planning.bug.world import BugWorld


def _on_sides(points: Array, bounds: Rectangle, tolerance: float) -> NDArray[np.bool_]:
    """(k, 4) whether each (k, 2) point lies within ``tolerance`` of the bottom, right, top and left side."""
    x, y = points[:, 0], points[:, 1]
    return np.column_stack([
        np.abs(y - bounds.ymin) <= tolerance,
        np.abs(x - bounds.xmax) <= tolerance,
        np.abs(y - bounds.ymax) <= tolerance,
        np.abs(x - bounds.xmin) <= tolerance,
    ])


def _perimeter(bounds: Rectangle) -> float:
    """Length of the border, workspace units."""
    return 2.0 * ((bounds.xmax - bounds.xmin) + (bounds.ymax - bounds.ymin))


def _border_positions(points: Array, bounds: Rectangle, tolerance: float) -> Array:
    """(k,) counter-clockwise arc length along the border from (xmin, ymin) to each (k, 2) border point.

    A point within ``tolerance`` of two sides (a corner) takes the first of bottom, right, top, left.
    """
    width, height = bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin
    x, y = points[:, 0], points[:, 1]
    along = np.column_stack([
        x - bounds.xmin,
        width + y - bounds.ymin,
        width + height + bounds.xmax - x,
        2 * width + height + bounds.ymax - y,
    ])
    first = np.argmax(_on_sides(points, bounds, tolerance), axis=1)
    return along[np.arange(len(points)), first] % _perimeter(bounds)


def _ahead(positions: Array, after: float, perimeter: float) -> Array:
    """Counter-clockwise distance along the border from position ``after`` to each of ``positions``, in (0, perimeter]."""
    ahead = (positions - after) % perimeter
    return np.where(ahead == 0.0, perimeter, ahead)


def _corners_between(bounds: Rectangle, after: float, before: float) -> Array:
    """The (k, 2) corners passed walking the border counter-clockwise from position ``after`` to ``before``.

    Equal positions mean a whole turn.
    """
    corners, perimeter = bounds.vertices(), _perimeter(bounds)
    stretch = float(_ahead(np.array([before]), after, perimeter)[0])
    ahead = (_border_positions(corners, bounds, 0.0) - after) % perimeter
    passed = np.flatnonzero((ahead > 0.0) & (ahead < stretch))
    return corners[passed[np.argsort(ahead[passed])]]


def _arcs(ring: Array, sides: NDArray[np.bool_]) -> list[Array]:
    """The arcs of a clockwise ``ring`` (n, 2) that touches the border: chains of edges off the border.

    Each arc starts at a border vertex whose outgoing edge does not lie along a side and
    runs to the next border vertex; edges with both ends on one side are dropped.
    """
    n = len(ring)
    on_border = np.any(sides, axis=1)
    along_side = np.any(sides & np.roll(sides, -1, axis=0), axis=1)  # edge i runs from vertex i to i + 1
    arcs = []
    for i in np.flatnonzero(on_border & ~along_side):
        j = (int(i) + 1) % n
        indices = [int(i), j]
        while not on_border[j]:
            j = (j + 1) % n
            indices.append(j)
        arcs.append(ring[indices])
    return arcs


def _merge_with_border(arcs: list[Array], bounds: Rectangle, tolerance: float) -> list[Array]:
    """The loops (each (k, 2), walking order) traced through ``arcs`` and the free stretches of the border.

    After an arc ending at border position e the loop runs counter-clockwise along the
    border, through the corners on the way, to the first arc start strictly after e (an
    arc start at e itself is the other side of a pinch, reached a whole turn later).
    """
    if not arcs:
        return []
    starts, finishes = (_border_positions(np.array([arc[k] for arc in arcs]), bounds, tolerance) for k in (0, -1))
    following = [int(np.argmin(_ahead(starts, finish, _perimeter(bounds)))) for finish in finishes]
    unused = set(range(len(arcs)))
    loops = []
    while unused:
        current = min(unused)
        points: list[Array] = []
        while current in unused:
            unused.discard(current)
            points.extend(arcs[current])
            points.extend(_corners_between(bounds, finishes[current], starts[following[current]]))
            current = following[current]
        loops.append(np.array(points))
    return loops


def free_space_loops(world: BugWorld) -> tuple[Array, ...]:
    """Every loop bounding the free space of ``world``, each (k, 2) in walking order (obstacle on the right).

    Loops of obstacles that do not touch the border come first, in obstacle order
    (outer boundary, then holes); the loops merged with the border follow.
    """
    loops: list[Array] = []
    arcs: list[Array] = []
    for obstacle in world.obstacles:
        ring = obstacle.outer[::-1].copy()  # clockwise: obstacle on the right
        sides = _on_sides(ring, world.bounds, world.tolerance)
        if sides.any():
            arcs.extend(_arcs(ring, sides))
        else:
            loops.append(ring)
        loops.extend(hole.copy() for hole in obstacle.holes)  # counter-clockwise around a hole
    return (*loops, *_merge_with_border(arcs, world.bounds, world.tolerance))


def pinch_visits(loops: tuple[Array, ...]) -> tuple[NDArray[np.bool_], ...]:
    """Per loop, (k,) whether each vertex is a pinch point: a point the loops pass more than once."""
    if not loops:
        return ()
    _, inverse, counts = np.unique(np.vstack(loops), axis=0, return_inverse=True, return_counts=True)
    repeated = counts[inverse.ravel()] > 1
    return tuple(np.split(repeated, np.cumsum([len(loop) for loop in loops])[:-1]))
