"""Inputs refused before OMPL would misread them: budgets past OMPL's clock, parameters of the wrong kind,
names that shadow OMPL classes; and planners reported as they behave. Oracles: OMPL's own termination
condition and parameter read-back, and the checks a planner spends."""

from __future__ import annotations

import re
from collections.abc import Iterator

import numpy as np
import pytest

from motionlab import PlanOptions, plan
from motionlab.geometry.errors import InputError
from motionlab.planning.ompl import ob, og
from motionlab.planning.ompl.options import MAX_TIME_LIMIT_S, validate_budget
from motionlab.planning.ompl.planner_params import apply_params, effective_params, param_names
from motionlab.planning.ompl.planners import PLANNERS, planner_spec, probe_space_information, register_planner, unregister_planner
from motionlab.planning.ompl.quiet import ompl_silenced
from tests.planning.ompl.test_registry import PlainBox

START, GOAL = np.array([0.1, 0.1]), np.array([0.9, 0.9])


def test_the_largest_budget_is_one_that_ompls_clock_can_hold() -> None:
    # OMPL's own end-of-budget check: a budget past the int64 nanosecond clock has "ended" before it starts
    assert not ob.timedPlannerTerminationCondition(MAX_TIME_LIMIT_S)()
    assert ob.timedPlannerTerminationCondition(1e10)()
    validate_budget(MAX_TIME_LIMIT_S, None)
    # a check budget alone ends this plan, as a user who wants "no clock" writes it
    result = plan(PlainBox(), "rrtconnect", MAX_TIME_LIMIT_S, options=PlanOptions(iterations=5000), start=START, goal=GOAL)
    assert result.solved and result.state_checks + result.edge_checks > 0


@pytest.mark.parametrize("time_limit", [MAX_TIME_LIMIT_S * 1.01, 1e10, 3e10, 1e12, 1e17, 1e300])
def test_a_budget_past_the_limit_is_refused_naming_it(time_limit: float) -> None:
    message = f"time_limit: expected a positive number of seconds, at most 1,000,000, got {time_limit!r}"
    with pytest.raises(InputError, match=f"^{re.escape(message)}$"):
        plan(PlainBox(), "rrtconnect", time_limit, start=START, goal=GOAL)


@pytest.mark.parametrize(
    ("planner", "params", "message"),
    [
        ("rrtconnect", {"range": True}, r"param range: expected a number in \[0., 10000.\], got True"),
        ("BITstar", {"samples_per_batch": 2.5}, r"param samples_per_batch: expected a whole number in \[1, 1000000\], got 2.5"),
        ("BITstar", {"samples_per_batch": "2.5"}, r"param samples_per_batch: expected a whole number in \[1, 1000000\], got '2.5'"),
        ("BITstar", {"samples_per_batch": False}, r"param samples_per_batch: expected a whole number in \[1, 1000000\], got False"),
        ("rrt", {"range": "1_0"}, r"param range: expected a number in \[0., 10000.\], got '1_0'"),
        ("KPIECE1", {"min_valid_path_fraction": True}, "param min_valid_path_fraction: expected a number or text"),
    ],
)
def test_booleans_for_numbers_and_fractions_for_counts_are_refused(planner: str, params: dict, message: str) -> None:
    with pytest.raises(InputError, match=f"^{message}"):
        planner_spec(planner).create(probe_space_information(), params)


def test_a_count_is_handed_to_ompl_as_the_number_given() -> None:
    # OMPL reads integers with std::stoi: "1e3" would be 1, "100.0" 100 only by luck
    planner = planner_spec("BITstar").create(probe_space_information(), {"samples_per_batch": "1e3"})
    assert effective_params(planner)["samples_per_batch"] == "1000"
    planner = planner_spec("FMT").create(probe_space_information(), {"num_samples": 200.0})
    assert effective_params(planner)["num_samples"] == "200"


def _numeric_params() -> list[tuple[str, str, str]]:
    """(class, parameter, range suggestion) of every numeric-range parameter of every OMPL geometric planner class."""
    found = []
    for name in sorted(dir(og)):
        cls = getattr(og, name)
        if not (isinstance(cls, type) and issubclass(cls, ob.Planner)):
            continue
        try:
            with ompl_silenced():
                planner = cls(probe_space_information())
        except RuntimeError:  # STRRTstar: a space-time space only
            continue
        for param in param_names(planner):
            suggestion = planner.params().getParam(param).getRangeSuggestion()
            if suggestion and "," not in suggestion:
                found.append((name, param, suggestion))
    return found


