"""The compiled draw of the ``"reuse"`` sampler: configurations built factor by factor from reference configurations.

``adapters.FreeSpaceSampler`` explains the scheme; this is its inner loop,
one compiled call per batch, seeded from the sampler's own
``numpy.random.Generator`` (``geometry.compiled_random`` says why it takes
a seed), so a batch costs tens of microseconds instead of the ~0.5 ms of a
dozen small numpy calls.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from motionlab.geometry.compiled_random import below, standard_normal, stream, uniform


@njit(cache=True)
def mix_references(
    seed: int,
    references: NDArray[np.float64],
    anchors: int,
    draws: NDArray[np.float64],
    factor_columns: NDArray[np.int64],
    factor_extents: NDArray[np.float64],
    low: NDArray[np.float64],
    high: NDArray[np.float64],
    keep_rows: NDArray[np.float64],
    movers: NDArray[np.int64],
    local: float,
    scale: float,
    anchor: float,
    stations: float,
) -> NDArray[np.float64]:
    """(B, d) configurations, one per row of ``draws`` (B, d), each built from a random row of ``references`` (R, d).

    The reference is one of the first ``anchors`` rows (the start and the
    goals) with probability ``anchor``, else any row.

    Factor ``f`` spans columns ``factor_columns[f]:factor_columns[f + 1]``.
    Each row draws one row ``keeps`` of ``keep_rows`` (K, F) uniformly (none
    when K is 1). For each row and factor: with probability ``keeps[f]`` the reference's
    coordinates are kept (in a row that would keep them all, one factor of
    ``movers`` drawn uniformly changes instead); else,
    with probability ``local``, they move by a Gaussian of standard deviation
    ``scale * factor_extents[f]`` per coordinate, unless that leaves
    ``low``-``high``; else the row of ``draws`` gives them.

    With probability ``stations`` (when there are at least two anchors) a row
    is a *station* instead: each factor takes its coordinates from an anchor
    drawn for it alone, so every factor sits at its own start or goal, and
    one factor of ``movers`` takes the row of ``draws``. Those are the
    configurations a plan moving one factor at a time passes through. At 0
    no extra choice is drawn, so the stream is that of the scheme above.
    The choices come from the stream of ``seed`` (``compiled_random``).
    """
    rows, factors = draws.shape[0], factor_extents.shape[0]
    state = stream(seed)
    out = np.empty_like(draws)
    rolls = np.empty(factors)
    for row in range(rows):
        if stations > 0.0 and anchors > 1 and uniform(state) < stations:
            mover = movers[below(state, movers.shape[0])]
            for f in range(factors):
                station = references[below(state, anchors)]
                for c in range(factor_columns[f], factor_columns[f + 1]):
                    out[row, c] = draws[row, c] if f == mover else station[c]
            continue
        pool = anchors if anchors > 0 and uniform(state) < anchor else references.shape[0]
        reference = references[below(state, pool)]
        keeps = keep_rows[0] if keep_rows.shape[0] == 1 else keep_rows[below(state, keep_rows.shape[0])]
        kept_all = True
        for f in range(factors):
            rolls[f] = uniform(state)
            kept_all = kept_all and rolls[f] < keeps[f]
        if kept_all:
            rolls[movers[below(state, movers.shape[0])]] = 1.0  # a copy of a reference is no new sample
        for f in range(factors):
            start, stop = factor_columns[f], factor_columns[f + 1]
            source = 0  # 0: the draw, 1: the reference, 2: a move near it
            if rolls[f] < keeps[f]:
                source = 1
            elif rolls[f] < keeps[f] + (1.0 - keeps[f]) * local:
                source = 2
                for c in range(start, stop):
                    out[row, c] = reference[c] + standard_normal(state) * scale * factor_extents[f]
                    if out[row, c] < low[c] or out[row, c] > high[c]:
                        source = 0  # leaving the bounds takes the draw instead (clipping would pile samples on the walls)
            for c in range(start, stop):
                if source == 0:
                    out[row, c] = draws[row, c]
                elif source == 1:
                    out[row, c] = reference[c]
    return out
