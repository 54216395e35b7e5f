"""Compiled (numba) clearance kernels for a fleet of disks among disks and convex polygons.

These are the planning hot path: OMPL calls a validity check once per state
and once per edge, so the per-call cost matters more than batch throughput.
Each kernel loops over a batch of M configurations with early exit, which
serves one-state calls (M = 1, a few microseconds) and large batches alike.

Conventions: a configuration is a flat (2N,) row ``[x0, y0, x1, y1, ...]``;
``bounds`` is ``(xmin, ymin, xmax, ymax)``; ``circles`` is (C, 3) rows
``(cx, cy, r)``; ``polygons`` is (P, K, 2) counter-clockwise convex vertex
lists padded by repeating the last vertex (see ``ObstacleSet``). Clearance
is the smallest gap to a wall, obstacle or other disk; negative means
overlap. Edges are straight-line motions over a common unit time.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from motionlab.geometry.compiled_random import stream, uniform


@njit(cache=True, inline="always")
def _point_segment(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    dx, dy = bx - ax, by - ay
    denom = dx * dx + dy * dy
    t = 0.0
    if denom > 0.0:
        t = ((px - ax) * dx + (py - ay) * dy) / denom
        t = min(1.0, max(0.0, t))
    ex, ey = px - (ax + t * dx), py - (ay + t * dy)
    return math.sqrt(ex * ex + ey * ey)


@njit(cache=True, inline="always")
def _orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@njit(cache=True, inline="always")
def _on_box(ax: float, ay: float, bx: float, by: float, px: float, py: float) -> bool:
    return min(ax, bx) <= px <= max(ax, bx) and min(ay, by) <= py <= max(ay, by)


@njit(cache=True)
def _segments_touch(ax: float, ay: float, bx: float, by: float, cx: float, cy: float, dx: float, dy: float) -> bool:
    d1 = _orient(cx, cy, dx, dy, ax, ay)
    d2 = _orient(cx, cy, dx, dy, bx, by)
    d3 = _orient(ax, ay, bx, by, cx, cy)
    d4 = _orient(ax, ay, bx, by, dx, dy)
    if d1 * d2 < 0.0 and d3 * d4 < 0.0:
        return True
    return (
        (d1 == 0.0 and _on_box(cx, cy, dx, dy, ax, ay))
        or (d2 == 0.0 and _on_box(cx, cy, dx, dy, bx, by))
        or (d3 == 0.0 and _on_box(ax, ay, bx, by, cx, cy))
        or (d4 == 0.0 and _on_box(ax, ay, bx, by, dx, dy))
    )


@njit(cache=True)
def _point_polygon(px: float, py: float, poly: NDArray[np.float64]) -> float:
    """Signed distance from a point to a convex polygon (negative inside)."""
    k = poly.shape[0]
    inside = True
    best = np.inf
    for e in range(k):
        ax, ay = poly[e, 0], poly[e, 1]
        bx, by = poly[(e + 1) % k, 0], poly[(e + 1) % k, 1]
        if _orient(ax, ay, bx, by, px, py) < 0.0:
            inside = False
        best = min(best, _point_segment(px, py, ax, ay, bx, by))
    return -best if inside else best


@njit(cache=True)
def _segment_polygon(ax: float, ay: float, bx: float, by: float, poly: NDArray[np.float64]) -> float:
    """Distance from segment [a, b] to a convex polygon (0 on contact or containment)."""
    if _point_polygon(ax, ay, poly) <= 0.0:
        return 0.0
    k = poly.shape[0]
    best = np.inf
    for e in range(k):
        cx, cy = poly[e, 0], poly[e, 1]
        dx, dy = poly[(e + 1) % k, 0], poly[(e + 1) % k, 1]
        if _segments_touch(ax, ay, bx, by, cx, cy, dx, dy):
            return 0.0
        best = min(
            best,
            _point_segment(ax, ay, cx, cy, dx, dy),
            _point_segment(bx, by, cx, cy, dx, dy),
            _point_segment(cx, cy, ax, ay, bx, by),
            _point_segment(dx, dy, ax, ay, bx, by),
        )
    return best


@njit(cache=True)
def _wall_gap(x: float, y: float, r: float, bounds: NDArray[np.float64]) -> float:
    return min(x - bounds[0] - r, bounds[2] - x - r, y - bounds[1] - r, bounds[3] - y - r)


@njit(cache=True, inline="always")
def _finite_row(q: NDArray[np.float64], row: int) -> bool:
    """Whether every coordinate of configuration ``q[row]`` is finite (a NaN slips through ``min`` unseen)."""
    for k in range(q.shape[1]):
        if not math.isfinite(q[row, k]):
            return False
    return True


@njit(cache=True)
def state_clearance(
    q: NDArray[np.float64],
    radii: NDArray[np.float64],
    bounds: NDArray[np.float64],
    circles: NDArray[np.float64],
    polygons: NDArray[np.float64],
    stop_below: float,
) -> NDArray[np.float64]:
    """(M,) clearance of configurations ``q`` (M, 2N).

    A row's scan stops as soon as its clearance drops below ``stop_below``
    (pass ``-inf`` for exact minima, 0 for a fast validity test). A row with a
    coordinate that is not finite scores ``-inf``: it is nowhere, so it collides.
    """
    m, n = q.shape[0], radii.shape[0]
    out = np.empty(m)
    for row in range(m):
        if not _finite_row(q, row):
            out[row] = -np.inf
            continue
        best = np.inf
        for i in range(n):
            x, y, r = q[row, 2 * i], q[row, 2 * i + 1], radii[i]
            best = min(best, _wall_gap(x, y, r, bounds))
            for c in range(circles.shape[0]):
                best = min(best, math.hypot(x - circles[c, 0], y - circles[c, 1]) - circles[c, 2] - r)
            for p in range(polygons.shape[0]):
                best = min(best, _point_polygon(x, y, polygons[p]) - r)
            for j in range(i + 1, n):
                best = min(best, math.hypot(x - q[row, 2 * j], y - q[row, 2 * j + 1]) - r - radii[j])
            if best < stop_below:
                break
        out[row] = best
    return out


@njit(cache=True)
def _pairwise_apart(q: NDArray[np.float64], radii: NDArray[np.float64]) -> bool:
    """Whether no two disks of configuration ``q`` (2N,) overlap; stops at the first pair that does."""
    n = radii.shape[0]
    for i in range(n):
        for j in range(i + 1, n):
            dx, dy, reach = q[2 * i] - q[2 * j], q[2 * i + 1] - q[2 * j + 1], radii[i] + radii[j]
            if dx * dx + dy * dy < reach * reach:
                return False
    return True


@njit(cache=True)
def sample_free_configurations(
    seed: int,
    count: int,
    low: NDArray[np.float64],
    high: NDArray[np.float64],
    radii: NDArray[np.float64],
    bounds: NDArray[np.float64],
    circles: NDArray[np.float64],
    polygons: NDArray[np.float64],
    max_draws: int,
) -> NDArray[np.float64]:
    """Up to ``count`` collision-free configurations (k, 2N), uniform on the free space, from ``max_draws`` disk draws.

    Each candidate places its disks one by one, each by rejection against
    the walls and obstacles alone (uniform in the centre box ``low``-``high``),
    and is kept if no two disks overlap. Both steps are exact rejection, so
    the kept rows are uniform on the free space. Drawing stops after
    ``max_draws`` disk positions in all, so fewer than ``count`` rows come
    back when the free space is too small. The draws come from the stream
    of ``seed`` (``compiled_random``).
    """
    n = radii.shape[0]
    state = stream(seed)
    out = np.empty((count, 2 * n))
    found, draws = 0, 0
    while found < count and draws < max_draws:
        placed = 0
        while placed < n and draws < max_draws:
            draws += 1
            x = low[2 * placed] + uniform(state) * (high[2 * placed] - low[2 * placed])
            y = low[2 * placed + 1] + uniform(state) * (high[2 * placed + 1] - low[2 * placed + 1])
            r = radii[placed]
            # The per-disk gap of state_clearance, written out: a shared numba helper measured 12-20% slower
            # in state_clearance, which every isValid calls.
            gap = _wall_gap(x, y, r, bounds)
            for c in range(circles.shape[0]):
                gap = min(gap, math.hypot(x - circles[c, 0], y - circles[c, 1]) - circles[c, 2] - r)
            for p in range(polygons.shape[0]):
                gap = min(gap, _point_polygon(x, y, polygons[p]) - r)
            if gap >= 0.0:
                out[found, 2 * placed], out[found, 2 * placed + 1] = x, y
                placed += 1
        if placed < n:
            break
        if _pairwise_apart(out[found], radii):
            found += 1
    return out[:found]


@njit(cache=True)
def motion_clearance(
    q0: NDArray[np.float64],
    q1: NDArray[np.float64],
    radii: NDArray[np.float64],
    bounds: NDArray[np.float64],
    circles: NDArray[np.float64],
    polygons: NDArray[np.float64],
    stop_below: float,
) -> NDArray[np.float64]:
    """(M,) exact minimum clearance along straight-line motions ``q0 -> q1``, each (M, 2N).

    A non-negative value is the exact minimum over the motion. A negative value
    means a collision; its size is not a penetration depth (a swept disk that
    touches an obstacle scores minus its radius however deep it goes).

    The workspace is convex, so wall gaps are checked at the endpoints. A disk
    sweeping a segment misses an obstacle when the segment's distance to it is
    at least the radius. Two disks' offset is linear in time, so their closest
    approach is at the clamped vertex of a quadratic. A motion with an endpoint
    coordinate that is not finite scores ``-inf``.
    """
    m, n = q0.shape[0], radii.shape[0]
    out = np.empty(m)
    for row in range(m):
        if not (_finite_row(q0, row) and _finite_row(q1, row)):
            out[row] = -np.inf
            continue
        best = np.inf
        for i in range(n):
            ax, ay = q0[row, 2 * i], q0[row, 2 * i + 1]
            bx, by = q1[row, 2 * i], q1[row, 2 * i + 1]
            r = radii[i]
            best = min(best, _wall_gap(ax, ay, r, bounds), _wall_gap(bx, by, r, bounds))
            for c in range(circles.shape[0]):
                gap = _point_segment(circles[c, 0], circles[c, 1], ax, ay, bx, by) - circles[c, 2] - r
                best = min(best, max(gap, -r))
            for p in range(polygons.shape[0]):
                best = min(best, _segment_polygon(ax, ay, bx, by, polygons[p]) - r)
            for j in range(i + 1, n):
                d0x, d0y = ax - q0[row, 2 * j], ay - q0[row, 2 * j + 1]
                vx = (bx - q1[row, 2 * j]) - d0x
                vy = (by - q1[row, 2 * j + 1]) - d0y
                vv = vx * vx + vy * vy
                t = 0.0
                if vv > 0.0:
                    t = min(1.0, max(0.0, -(d0x * vx + d0y * vy) / vv))
                best = min(best, math.hypot(d0x + t * vx, d0y + t * vy) - r - radii[j])
            if best < stop_below:
                break
        out[row] = best
    return out


@njit(cache=True)
def disk_obstacle_gaps(
    centers: NDArray[np.float64], radii: NDArray[np.float64], circles: NDArray[np.float64], polygons: NDArray[np.float64]
) -> NDArray[np.float64]:
    """(N, C + P) gap between each disk (centres (N, 2)) and each obstacle, circles first."""
    n, c_count = centers.shape[0], circles.shape[0]
    out = np.empty((n, c_count + polygons.shape[0]))
    for i in range(n):
        x, y, r = centers[i, 0], centers[i, 1], radii[i]
        for c in range(c_count):
            out[i, c] = math.hypot(x - circles[c, 0], y - circles[c, 1]) - circles[c, 2] - r
        for p in range(polygons.shape[0]):
            out[i, c_count + p] = _point_polygon(x, y, polygons[p]) - r
    return out
