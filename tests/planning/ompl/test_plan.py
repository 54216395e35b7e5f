"""plan(): every planner's path is verified independently; infeasible problems give no path."""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.geometry.shapes import Rectangle
from motionlab.geometry.errors import InputError
from motionlab import PLANNERS, PlanOptions, UnknownPlannerError, plan
from motionlab.planning.cspace.disk_fleet import DiskFleetCSpace
from motionlab.planning.cspace.disk_fleet_fcl import FclDiskFleetCSpace
from motionlab.planning.result import checked_planner_graph
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.disks.builtin import INFEASIBLE, builtin_scenario

DENSE_STEP = 0.002
"""Largest move of any disk between two fcl-checked states when re-verifying a path."""


def verify_with_fcl(scenario: Scenario, path: np.ndarray) -> None:
    """Independent check: python-fcl at densely interpolated states along every segment."""
    oracle = FclDiskFleetCSpace(scenario)
    for k, (q0, q1) in enumerate(zip(path[:-1], path[1:])):
        move = np.linalg.norm((q1 - q0).reshape(-1, 2), axis=1).max()
        for t in np.linspace(0.0, 1.0, max(2, int(np.ceil(move / DENSE_STEP)) + 1)):
            assert oracle.is_valid(q0 + t * (q1 - q0)), f"segment {k} collides at t={t:.4f}"


@pytest.mark.parametrize("planner", sorted(PLANNERS))
@pytest.mark.parametrize("name", ["empty", "big_circle", "narrow_passage"])
def test_paths_reach_the_goal_and_pass_an_independent_check(planner: str, name: str) -> None:
    scenario = builtin_scenario(name)
    # optimizing planners stop at their first solution here too: this test is about the path
    options = PlanOptions(stop_at_first_solution=True)
    result = plan(scenario, planner, time_limit=20.0, shortcut=True, options=options)
    assert result.solved and result.exact and result.verified
    np.testing.assert_allclose(result.path[0], scenario.start, atol=1e-12)
    np.testing.assert_allclose(result.path[-1], scenario.goal, atol=1e-12)
    verify_with_fcl(scenario, result.path)
    verify_with_fcl(scenario, result.raw_path)
    assert result.length <= result.raw_length + 1e-9
    assert result.min_clearance >= 0.0
    assert result.roadmap_vertices >= 2 and result.edge_checks > 0


@pytest.mark.parametrize("planner", sorted(PLANNERS))
@pytest.mark.parametrize("name", sorted(INFEASIBLE))
def test_infeasible_scenarios_never_return_a_path(planner: str, name: str) -> None:
    result = plan(builtin_scenario(name), planner, time_limit=0.5)
    assert not result.solved
    assert result.path.shape == (0, 8)
    assert np.isnan(result.length)


def test_optimizing_planner_records_first_and_final_cost(narrow_passage: Scenario) -> None:
    result = plan(narrow_passage, "lazyprmstar", time_limit=4.0)
    assert result.solved
    assert result.time_to_first_solution_s < result.total_time_s
    assert result.first_solution_cost >= result.final_cost - 1e-9
    times = [t for t, _ in result.progress]
    costs = [c for _, c in result.progress]
    assert times == sorted(times) and costs == sorted(costs, reverse=True)
    assert costs[-1] == pytest.approx(result.final_cost)


def test_the_progress_samples_end_at_the_returned_cost_when_the_last_improvement_came_between_reads(narrow_passage: Scenario) -> None:
    """An interval longer than the solve: the best-cost watch reads the first solution only, the solve's end read closes it."""
    result = plan(narrow_passage, "lazyprmstar", time_limit=3.0, options=PlanOptions(progress_interval=60.0))
    assert result.solved and result.progress[0][1] == result.first_solution_cost
    assert len(result.progress) == 2 and result.progress[1][1] < result.progress[0][1]  # it improved after that read
    assert result.progress[-1][1] == pytest.approx(result.final_cost)
    assert result.progress[0][0] <= result.progress[1][0]


def test_length_is_ompl_compound_length(big_circle: Scenario) -> None:
    """The reported length is the sum of per-disk distances, OMPL's compound path length."""
    result = plan(big_circle, "rrtconnect", time_limit=10.0)
    steps = np.diff(result.path.reshape(len(result.path), 4, 2), axis=0)
    assert result.length == pytest.approx(np.linalg.norm(steps, axis=-1).sum())


def test_discrete_motion_checking_solves_too(big_circle: Scenario) -> None:
    options = PlanOptions(motion_check="discrete", resolution=0.005)
    result = plan(big_circle, "rrtconnect", time_limit=10.0, options=options)
    assert result.solved
    if result.verified:
        verify_with_fcl(big_circle, result.path)


