"""The planning metric and interpolation of a topology: exactly what its OMPL state space does.

``motionlab.planning.ompl.spaces`` builds one OMPL subspace per factor, each
of weight 1 in a compound space, so OMPL's distance is the sum of the
factors' distances:

- ``RealVectorBlock``: Euclidean, with straight-line interpolation;
- ``SE2Block``: OMPL's ``SE2StateSpace``, the planar distance plus
  ``SE2_HEADING_WEIGHT`` times the shortest heading difference (rad), with
  (x, y) on the straight line and the heading along the shorter arc,
  wrapped into [-pi, pi).

A C-space that gives a topology but no ``distance``/``interpolate`` gets
these (``protocol.full_cspace``), so its path lengths, the planner's costs and
the states the planner places all follow one metric.
"""

from __future__ import annotations

import math

import numpy as np

from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array, unit_fraction
from motionlab.planning.cspace.topology import SE2Block, Topology, require_factors
from motionlab.robots.diff_drive import wrap_angle

SE2_HEADING_WEIGHT = 0.5
"""Weight of the heading in OMPL's SE(2) distance (its ``SE2StateSpace`` adds SO(2) with weight 0.5)."""


def _factor_slices(topology: Topology) -> list[tuple[bool, slice]]:
    """(is SE(2), the factor's columns) for each factor in turn; ``InputError`` as ``require_factors`` for anything
    but a non-empty tuple (or list) of ``RealVectorBlock``/``SE2Block`` factors."""
    slices, offset = [], 0
    for factor in require_factors(topology):
        slices.append((isinstance(factor, SE2Block), slice(offset, offset + factor.dimension)))
        offset += factor.dimension
    return slices


def _dimension(slices: list[tuple[bool, slice]]) -> int:
    """The number of coordinates of the factors whose ``_factor_slices`` are ``slices``."""
    return slices[-1][1].stop


def _configuration(value: object, field: str, slices: list[tuple[bool, slice]]) -> Array:
    """``value`` as a (d,) float array of finite numbers, d the factors' coordinates, or ``InputError`` naming ``field``."""
    return finite_array(value, field, (_dimension(slices),))


def topology_distance(topology: Topology, a: Array, b: Array) -> float:
    """OMPL's distance between configurations ``a`` and ``b`` of ``topology`` (workspace units plus weighted rad).

    Raises ``InputError`` naming ``topology``, ``a`` or ``b`` for a wrong topology, or a configuration that is not
    finite numbers of its dimension.
    """
    slices = _factor_slices(topology)
    a, b = _configuration(a, "a", slices), _configuration(b, "b", slices)
    total = 0.0
    for is_se2, columns in slices:
        qa, qb = a[columns], b[columns]
        if is_se2:
            turn = abs(float(wrap_angle(qb[2] - qa[2])))
            total += math.hypot(qb[0] - qa[0], qb[1] - qa[1]) + SE2_HEADING_WEIGHT * turn
        else:
            total += float(np.linalg.norm(qb - qa))
    return total


def topology_interpolate(topology: Topology, a: Array, b: Array, t: float) -> Array:
    """The configuration at fraction ``t`` in [0, 1] of OMPL's interpolation from ``a`` to ``b``.

    Raises ``InputError`` naming the argument, as ``topology_distance`` does, and ``t`` outside [0, 1].
    """
    slices = _factor_slices(topology)
    a, b = _configuration(a, "a", slices), _configuration(b, "b", slices)
    t = unit_fraction(t, "t")
    q = a + t * (b - a)
    for is_se2, columns in slices:
        if is_se2:
            heading = columns.start + 2
            q[heading] = float(wrap_angle(a[heading] + t * float(wrap_angle(b[heading] - a[heading]))))
    return q


def topology_path_length(topology: Topology, path: Array) -> float:
    """Length of a (k, d) path in OMPL's metric of ``topology``: the sum of ``topology_distance`` over its edges.

    Raises ``InputError`` naming ``topology`` or ``path`` (not finite numbers of shape (k, d)).
    """
    path = finite_array(path, "path", (None, _dimension(_factor_slices(topology))))
    return float(sum(topology_distance(topology, a, b) for a, b in zip(path[:-1], path[1:])))
