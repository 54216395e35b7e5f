"""``PlanResult``: a path and the metrics of the planning call that produced it."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import short_repr
from motionlab.planning.cspace.verification import Collision


@dataclass(frozen=True, eq=False)
class PlannerGraph:
    """A roadmap or tree as arrays.

    Attributes
    ----------
    vertices
        (V, d) configurations.
    edges
        (E, 2) vertex indices, as OMPL's ``PlannerData`` lists them.
    colliding
        (E,) bool: the edge fails the exact motion check. PRM and the RRTs keep
        only free edges; LazyPRM* also holds edges it never checked or has
        found to collide.
    """

    vertices: NDArray[np.float64]
    edges: NDArray[np.int64]
    colliding: NDArray[np.bool_]


class _EdgeChecker(Protocol):
    def is_motion_valid(self, q0: NDArray[np.float64], q1: NDArray[np.float64]) -> bool: ...


def _vertex_pairs(edges: object, vertex_count: int) -> NDArray[np.int64]:
    """``edges`` as an (E, 2) int64 array of indices into ``vertex_count`` vertices.

    Raises
    ------
    InputError
        Naming ``edges`` unless it is integer pairs (no booleans or floats), each index in [0, ``vertex_count``):
        a negative index would silently wrap around to a vertex from the end.
    """
    try:
        pairs = np.asarray(edges)
    except (TypeError, ValueError):  # ragged nesting
        raise InputError(f"edges: expected an (E, 2) array of integer vertex indices, got {short_repr(edges)}") from None
    if pairs.ndim != 2 or pairs.shape[1] != 2 or (pairs.size and pairs.dtype.kind not in "iu"):
        raise InputError(f"edges: expected an (E, 2) array of integer vertex indices, got {short_repr(edges)}")
    outside = np.flatnonzero(((pairs < 0) | (pairs >= vertex_count)).any(axis=1))
    if len(outside):
        row = int(outside[0])
        raise InputError(f"edges: expected vertex indices in [0, {vertex_count}), got {pairs[row].tolist()} at row {row}")
    return pairs.astype(np.int64)


def checked_planner_graph(cspace: _EdgeChecker, vertices: NDArray[np.float64], edges: NDArray[np.int64]) -> PlannerGraph:
    """A ``PlannerGraph`` whose ``colliding`` mask comes from ``cspace``'s exact motion check.

    Raises
    ------
    InputError
        If ``edges`` is not (E, 2) integer indices into ``vertices`` (``_vertex_pairs``).
    """
    pairs = _vertex_pairs(edges, len(vertices))
    colliding = np.array([not cspace.is_motion_valid(vertices[a], vertices[b]) for a, b in pairs], dtype=bool)
    return PlannerGraph(vertices, pairs, colliding)


@dataclass(frozen=True, eq=False)
class PlanResult:
    """The outcome of one ``plan`` call.

    Times are wall-clock seconds; lengths and clearances are in workspace units.
    ``length`` is the sum over robots of the distance each travels, which is
    OMPL's path length in the compound space.

    Attributes
    ----------
    path
        (k, d) configurations from start to goal; (0, d) when not solved.
    raw_path
        The planner's path before shortcutting.
    optimizing
        Whether the planner kept improving its path until the budget ended.
    solved, exact
        Whether a verified path is returned, and whether it reaches the goal exactly.
    verified
        Whether the planner's path passes the exact continuous checks; ``solved``
        implies it. Always true with exact motion checking; discrete checking can
        miss an obstacle that a motion clips between two checked states, and
        such a path is not solved: it is kept as ``unverified_path``.
    time_to_first_solution_s, total_time_s, simplify_time_s
        When the first solution appeared, the whole ``solve`` call, and the shortcut step.
    first_solution_cost, final_cost
        Path length when first found and when the planner stopped (before shortcutting).
    progress
        (t, best cost) samples taken during the solve of optimizing planners.
    length, raw_length
        Length of ``path`` and ``raw_path``.
    min_clearance
        Exact minimum clearance along ``path`` (nan when not solved).
    roadmap_vertices, roadmap_edges
        Size of the planner's graph when it stopped; None when it was not
        counted (EIT*, whose graph copy would run far past the budget:
        ``planners.UNCOUNTED_GRAPH_CLASSES``).
    state_checks, edge_checks, sampled_states
        Per-state callback calls, per-edge callback calls (or OMPL's discrete
        motion count), and states drawn by the batch free-space sampler.
    setup_s
        Set-up before the budget started (s): building the C-space, OMPL objects, self-tests, kernel compilation.
    params
        Every OMPL parameter of the planner with the value it planned with.
    unverified_path
        The planner's path when it failed the exact check, else (0, d).
    first_collision
        Where ``unverified_path`` first collides (``verification.Collision``), else None.
    graph
        The planner graph, when requested.
    """

    planner: str
    scenario: str
    seed: int | None
    path: NDArray[np.float64]
    raw_path: NDArray[np.float64]
    solved: bool
    exact: bool
    verified: bool
    time_to_first_solution_s: float
    total_time_s: float
    simplify_time_s: float
    first_solution_cost: float
    final_cost: float
    length: float
    raw_length: float
    min_clearance: float
    smoothness_rad: float
    roadmap_vertices: int | None
    roadmap_edges: int | None
    state_checks: int
    edge_checks: int
    sampled_states: int
    optimizing: bool = False
    setup_s: float = 0.0
    params: dict[str, str] = field(default_factory=dict)
    progress: tuple[tuple[float, float], ...] = ()
    unverified_path: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 0)), repr=False)
    first_collision: Collision | None = None
    graph: PlannerGraph | None = field(default=None, repr=False)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict; NaN and inf become None."""

        def clean(value: float) -> float | None:
            return float(value) if np.isfinite(value) else None

        return {
            "planner": self.planner,
            "scenario": self.scenario,
            "seed": self.seed,
            "solved": self.solved,
            "exact": self.exact,
            "verified": self.verified,
            "time_to_first_solution_s": clean(self.time_to_first_solution_s),
            "total_time_s": self.total_time_s,
            "simplify_time_s": self.simplify_time_s,
            "first_solution_cost": clean(self.first_solution_cost),
            "final_cost": clean(self.final_cost),
            "length": clean(self.length),
            "raw_length": clean(self.raw_length),
            "min_clearance": clean(self.min_clearance),
            "smoothness_rad": clean(self.smoothness_rad),
            "roadmap_vertices": self.roadmap_vertices,
            "roadmap_edges": self.roadmap_edges,
            "state_checks": self.state_checks,
            "edge_checks": self.edge_checks,
            "sampled_states": self.sampled_states,
            "optimizing": self.optimizing,
            "setup_s": self.setup_s,
            "params": dict(self.params),
            "progress": [list(sample) for sample in self.progress],
            "path": self.path.tolist(),
            "first_collision": None if self.first_collision is None else self.first_collision.to_json(),
            "unverified_path": self.unverified_path.tolist(),
        }