def test_the_kind_read_from_a_range_suggestion_is_the_kind_ompl_stores() -> None:
    # The oracle is OMPL's C++ type: an integer parameter keeps only the whole part of 2.5, a real one keeps a fraction.
    params = _numeric_params()
    assert len(params) > 50
    for name, param, suggestion in params:
        si = probe_space_information()
        with ompl_silenced():
            planner = getattr(og, name)(si)
        if "." not in suggestion:
            with pytest.raises(InputError, match=f"param {param}: expected a whole number"):
                apply_params(planner, {param: 2.5}, name)
            with ompl_silenced():
                planner.params().setParam(param, "2.5")
            assert "." not in planner.params().getParam(param).getValue(), (name, param)
        else:
            low, high = float(suggestion.split(":")[0]), float(suggestion.split(":")[-1])
            value = low + 0.37 * (high - low)
            apply_params(planner, {param: value}, name)
            assert float(planner.params().getParam(param).getValue()) == pytest.approx(value, rel=1e-4), (name, param)


@pytest.fixture
def registry_left_as_found() -> Iterator[None]:
    """Unregister whatever a test registered, even when the test fails."""
    before = set(PLANNERS)
    yield
    for name in set(PLANNERS) - before:
        unregister_planner(name)


@pytest.mark.parametrize("name", ["RRTstar", "KPIECE1", "LazyPRM", "STRRTstar"])
@pytest.mark.usefixtures("registry_left_as_found")
def test_a_users_planner_may_not_take_an_ompl_class_name(name: str) -> None:
    with pytest.raises(InputError, match=f"^name: '{name}' is an OMPL geometric planner class, which that name already resolves to"):
        register_planner(name, lambda si: og.RRT(si))
    assert planner_spec(name).ompl_name == name and planner_spec(name).factory is None


@pytest.mark.usefixtures("registry_left_as_found")
def test_a_name_that_is_no_ompl_class_can_be_registered() -> None:
    register_planner("RRTstarish", lambda si: og.RRTstar(si))
    assert planner_spec("RRTstarish").factory is not None


def test_a_class_whose_constructor_refuses_the_space_says_so_in_one_line(capfd: pytest.CaptureFixture[str]) -> None:
    assert planner_spec("STRRTstar").ompl_name == "STRRTstar"  # it is an OMPL class: it resolves
    with pytest.raises(InputError, match="^planner: STRRTstar cannot plan in this C-space; OMPL says: Non-SpaceTimeStateSpace$"):
        plan(PlainBox(), "STRRTstar", 1.0, start=START, goal=GOAL)
    assert "SpaceTime" not in capfd.readouterr().err  # OMPL's own log line is silenced


def test_the_built_ins_classes_optimize_as_the_built_ins_do() -> None:
    for spec in PLANNERS.values():
        if spec.ompl_name:
            assert planner_spec(spec.ompl_name).optimizing == spec.optimizing, spec.ompl_name


CHECK_CAP = 20_000
"""Far beyond a first solution in ``PlainBox``: a planner that kept optimizing would spend it."""


@pytest.mark.parametrize("name", ["LazyPRM", "PRM"])
def test_classes_with_an_infinite_cost_threshold_stop_at_their_first_solution_and_say_they_do(name: str) -> None:
    # not asked to stop at the first solution: the planner stops by itself, so it must not claim to optimize
    result = plan(PlainBox(), name, 60.0, options=PlanOptions(iterations=CHECK_CAP), start=START, goal=GOAL)
    assert result.solved and result.verified
    assert result.state_checks + result.edge_checks < CHECK_CAP // 4
    assert not result.optimizing and not planner_spec(name).optimizing


@pytest.mark.parametrize(
    ("keywords", "message"),
    [
        ({"optimizing": "no"}, r"^optimizing: expected True or False, got 'no'$"),  # bool("no") is True
        ({"optimizing": 1}, r"^optimizing: expected True or False, got 1$"),
        ({"citation": None}, r"^citation: expected a string, got NoneType$"),
        ({"citation": 5}, r"^citation: expected a string, got int$"),
    ],
)
@pytest.mark.usefixtures("registry_left_as_found")
def test_a_registered_planners_flags_must_be_of_their_kind(keywords: dict, message: str) -> None:
    with pytest.raises(InputError, match=message):
        register_planner("mine", lambda si: og.RRT(si), **keywords)
    assert "mine" not in PLANNERS


@pytest.mark.usefixtures("registry_left_as_found")
def test_a_registered_planner_keeps_its_flags() -> None:
    spec = register_planner("mine", lambda si: og.RRTstar(si), optimizing=np.True_, citation="Karaman & Frazzoli 2011")
    assert spec.optimizing is True and spec.citation == "Karaman & Frazzoli 2011"
