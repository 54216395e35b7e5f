"""The kernels' random stream: bit-exact against a pure-Python xoshiro256** and SplitMix64, and its laws by KS tests.

Oracles: the generators' published definitions written out with Python
integers, SplitMix64's published first output for seed 0, and scipy's
uniform and normal distributions.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from motionlab.geometry import compiled_random as cr

_MASK = (1 << 64) - 1


def _reference_words(seed: int, count: int) -> tuple[list[int], list[int]]:
    """The SplitMix64-filled state for ``seed`` and the first ``count`` xoshiro256** outputs, in Python integers."""
    counter, state = seed, []
    for _ in range(4):
        counter = (counter + 0x9E3779B97F4A7C15) & _MASK
        z = counter
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
        state.append(z ^ (z >> 31))

    def rotate(x: int, k: int) -> int:
        return ((x << k) | (x >> (64 - k))) & _MASK

    s0, s1, s2, s3 = state
    words = []
    for _ in range(count):
        words.append((rotate((s1 * 5) & _MASK, 7) * 9) & _MASK)
        shifted = (s1 << 17) & _MASK
        s2 ^= s0
        s3 ^= s1
        s1 ^= s2
        s0 ^= s3
        s2 ^= shifted
        s3 = rotate(s3, 45)
    return state, words


@pytest.mark.parametrize("seed", [0, 1, 12345, 2**63 - 1])
def test_the_stream_matches_the_published_generators_bit_for_bit(seed: int) -> None:
    state, words = _reference_words(seed, 50)
    compiled = cr.stream(seed)
    assert [int(w) for w in compiled] == state
    assert [int(cr.next_word(compiled)) for _ in range(50)] == words


def test_splitmix_seeds_zero_as_published() -> None:
    assert int(cr.stream(0)[0]) == 0xE220A8397B1DCDAF


def _draws(draw: object, count: int, *args: int) -> np.ndarray:
    state = cr.stream(7)
    return np.array([draw(state, *args) for _ in range(count)])  # type: ignore[operator]


def test_uniform_and_normal_draws_follow_their_laws() -> None:
    uniform = _draws(cr.uniform, 20_000)
    assert uniform.min() >= 0.0 and uniform.max() < 1.0
    assert stats.kstest(uniform, "uniform").pvalue > 1e-3
    assert stats.kstest(_draws(cr.standard_normal, 20_000), "norm").pvalue > 1e-3


def test_integers_below_n_cover_the_range_evenly() -> None:
    values = _draws(cr.below, 30_000, 6)
    counts = np.bincount(values, minlength=6)
    assert values.min() == 0 and values.max() == 5
    assert stats.chisquare(counts).pvalue > 1e-3
    assert set(_draws(cr.below, 100, 1)) == {0}


def test_uniform_box_fills_the_box_uniformly() -> None:
    low, high = np.array([-1.0, 2.0, 0.5]), np.array([1.0, 2.5, 3.0])
    points = cr.uniform_box(3, 5000, low, high)
    assert points.shape == (5000, 3)
    for column in range(3):
        law = stats.uniform(low[column], high[column] - low[column])
        assert stats.kstest(points[:, column], law.cdf).pvalue > 1e-3
    np.testing.assert_array_equal(points, cr.uniform_box(3, 5000, low, high))  # a seed repeats its draws


def test_seeds_come_from_the_generator_and_differ_per_call() -> None:
    rng, again = np.random.default_rng(5), np.random.default_rng(5)
    seeds = [cr.seed_from(rng) for _ in range(100)]
    assert seeds == [cr.seed_from(again) for _ in range(100)]
    assert len(set(seeds)) == 100
    assert all(0 <= s < 2**63 for s in seeds)
