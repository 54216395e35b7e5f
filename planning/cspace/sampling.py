"""Exactly ``count`` free configurations by repeated rejection rounds, or an error saying how many were found."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from motionlab.geometry.errors import InputError, SamplingError
from motionlab.geometry.types import Array

REJECTION_ROUNDS = 32
"""Rounds of ``count`` draws tried before giving up: a free-space fraction below about 1/32 then fails."""


def shortfall(found: Array, count: int, draws: int) -> SamplingError:
    """The error of a rejection sampler that found only ``found`` (k, d) of ``count`` configurations in ``draws`` draws."""
    return SamplingError(
        f"sample_free: found {len(found)} of {count} free configurations in {draws} draws; "
        "the free space is too small for rejection sampling",
        found=found,
    )


def require_generator(rng: object) -> np.random.Generator:
    """``rng`` itself, or ``InputError`` unless it is a ``numpy.random.Generator`` (``np.random.default_rng(seed)``)."""
    if not isinstance(rng, np.random.Generator):
        raise InputError(f"rng: expected a numpy.random.Generator such as numpy.random.default_rng(seed), got {type(rng).__name__}")
    return rng


def require_count(count: object) -> int:
    """``count`` as an int, or ``InputError`` unless it is a non-negative integer."""
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
        raise InputError(f"count: expected a non-negative integer, got {count!r}")
    return int(count)


def fill_by_rejection(free_among: Callable[[int], Array], count: int, dimension: int, rounds: int = REJECTION_ROUNDS) -> Array:
    """(count, d) free configurations collected from ``free_among(n)``, the free ones among n fresh draws.

    Raises
    ------
    InputError
        If ``count`` is not a non-negative integer.
    SamplingError
        If ``rounds`` rounds of ``count`` draws found fewer than ``count``;
        ``error.found`` holds the ones found.
    """
    require_count(count)
    found: list[Array] = []
    have = 0
    for _ in range(rounds):
        if have >= count:
            break
        batch = np.asarray(free_among(int(count)), dtype=float).reshape(-1, dimension)
        found.append(batch)
        have += len(batch)
    if have < count:
        kept = np.concatenate(found) if found else np.zeros((0, dimension))
        raise shortfall(kept, count, rounds * count)
    return np.concatenate(found)[:count] if found else np.zeros((0, dimension))
