"""A random stream for compiled kernels: xoshiro256** seeded by SplitMix64 from one word of a numpy generator.

A kernel that samples (``disk_fleet_kernels.sample_free_configurations``,
``planning.ompl.reuse_kernel.mix_references``) takes an integer ``seed`` and
draws from its own stream, instead of taking a ``numpy.random.Generator``.
numba unboxes a Generator through its bit generator's ctypes interface on
every call: 20-30 us per call, about 90 us the first time inside a solve,
where an integer argument costs well under a microsecond. The caller draws
the seed from its Generator with ``seed_from`` (one raw word), so a seeded
generator still gives the same draws every run, and every call continues
the caller's stream instead of repeating one.

The stream is xoshiro256** (Blackman and Vigna 2018, "Scrambled linear
pseudorandom number generators"), its 256-bit state filled from the seed by
SplitMix64, as its authors recommend: four outputs of SplitMix64's bijective
mixer at distinct counters are never all zero, so the state is never the
all-zero one xoshiro must avoid.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

_GOLDEN_GAMMA = np.uint64(0x9E3779B97F4A7C15)
_MIX_1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX_2 = np.uint64(0x94D049BB133111EB)
_UNIT = 1.0 / 9007199254740992.0  # 2^-53: a 53-bit integer times this is a double in [0, 1)


def seed_from(rng: np.random.Generator) -> int:
    """A kernel seed in [0, 2^63): one raw 64-bit word of ``rng``'s bit generator, halved so numba types it int64."""
    return int(rng.bit_generator.random_raw()) >> 1


@njit(cache=True)
def stream(seed: int) -> NDArray[np.uint64]:
    """The 4-word xoshiro256** state for ``seed``: four SplitMix64 outputs."""
    state = np.empty(4, dtype=np.uint64)
    counter = np.uint64(seed)
    for word in range(4):
        counter += _GOLDEN_GAMMA
        z = counter
        z = (z ^ (z >> np.uint64(30))) * _MIX_1
        z = (z ^ (z >> np.uint64(27))) * _MIX_2
        state[word] = z ^ (z >> np.uint64(31))
    return state


@njit(cache=True, inline="always")
def _rotate_left(x: np.uint64, k: int) -> np.uint64:
    return (x << np.uint64(k)) | (x >> np.uint64(64 - k))


@njit(cache=True)
def next_word(state: NDArray[np.uint64]) -> np.uint64:
    """The next 64-bit output of the stream (advances ``state``)."""
    s0, s1, s2, s3 = state[0], state[1], state[2], state[3]
    result = _rotate_left(s1 * np.uint64(5), 7) * np.uint64(9)
    shifted = s1 << np.uint64(17)
    s2 ^= s0
    s3 ^= s1
    s1 ^= s2
    s0 ^= s3
    s2 ^= shifted
    state[0], state[1], state[2], state[3] = s0, s1, s2, _rotate_left(s3, 45)
    return result


@njit(cache=True)
def uniform(state: NDArray[np.uint64]) -> float:
    """A double uniform on [0, 1): the top 53 bits of the next word."""
    return float(next_word(state) >> np.uint64(11)) * _UNIT


@njit(cache=True)
def below(state: NDArray[np.uint64], n: int) -> int:
    """An integer uniform on [0, n) for n >= 1 (bias below n / 2^53)."""
    return min(int(uniform(state) * n), n - 1)


@njit(cache=True)
def standard_normal(state: NDArray[np.uint64]) -> float:
    """A standard normal draw (Box-Muller, from two uniforms)."""
    radius = math.sqrt(-2.0 * math.log(1.0 - uniform(state)))  # 1 - u is in (0, 1]: the log is finite
    return radius * math.cos(2.0 * math.pi * uniform(state))


@njit(cache=True)
def uniform_box(seed: int, count: int, low: NDArray[np.float64], high: NDArray[np.float64]) -> NDArray[np.float64]:
    """(count, d) points uniform in the box ``low``-``high`` (each (d,)), from the stream of ``seed``.

    One compiled call: numpy's ``Generator.uniform`` with array bounds took
    about 70 us the first time inside a solve, for 32 rows.
    """
    out = np.empty((count, low.shape[0]))
    state = stream(seed)
    for row in range(count):
        for c in range(low.shape[0]):
            out[row, c] = low[c] + uniform(state) * (high[c] - low[c])
    return out
