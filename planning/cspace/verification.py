"""The exact check of a returned path, and where it first collides when it fails.

A path is *verified* when every configuration lies within the C-space's
bounds and passes ``is_valid``, and every edge passes ``is_motion_valid``,
the C-space's exact continuous checks.
``planning.ompl.solve`` reports a path as solved only when it is verified;
a path that fails (possible with OMPL's discrete motion check, which only
looks at states every ``resolution``) comes back with its first collision.

The first collision on an edge a -> b is located by bisection on the prefix
motion a -> q(t), which is collision-free for every t below the first
contact and in collision beyond it, where q(t) is the C-space's
``interpolate(a, b, t)`` if it has one, else the straight line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import numeric_array
from motionlab.planning.cspace.protocol import FullCSpace, full_cspace

BISECTION_STEPS = 48
"""Halvings of the contact interval (fraction resolution 2^-48 of an edge)."""
DEPTH_SAMPLES = 1001
"""States sampled along the colliding edge to measure the deepest overlap."""


@dataclass(frozen=True)
class Collision:
    """Where a path first collides.

    Attributes
    ----------
    segment
        Index k of the first colliding edge path[k] -> path[k+1].
    fraction
        Fraction of that edge at first contact, in [0, 1].
    time
        ``segment + fraction``: the path parameter with one unit of time per edge.
    what
        What collides there, in the C-space's own words (``explain_invalid``).
    depth
        Deepest overlap along the edge (workspace units): minus the smallest
        clearance among ``DEPTH_SAMPLES`` states along it; NaN for a C-space
        without clearances.
    """

    segment: int
    fraction: float
    time: float
    what: str
    depth: float

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {"segment": self.segment, "fraction": self.fraction, "time": self.time, "what": self.what, "depth": self.depth if math.isfinite(self.depth) else None}


def _along(cspace: FullCSpace, a: Array, b: Array, t: float) -> Array:
    interpolate = getattr(cspace, "interpolate", None)
    if interpolate is not None:
        return np.asarray(interpolate(a, b, t), dtype=float)
    return a + t * (b - a)


def _edge_collision(cspace: FullCSpace, segment: int, a: Array, b: Array) -> Collision:
    if not cspace.is_valid(a):
        lo = hi = 0.0
    else:
        lo, hi = 0.0, 1.0
        for _ in range(BISECTION_STEPS):
            mid = 0.5 * (lo + hi)
            if cspace.is_motion_valid(a, _along(cspace, a, b, mid)):
                lo = mid
            else:
                hi = mid
    contact = _along(cspace, a, b, hi)
    what = cspace.explain_invalid(contact) or "the swept motion collides (no single configuration explains it)"
    samples = np.array([_along(cspace, a, b, t) for t in np.linspace(0.0, 1.0, DEPTH_SAMPLES)])
    deepest = -float(np.min(cspace.state_clearance(samples)))
    depth = max(0.0, deepest) if math.isfinite(deepest) else math.nan  # a C-space without clearances reports -inf
    return Collision(segment, hi, segment + hi, what, depth)


BOUNDS_SLACK = 1e-9
"""How far past a bound, as a fraction of that axis's extent, a waypoint may lie (rounding) and still be inside."""


def _outside_bounds(cspace: FullCSpace, path: Array) -> Collision | None:
    """The first waypoint outside the C-space's ``low``/``high`` (or with a NaN), as a collision at the start of its edge."""
    low, high = np.asarray(cspace.low, dtype=float), np.asarray(cspace.high, dtype=float)
    slack = BOUNDS_SLACK * (high - low)
    outside = ~((path >= low - slack) & (path <= high + slack))  # a NaN is outside too
    if not np.any(outside):
        return None
    k, axis = (int(i) for i in np.argwhere(outside)[0])
    what = f"configuration {k} is outside the C-space bounds on axis {axis} ({path[k, axis]:g} not in [{low[axis]:g}, {high[axis]:g}])"
    return Collision(max(0, k - 1), 1.0 if k else 0.0, float(k), what, math.nan)


def first_collision(cspace: FullCSpace, path: Array) -> Collision | None:
    """The first collision along the (k, d) ``path`` under the exact checks, or None when it is verified.

    A waypoint outside the C-space's bounds counts as one: the planners plan inside them, so such a path
    came from a sampler or a planner that broke the protocol.

    Raises
    ------
    InputError
        Naming ``cspace`` if it is not a C-space (``full_cspace``), or ``path`` unless it is numbers of
        shape (k, d), d the C-space's dimension (k may be 0).
    """
    cspace = full_cspace(cspace)
    path = numeric_array(path, "path")
    d = len(cspace.low)
    if path.size and (path.ndim != 2 or path.shape[1] != d):
        raise InputError(f"path: expected an array of shape (k, {d}), got shape {path.shape}")
    outside = _outside_bounds(cspace, path.reshape(-1, len(cspace.low))) if len(path) else None
    if outside is not None:
        return outside
    if len(path) == 1 and not cspace.is_valid(path[0]):
        return Collision(0, 0.0, 0.0, cspace.explain_invalid(path[0]) or "invalid configuration", 0.0)
    for k, (a, b) in enumerate(zip(path[:-1], path[1:])):
        if not (cspace.is_valid(a) and cspace.is_valid(b) and cspace.is_motion_valid(a, b)):
            return _edge_collision(cspace, k, a, b)
    return None
