"""Options, results and the shared head-to-goal driver of the bug algorithms."""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

from motionlab.geometry.errors import InputError, PlanningError
from motionlab.geometry.validation import integer
from motionlab.geometry.types import Array
from motionlab.planning.bug.boundary import BoundaryGeometry, Contact
from motionlab.planning.bug.world import BugWorld

Status = Literal["reached", "cycles", "unreachable"]


@dataclass(frozen=True)
class BugOptions:
    """Options shared by every bug algorithm.

    Attributes
    ----------
    max_hits
        Bound on obstacle encounters (each followed by one boundary walk of
        at most 1.5 perimeters), so no run can hang. None (the default) takes
        the algorithm's own bound for the world, which it never exceeds: the
        number of loops (Bug1), of boundary points on the m-line (Bug2), of
        loop vertices (Bug A), each plus slack. A smaller number caps the run;
        exceeding it raises ``PlanningError``.
    """

    max_hits: int | None = None

    def __post_init__(self) -> None:
        if self.max_hits is not None:
            integer(self.max_hits, "max_hits", 1)


@dataclass(frozen=True, eq=False)
class BugResult:
    """What a bug algorithm did.

    Attributes
    ----------
    algorithm
        ``"bug_a"``, ``"bug1"`` or ``"bug2"``.
    status
        ``"reached"`` (the path ends at the goal), ``"cycles"`` (Bug A would
        repeat ``cycle`` forever) or ``"unreachable"`` (the goal is enclosed).
    path
        (k, 2) polyline actually travelled, from the start.
    length
        Length of ``path``, workspace units.
    hits
        Number of obstacle encounters.
    cycle
        For ``"cycles"``: the (m, 2) polyline that repeats; otherwise None.
    """

    algorithm: str
    status: Status
    path: Array
    length: float
    hits: int
    cycle: Array | None = None


def polyline_length(points: Array) -> float:
    """Total length of a (k, 2) polyline, workspace units."""
    return float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))


@dataclass(frozen=True, eq=False)
class Follow:
    """One boundary-following episode: the walked polyline (from the hit point) and how it ended.

    ``status`` None means the robot leaves at ``walked[-1]`` toward the goal.
    """

    walked: Array
    status: Status | None = None
    cycle: Array | None = None


OnHit = Callable[[Contact, list[Array]], Follow]
"""Boundary behaviour of an algorithm: given the contact and the path so far (ending at the hit point)."""


def drive(geometry: BoundaryGeometry, options: BugOptions, algorithm: str, on_hit: OnHit, bound: int) -> BugResult:
    """Run the common loop: head straight to the goal; on each hit, let ``on_hit`` follow the boundary.

    Parameters
    ----------
    geometry
        The problem's boundary geometry.
    options
        Bounds on the run.
    algorithm
        Name stored in the result.
    on_hit
        The algorithm's boundary behaviour.
    bound
        The most encounters the algorithm can have on this world (its ``hit_bound``),
        used unless ``options.max_hits`` is set.

    Raises
    ------
    PlanningError
        If ``options.max_hits`` (or ``bound``) encounters happen without a verdict.
    """
    if not isinstance(options, BugOptions):
        raise InputError(f"options: expected BugOptions, got {type(options).__name__}")
    goal = np.asarray(geometry.world.goal, dtype=float)
    position = np.asarray(geometry.world.start, dtype=float)
    path: list[Array] = [position]
    max_hits = bound if options.max_hits is None else options.max_hits
    for hits in range(max_hits + 1):
        t = geometry.first_entry(position, goal)
        if t is None:
            path.append(goal)
            points = np.array(path)
            return BugResult(algorithm, "reached", points, polyline_length(points), hits)
        if hits == max_hits:
            break
        contact = geometry.locate(position + t * (goal - position))
        path.append(contact.point)
        follow = on_hit(contact, path)
        path.extend(follow.walked[1:])
        if follow.status is not None:
            points = np.array(path)
            return BugResult(algorithm, follow.status, points, polyline_length(points), hits + 1, follow.cycle)
        position = path[-1]
    raise PlanningError(f"{algorithm}: no verdict after max_hits = {max_hits} obstacle encounters")


def geometry_for(world: BugWorld) -> BoundaryGeometry:
    """The boundary geometry of ``world`` (validated type), built once for the last world asked about.

    ``motionlab bug`` asks for it twice, for the run's estimate (``cost.bug_cost``)
    and for the run: about 4 s each at 10,000 polygons. A world is frozen and
    its geometry never changes after it is built, so one serves both.
    """
    if not isinstance(world, BugWorld):
        raise InputError(f"world: expected a BugWorld, got {type(world).__name__}")
    return _geometry(world)


@functools.lru_cache(maxsize=1)
def _geometry(world: BugWorld) -> BoundaryGeometry:
    return BoundaryGeometry(world)
