"""Shared fixtures: built-in scenarios and a fresh-process runner for seeded plans."""

from __future__ import annotations

import json
import subprocess
import sys
import tracemalloc
from collections.abc import Callable
from pathlib import Path

import pytest

from motionlab.planning.problem import Scenario
from motionlab.scenarios.disks.builtin import builtin_scenario

REPO_ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def narrow_passage() -> Scenario:
    return builtin_scenario("narrow_passage")


@pytest.fixture(scope="session")
def big_circle() -> Scenario:
    return builtin_scenario("big_circle")


def traced_peak_bytes(run: Callable[[], object]) -> int:
    """Peak memory Python allocated while ``run()`` ran (tracemalloc), bytes: the oracle of the memory estimates."""
    tracemalloc.start()
    try:
        run()
        return int(tracemalloc.get_traced_memory()[1])
    finally:
        tracemalloc.stop()


def run_cli(*args: str, timeout: float = 120.0) -> subprocess.CompletedProcess[str]:
    """Run ``motionlab ARGS`` in a fresh interpreter (fresh OMPL seed state)."""
    return subprocess.run(
        [sys.executable, "-m", "motionlab.scenarios.cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=REPO_ROOT,
    )


@pytest.fixture
def cli() -> Callable[..., subprocess.CompletedProcess[str]]:
    return run_cli


@pytest.fixture
def plan_json() -> Callable[..., dict]:
    """Plan in a fresh process through the CLI and return its JSON output."""

    def run(*args: str) -> dict:
        completed = run_cli("plan", "--json", *args)
        assert completed.stdout, completed.stderr
        return json.loads(completed.stdout)

    return run
