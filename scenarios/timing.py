"""Timing shared by the per-domain ``bench.py`` scripts."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")


def best_time(function: Callable[[], T], repeats: int) -> tuple[float, T]:
    """Smallest wall time (s) of ``repeats`` >= 1 calls of ``function``, and the last call's result."""
    if repeats < 1:
        raise ValueError(f"repeats: expected at least 1, got {repeats}")
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - started)
    return min(times), result
