"""Wilson score intervals and quartiles against closed forms, published values and the statistics module."""

from __future__ import annotations

import math
import statistics

import pytest
from hypothesis import given
from hypothesis import strategies as st
from motionlab.scenarios.benchmark.stats import quartiles, wilson_interval


@pytest.mark.parametrize(
    ("successes", "trials", "low", "high"),
    [
        (0, 10, 0.0, 0.2775),  # 0/10: upper bound z^2 / (n + z^2)
        (10, 10, 0.7225, 1.0),
        (5, 10, 0.2366, 0.7634),
        (81, 263, 0.2553, 0.3662),  # Wikipedia's "binomial proportion confidence interval" example
        (1, 1, 0.2065, 1.0),
    ],
)
def test_wilson_known_values(successes: int, trials: int, low: float, high: float) -> None:
    assert wilson_interval(successes, trials) == pytest.approx((low, high), abs=5e-5)


def test_wilson_zero_successes_closed_form() -> None:
    z2 = 1.959963984540054**2
    for n in (1, 3, 20, 500):
        assert wilson_interval(0, n)[1] == pytest.approx(z2 / (n + z2), rel=1e-12)


def _wilson_closed_form(k: int, n: int, z: float) -> tuple[float, float]:
    """Wilson (1927): centre (p + z^2/2n) / (1 + z^2/n), half-width z / (1 + z^2/n) sqrt(p(1-p)/n + z^2/4n^2)."""
    p, z2 = k / n, z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z / (1 + z2 / n) * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    return centre - half, centre + half


@given(st.integers(1, 2000).flatmap(lambda n: st.tuples(st.integers(0, n), st.just(n))), st.sampled_from([0.8, 0.95, 0.99]))
def test_wilson_matches_the_closed_form(case: tuple[int, int], confidence: float) -> None:
    k, n = case
    z = statistics.NormalDist().inv_cdf(0.5 + confidence / 2)
    low, high = wilson_interval(k, n, confidence)
    assert (low, high) == pytest.approx(_wilson_closed_form(k, n, z), abs=1e-12)
    assert 0.0 <= low <= k / n <= high <= 1.0
    assert (low == 0.0) == (k == 0) and (high == 1.0) == (k == n)


@pytest.mark.parametrize(("k", "n"), [(-1, 5), (6, 5), (0, 0)])
def test_wilson_rejects_bad_counts(k: int, n: int) -> None:
    with pytest.raises(ValueError, match="successes <= trials"):
        wilson_interval(k, n)


@given(st.lists(st.floats(-1e6, 1e6), min_size=2, max_size=60))
def test_quartiles_match_statistics_inclusive(values: list[float]) -> None:
    q1, median, q3 = statistics.quantiles(values, n=4, method="inclusive")
    q = quartiles(values + [float("nan")])
    assert (q.q1, q.median, q.q3) == pytest.approx((q1, median, q3), rel=1e-9, abs=1e-6)
    assert q.count == len(values)


def test_quartiles_of_nothing_are_nan() -> None:
    q = quartiles([float("nan")])
    assert q.count == 0 and all(v != v for v in (q.q1, q.median, q.q3))
