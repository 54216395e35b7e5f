"""Shared fixtures: built-in scenarios and a fresh-process runner for seeded plans."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import tracemalloc
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from motionlab.geometry.shapes import Disk, Pose2, Rectangle
from motionlab.planning.problem import Scenario
from motionlab.robots.diff_drive import DiffDrive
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


SPIN_FOOTPRINT = np.array([[-0.2, -0.2], [0.3, -0.2], [0.3, 0.2], [-0.2, 0.2]])
"""A differential drive's footprint whose farthest vertices, (0.3, +-0.2), are ``SPIN_REACH`` from its reference point."""
SPIN_REACH = math.hypot(0.3, 0.2)
SPIN_POSE = np.array([1.5, 1.5, 0.0])
"""Where ``pebble_spin_room``'s robot turns in place."""


def pebble_spin_room(gap: float) -> Scenario:
    """A 3 x 3 room holding one 0.01-radius pebble ``gap`` beyond the circle SPIN_FOOTPRINT's far corners sweep about SPIN_POSE.

    The pebble is where the corner (0.3, 0.2) is after turning by pi/8, where a step of the planners'
    conservative turning test (pi/32) ends: its stepped hulls reach 0.0004 beyond that circle there.
    """
    bearing = math.atan2(0.2, 0.3) + math.pi / 8
    centre = SPIN_POSE[:2] + (SPIN_REACH + 0.01 + gap) * np.array([math.cos(bearing), math.sin(bearing)])
    return Scenario("spin", Rectangle(0, 0, 3, 3), DiffDrive(0.4, 0.1, SPIN_FOOTPRINT), (Disk(0.01, Pose2(*centre)),), ("pebble",),
                    SPIN_POSE, SPIN_POSE + [0.0, 0.0, math.pi / 4])
