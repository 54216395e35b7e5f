"""Run specs: configuration names, stable keys, and exact scenario round trips."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.geometry.budget import WORK_LIMIT_S, require_affordable
from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Pose2, Rectangle
from motionlab.geometry.errors import InputError, UnknownPlannerError
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.benchmark.runs import (
    FIRST_SEED,
    RUN_OVERHEAD_S,
    PlannerConfig,
    build_runs,
    parse_config,
    spec_from_json,
    spec_to_json,
    sweep_cost,
)
from motionlab.scenarios.problems.json_format import scenario_from_json, scenario_to_json
from motionlab.scenarios.disks.builtin import BUILDERS, builtin_scenario


@pytest.mark.parametrize(
    ("name", "planner", "shortcut"),
    [("prm", "prm", False), ("prmstar+shortcut", "prmstar", True), ("lazyprmstar", "lazyprmstar", False)],
)
def test_parse_config_round_trips_the_name(name: str, planner: str, shortcut: bool) -> None:
    config = parse_config(name)
    assert (config.planner, config.shortcut, config.name) == (planner, shortcut, name)


def test_unknown_planner_lists_the_registered_names() -> None:
    with pytest.raises(UnknownPlannerError, match="expected one of: .*prmstar.*rrt"):
        parse_config("rrtstar")
    with pytest.raises(ValueError, match="only option is '\\+shortcut'"):
        parse_config("prm+smooth")


@pytest.mark.parametrize("name", ["rrtconnect[]", "rrtconnect[]+shortcut"])
def test_empty_brackets_are_refused_not_a_second_name_for_the_same_config(name: str) -> None:
    """``rrtconnect[]`` ran as ``rrtconnect`` under another name: its own row in every table, and its runs done again."""
    with pytest.raises(InputError, match=r"^planner: expected NAME, NAME\[PARAM=VALUE,...\] or either with \+shortcut, got 'rrtconnect\[\]"):
        parse_config(name)


def test_stop_first_ends_an_optimizing_config_at_its_first_solution_for_ompl_and_klampt() -> None:
    ours, peer = parse_config("prmstar[stop=first]"), parse_config("klampt:lazyprm*[stop=first]")
    assert ours.name == "prmstar[stop=first]" and ours.options().stop_at_first_solution
    assert peer.name == "klampt:lazyprm*[stop=first]" and peer.options().stop_at_first_solution
    assert not parse_config("prmstar").options().stop_at_first_solution
    with pytest.raises(InputError, match="planner prmstar\\[stop=later\\]: stop: expected 'first'"):
        parse_config("prmstar[stop=later]")
    with pytest.raises(InputError, match="Klampt configs take no parameters but stop=first"):
        parse_config("klampt:prm[range=0.3]")


def _specs() -> list:
    return build_runs([builtin_scenario("empty"), builtin_scenario("barrier")], [parse_config("rrt"), parse_config("prm+shortcut")], 3, 0.5)


def test_build_runs_covers_every_combination_with_unique_keys() -> None:
    specs = _specs()
    assert len(specs) == 2 * 2 * 3
    assert {s.seed for s in specs} == {FIRST_SEED, FIRST_SEED + 1, FIRST_SEED + 2}
    assert len({s.key for s in specs}) == len(specs)


def test_key_changes_with_every_ingredient() -> None:
    spec = _specs()[0]
    variants = [
        replace(spec, seed=spec.seed + 1),
        replace(spec, time_limit=spec.time_limit * 2),
        replace(spec, config=PlannerConfig(spec.config.planner, not spec.config.shortcut)),
        replace(spec, scenario_json=scenario_to_json(builtin_scenario("big_circle"))),
    ]
    assert spec.key not in {v.key for v in variants}
    assert spec_from_json(spec_to_json(spec)) == spec


def test_key_is_stable_across_processes() -> None:
    code = (
        "from motionlab.scenarios.benchmark.runs import build_runs, parse_config\n"
        "from motionlab.scenarios.disks.builtin import builtin_scenario\n"
        "print(build_runs([builtin_scenario('empty')], [parse_config('rrt')], 1, 0.5)[0].key)"
    )
    other = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert other == build_runs([builtin_scenario("empty")], [parse_config("rrt")], 1, 0.5)[0].key


@pytest.mark.parametrize(
    ("seeds", "time", "parameter"),
    [(0, 1.0, "seeds"), (-2, 1.0, "seeds"), (1, 0.0, "time_limit"), (1, -1.0, "time_limit"), (1, float("nan"), "time_limit")],
)
def test_sweep_validation_names_the_library_parameter(seeds: int, time: float, parameter: str) -> None:
    """The commands name their flags instead (``scenarios/flag_names.py``; tests/scenarios/cli/test_bench.py)."""
    with pytest.raises(ValueError, match=f"^{parameter}: "):
        build_runs([builtin_scenario("empty")], [parse_config("rrt")], seeds, time)


@pytest.mark.parametrize(
    ("runs", "time_limit", "count_field", "parameter"),
    [
        (10, 2 * WORK_LIMIT_S, "seeds", "time_limit"),  # one run's budget alone is over the limit
        (10**6, 1.0, "seeds", "seeds"),
        (10**6, 1.0, "max_disks", "max_disks"),
        (2, WORK_LIMIT_S, "seeds", "seeds"),  # at the limit, the budget is not the cause
    ],
)
def test_sweep_cost_names_the_library_parameter_that_sets_the_size(runs: int, time_limit: float, count_field: str, parameter: str) -> None:
    """It named the flags ``--time`` and ``--seeds`` from the library layer; the commands map the parameters to their flags."""
    cost = sweep_cost(runs, time_limit, "a sweep", count_field)
    assert cost.field == parameter
    assert cost.work_s == pytest.approx(runs * (time_limit + RUN_OVERHEAD_S), rel=1e-12)  # the closed form
    with pytest.raises(InputError, match=f"^{parameter}: {runs:,} runs \\(a sweep\\) of {time_limit:g} s is ~"):
        require_affordable([cost])


def _same(a: Scenario, b: Scenario) -> None:
    assert a.name == b.name and a.obstacle_names == b.obstacle_names
    np.testing.assert_array_equal(a.start, b.start)
    np.testing.assert_array_equal(a.goal, b.goal)
    np.testing.assert_array_equal(a.robot.radii, b.robot.radii)
    assert [type(s) for s in a.obstacles] == [type(s) for s in b.obstacles]
    for s, t in zip(a.obstacles, b.obstacles):
        if isinstance(s, Disk):
            assert (s.radius, s.pose.x, s.pose.y) == (t.radius, t.pose.x, t.pose.y)
        else:
            np.testing.assert_array_equal(s.vertices(), t.vertices())


@pytest.mark.parametrize("name", list(BUILDERS))
def test_builtin_scenarios_round_trip_exactly(name: str) -> None:
    scenario = builtin_scenario(name)
    text = scenario_to_json(scenario)
    _same(scenario_from_json(text), scenario)
    assert scenario_to_json(scenario_from_json(text)) == text


@settings(max_examples=25, deadline=None)
@given(
    st.floats(0.05, 0.9),
    st.floats(0.05, 0.9),
    st.floats(0.02, 0.08),
    st.floats(-3.0, 3.0),
)
def test_random_obstacles_round_trip_exactly(x: float, y: float, size: float, angle: float) -> None:
    obstacles = (
        Disk(size, Pose2(x, y)),
        OrientedBox(size, size / 2, Pose2(1 - x, y, angle)),
        Rectangle(x / 2, 0.9, x / 2 + size, 0.95),
        ConvexPolygon(np.array([[0.0, 0.0], [size, 0.0], [0.0, size]]), Pose2(x, 1 - y, angle)),
    )
    scenario = Scenario(
        "random", Rectangle(0.0, 0.0, 3.0, 3.0), DiskFleet(np.array([0.01])), obstacles, ("a", "b", "c", "d"), np.array([2.5, 2.5]), np.array([2.9, 2.9])
    )
    _same(scenario_from_json(scenario_to_json(scenario)), scenario)
