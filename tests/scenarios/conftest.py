"""Fixtures for the viewer tests: one real plan of ``big_circle`` with its planner graph, and a busy traffic run."""

from __future__ import annotations

import pytest

from motionlab import PlanOptions, PlanResult, plan
from motionlab.planning.problem import Scenario
from motionlab.scenarios.traffic.simulation import HighwayOptions, TrafficRun, simulate_traffic


@pytest.fixture(scope="session")
def big_circle_plan(big_circle: Scenario) -> PlanResult:
    """RRTConnect on ``big_circle`` with the tree recorded (unseeded: other tests may seed this process)."""
    result = plan(big_circle, "rrtconnect", 20.0, seed=None, options=PlanOptions(record_graph=True))
    assert result.solved and result.graph is not None
    return result


@pytest.fixture(scope="session")
def busy_run() -> TrafficRun:
    """150 vehicles, 120 steps, with careless merges that collide; every detection method run."""
    options = HighwayOptions(lanes=3, density=45.0, careless_share=0.5, lane_change_rate=0.2)
    return simulate_traffic(150, 120, seed=4, options=options, methods=("grid", "fcl", "all_pairs"))
