"""PRM's first solution is seen at the edge that connects the roadmap, not at OMPL's next phase boundary.

OMPL's Python bindings grow PRM's roadmap for 0.1 s before they first look
for a path. Stopped at the connecting edge, PRM adds no edge after it but
the rest of that milestone's neighbour checks: the edge counts say so
without reading a clock, on a busy machine as on an idle one.
"""

from __future__ import annotations

import numpy as np
import pytest

from motionlab import PlanOptions, plan
from motionlab.planning.ompl.first_connection import RoadmapConnectivity
from motionlab.scenarios.disks.builtin import builtin_scenario


def test_union_find_sees_the_edge_that_joins_start_and_a_goal() -> None:
    start, goals = np.array([0.0, 0.0]), np.array([[5.0, 5.0], [6.0, 6.0]])
    watch = RoadmapConnectivity(start, goals, clock_start=0.0)
    a, b, c = np.array([1.0, 1.0]), np.array([2.0, 2.0]), np.array([3.0, 3.0])
    assert not watch.add_edge(start, a)
    assert not watch.add_edge(b, goals[1])
    assert not watch.add_edge(c, a)
    assert watch.connected_at is None
    assert watch.add_edge(c, b)  # start-a-c-b-goal
    assert watch.connected_at is not None
    assert not watch.add_edge(a, b)  # reported once


@pytest.mark.parametrize("name", ["empty", "narrow_passage"])
@pytest.mark.parametrize("planner", ["prm", "prmstar"])
def test_prm_stops_at_the_connecting_edge(monkeypatch, planner: str, name: str) -> None:
    watches: list[RoadmapConnectivity] = []
    original = RoadmapConnectivity.__init__

    def recording(self, *args, **kwargs) -> None:
        original(self, *args, **kwargs)
        watches.append(self)

    monkeypatch.setattr(RoadmapConnectivity, "__init__", recording)
    result = plan(builtin_scenario(name), planner, time_limit=30.0, options=PlanOptions(stop_at_first_solution=True))
    assert result.solved and result.verified
    (watch,) = watches
    assert watch.edges_at_connection is not None
    neighbours = int(result.params.get("max_nearest_neighbors", 64))  # PRM*'s k grows with the roadmap; 64 bounds it here
    assert watch.edges_seen - watch.edges_at_connection < neighbours, "PRM kept growing after start and goal were connected"
    assert result.time_to_first_solution_s <= result.total_time_s


def test_a_prmstar_that_kept_optimizing_does_not_claim_its_final_cost_as_its_first() -> None:
    # The roadmap monitor knows when start and goal joined, not the path's cost then; the path returned
    # after the whole budget costs less than that first one, so reporting it as the first would mislead.
    scenario = builtin_scenario("big_circle")
    full = plan(scenario, "prmstar", time_limit=0.5, options=PlanOptions(iterations=20_000))
    assert full.solved and full.time_to_first_solution_s < full.total_time_s
    assert np.isnan(full.first_solution_cost)
    first = plan(scenario, "prmstar", time_limit=0.5, options=PlanOptions(stop_at_first_solution=True))
    assert first.solved and first.first_solution_cost == pytest.approx(first.raw_length)
