"""Fixtures for the viewer tests: one real plan of ``big_circle`` with its planner graph."""

from __future__ import annotations

import pytest

from planning import PlanOptions, PlanResult, plan
from planning.problem import Scenario


@pytest.fixture(scope="session")
def big_circle_plan(big_circle: Scenario) -> PlanResult:
    """RRTConnect on ``big_circle`` with the tree recorded (unseeded: other tests may seed this process)."""
    result = plan(big_circle, "rrtconnect", 5.0, seed=None, options=PlanOptions(record_graph=True))
    assert result.solved and result.graph is not None
    return result