def test_coarse_discrete_checking_tunnels_and_is_not_solved() -> None:
    """A 1 mm wall across the whole square: discrete checks at a 0.5 step can step over it, exact ones cannot.

    No path exists, so whatever the coarse check lets through tunnels. It is
    not reported as solved: it comes back as the unverified path, with its
    first collision on the wall, which the closed form of the contact confirms.
    """
    wall = Scenario(
        "thin_wall",
        Rectangle(0.0, 0.0, 1.0, 1.0),
        DiskFleet(np.array([0.01])),
        (Rectangle(0.4995, 0.0, 0.5005, 1.0),),
        ("wall",),
        np.array([0.2, 0.2]),
        np.array([0.8, 0.2]),
    )
    coarse = plan(wall, "rrtconnect", 20.0, options=PlanOptions(motion_check="discrete", resolution=0.5))
    assert not coarse.solved and not coarse.verified
    assert coarse.path.shape == (0, 2) and len(coarse.unverified_path) >= 2
    hit = coarse.first_collision
    assert hit is not None and "wall" in hit.what and hit.depth > 0.0
    a, b = coarse.unverified_path[hit.segment], coarse.unverified_path[hit.segment + 1]
    contact = a + hit.fraction * (b - a)
    assert abs(contact[0] - 0.5) == pytest.approx(0.0005 + 0.01, abs=1e-6)  # the disk (radius 0.01) touches a face
    earlier = a + np.linspace(0.0, hit.fraction - 1e-6, 200)[:, None] * (b - a)
    assert np.all(np.abs(earlier[:, 0] - 0.5) >= 0.0105 - 1e-9)  # nothing collided before it on that edge
    exact = plan(wall, "rrtconnect", 0.5)
    assert not exact.solved and len(exact.unverified_path) == 0


def test_planner_graph_is_recorded_on_request(big_circle: Scenario) -> None:
    result = plan(big_circle, "prm", time_limit=10.0, options=PlanOptions(record_graph=True))
    assert result.graph is not None
    assert result.graph.vertices.shape == (result.roadmap_vertices, 8)
    assert len(result.graph.edges) == result.roadmap_edges
    assert result.graph.edges.max() < result.roadmap_vertices
    assert not result.graph.colliding.any()  # PRM only adds edges that passed the check


def test_lazy_roadmaps_carry_their_unchecked_colliding_edges(narrow_passage: Scenario) -> None:
    result = plan(narrow_passage, "lazyprmstar", time_limit=1.0, options=PlanOptions(record_graph=True))
    graph = result.graph
    assert graph is not None and graph.colliding.shape == (len(graph.edges),)
    assert graph.colliding.any() and not graph.colliding.all()
    oracle = FclDiskFleetCSpace(narrow_passage)
    for (a, b) in graph.edges[graph.colliding][:20]:  # each flagged edge really collides somewhere
        t = np.linspace(0.0, 1.0, 400)[:, None]
        states = graph.vertices[a] + t * (graph.vertices[b] - graph.vertices[a])
        assert not all(oracle.is_valid(q) for q in states)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"planner": "astar"}, "expected one of: lazyprmstar, prm, prmstar, rrt, rrtconnect"),
        ({"time_limit": 0.0}, "time_limit"),
        ({"time_limit": -1.0}, "time_limit"),
        ({"time_limit": float("nan")}, "time_limit"),
        ({"seed": -3}, "seed"),
        ({"seed": 2.5}, "seed"),
    ],
)
def test_bad_arguments_are_refused(big_circle: Scenario, kwargs: dict, message: str) -> None:
    arguments = {"planner": "rrtconnect", "time_limit": 1.0, **kwargs}
    with pytest.raises((InputError, UnknownPlannerError), match=message):
        plan(big_circle, **arguments)


@pytest.mark.parametrize("field", ["motion_check", "resolution", "state_checker"])
def test_bad_options_name_the_field(field: str) -> None:
    bad = {"motion_check": "sometimes", "resolution": 0.0, "state_checker": "magic"}
    with pytest.raises(InputError, match=field):
        PlanOptions(**{field: bad[field]})


@pytest.mark.parametrize(
    ("edges", "message"),
    [
        (np.array([[0, 5]]), r"^edges: expected vertex indices in \[0, 3\), got \[0, 5\] at row 0$"),
        (np.array([[0, 1], [-1, 2]]), r"^edges: expected vertex indices in \[0, 3\), got \[-1, 2\] at row 1$"),  # -1 wrapped to vertex 2
        (np.array([[0.0, 1.0]]), r"^edges: expected an \(E, 2\) array of integer vertex indices, got array"),
        (np.array([[True, False]]), r"^edges: expected an \(E, 2\) array of integer vertex indices"),
        (np.array([0, 1, 2]), r"^edges: expected an \(E, 2\) array of integer vertex indices"),
        ([[0, 1], [2]], r"^edges: expected an \(E, 2\) array of integer vertex indices"),
    ],
)
def test_a_planner_graph_refuses_edges_that_are_not_vertex_pairs(edges: object, message: str) -> None:
    space = DiskFleetCSpace(builtin_scenario("empty"))
    vertices = np.full((3, space.dimension), 0.5)
    with pytest.raises(InputError, match=message):
        checked_planner_graph(space, vertices, edges)
    graph = checked_planner_graph(space, vertices, np.array([[0, 1], [2, 0]]))
    assert graph.edges.dtype == np.int64 and graph.colliding.shape == (2,)
