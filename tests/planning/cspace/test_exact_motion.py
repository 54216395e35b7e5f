"""The exact edge check against a dense discretized check (step 1e-4 per disk)."""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Pose2, Rectangle
from motionlab.scenarios.problems.robot_kinds import cspace_for
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet

STEP = 1e-4
"""Largest move of any disk between two densely checked states (workspace units)."""


@pytest.fixture(scope="module")
def cluttered() -> Scenario:
    obstacles = (
        Rectangle(0.45, 0.0, 0.47, 0.6),  # thin wall: a coarse check could tunnel through it
        Disk(0.08, Pose2(0.2, 0.75)),
        OrientedBox(0.12, 0.01, Pose2(0.75, 0.7, 0.6)),
        ConvexPolygon([[0.0, 0.0], [0.12, 0.0], [0.05, 0.1]], Pose2(0.7, 0.2, 0.3)),
    )
    return Scenario(
        "cluttered",
        Rectangle(0.0, 0.0, 1.0, 1.0),
        DiskFleet(np.array([0.05, 0.03, 0.04])),
        obstacles,
        ("wall", "post", "plank", "wedge"),
        np.array([[0.1, 0.1], [0.9, 0.9], [0.1, 0.9]]),
        np.array([[0.9, 0.1], [0.1, 0.5], [0.9, 0.45]]),
    )


def _dense_min_clearance(cspace, q0: np.ndarray, q1: np.ndarray) -> float:
    largest_move = np.linalg.norm((q1 - q0).reshape(-1, 2), axis=1).max()
    steps = max(1, int(np.ceil(largest_move / STEP)))
    t = np.linspace(0.0, 1.0, steps + 1)[:, None]
    return float(cspace.state_clearance(q0 + t * (q1 - q0)).min())


def test_exact_edge_check_agrees_with_dense_sampling(cluttered: Scenario) -> None:
    cspace = cspace_for(cluttered)
    rng = np.random.default_rng(11)
    starts = rng.uniform(cspace.low, cspace.high, (400, cspace.dimension))
    ends = np.clip(starts + rng.uniform(-0.4, 0.4, starts.shape), cspace.low, cspace.high)
    exact = cspace.motion_clearance(starts, ends)
    colliding_edges = 0
    for q0, q1, edge_clearance in zip(starts, ends, exact):
        dense = _dense_min_clearance(cspace, q0, q1)
        if dense < -1e-12:  # below rounding of the interpolation q0 + t (q1 - q0)
            # never "free" where the dense check finds a collision
            colliding_edges += 1
            assert edge_clearance < 0.0
            assert not cspace.is_motion_valid(q0, q1)
        else:
            # a free edge's exact clearance is the true minimum: no sample goes below it,
            # and the nearest sample is at most STEP away per disk (gaps are 2-Lipschitz)
            assert edge_clearance <= dense + 1e-12
            assert dense - edge_clearance <= 2 * STEP
            assert cspace.is_motion_valid(q0, q1) == (edge_clearance >= 0.0)
    assert colliding_edges > 100  # the sample exercises collisions, not just free edges


def test_thin_wall_is_not_tunnelled(cluttered: Scenario) -> None:
    cspace = cspace_for(cluttered)
    q0 = np.array([0.3, 0.3, 0.9, 0.9, 0.1, 0.9])
    q1 = np.array([0.6, 0.3, 0.9, 0.9, 0.1, 0.9])  # disk 0 jumps across the 0.02-wide wall
    assert cspace.is_valid(q0) and cspace.is_valid(q1)
    assert not cspace.is_motion_valid(q0, q1)


def test_crossing_disks_collide_mid_edge(cluttered: Scenario) -> None:
    cspace = cspace_for(cluttered)
    q0 = np.array([0.1, 0.9, 0.3, 0.9, 0.1, 0.1])
    q1 = np.array([0.3, 0.9, 0.1, 0.9, 0.1, 0.1])  # disks 0 and 1 swap places head-on
    assert cspace.is_valid(q0) and cspace.is_valid(q1)
    assert not cspace.is_motion_valid(q0, q1)
    assert cspace.motion_clearance(q0, q1)[0] == pytest.approx(-0.08)
