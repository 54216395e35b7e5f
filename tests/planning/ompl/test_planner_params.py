"""Planner parameters: names and values checked against OMPL's own ParamSet, recorded in the result."""

from __future__ import annotations

import pytest

from motionlab import PlanOptions, plan
from motionlab.geometry.errors import InputError
from motionlab.planning.ompl.planner_params import check_params, parse_assignment
from motionlab.scenarios.benchmark.runs import parse_config
from motionlab.scenarios.disks.builtin import builtin_scenario
from motionlab.scenarios.disks.families import family_scenario


def test_a_parameter_reaches_the_planner_and_is_recorded() -> None:
    result = plan(builtin_scenario("empty"), "rrtconnect", 5.0, params={"range": 0.3})
    assert result.solved
    assert float(result.params["range"]) == pytest.approx(0.3)
    assert set(result.params) == {"range", "intermediate_states"}


@pytest.mark.parametrize(("disks", "params", "neighbours"), [(4, {}, "10"), (5, {}, "40"), (6, {}, "40"), (7, {}, "40"), (6, {"max_nearest_neighbors": 25}, "25")])
def test_prm_tries_more_neighbours_from_five_disks_on_unless_told(disks: int, params: dict, neighbours: str) -> None:
    """Stages 11 and 13's rule, read back from OMPL's own ParamSet of the planner that ran (10 is OMPL's default)."""
    result = plan(family_scenario("crossing-open", 0, disks=disks), "prm", 0.2, params=params)
    assert result.params["max_nearest_neighbors"] == neighbours


def test_booleans_become_ompl_flags() -> None:
    result = plan(builtin_scenario("empty"), "rrt", 5.0, params={"intermediate_states": True, "goal_bias": 0.2})
    assert result.params["intermediate_states"] == "1" and float(result.params["goal_bias"]) == pytest.approx(0.2)


@pytest.mark.parametrize(
    ("planner", "params", "message"),
    [
        ("rrtconnect", {"rnage": 0.3}, "param rnage: rrtconnect has no parameter 'rnage'; valid: intermediate_states, range"),
        ("prmstar", {"range": 1.0}, "param range: prmstar has no parameter 'range'; valid: none"),
        ("rrt", {"goal_bias": 1.5}, r"param goal_bias: expected a number in \[0., 1.\], got 1.5"),
        ("rrt", {"range": "far"}, r"param range: expected a number in \[0., 10000.\], got 'far'"),
        ("rrt", {"range": float("nan")}, r"param range: expected a number in \[0., 10000.\], got nan"),
        ("rrt", {"intermediate_states": 2}, "param intermediate_states: expected one of 0, 1, got '2'"),
        ("prm", {"max_nearest_neighbors": [3]}, r"param max_nearest_neighbors: expected a whole number in \[8, 1000\], got \[3\]"),
    ],
)
def test_bad_names_and_values_are_refused_naming_the_parameter(planner: str, params: dict, message: str) -> None:
    with pytest.raises(InputError, match=message):
        check_params(planner, params)
    with pytest.raises(InputError, match=message):
        plan(builtin_scenario("empty"), planner, 1.0, params=params)


@pytest.mark.parametrize("params", [[("range", 0.3)], [1, 2], "range=0.3", [], 0])
@pytest.mark.parametrize("planner", ["rrtconnect", "RRTstar"])
def test_params_that_are_not_a_mapping_are_refused_not_read_as_pairs_or_as_none(planner: str, params: object) -> None:
    """A list of pairs was applied as if it were a dict, a string or a list of numbers raised dict()'s TypeError, and [] or 0 meant none."""
    with pytest.raises(InputError, match=r"^params: expected a mapping of parameter names to values such as \{'range': 0.3\}, got "):
        check_params(planner, params)  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"^params: expected a mapping"):
        plan(builtin_scenario("empty"), planner, 1.0, params=params)  # type: ignore[arg-type]


@pytest.mark.parametrize("text", ["range", "=0.3", "range=", ""])
def test_assignments_need_a_name_and_a_value(text: str) -> None:
    with pytest.raises(InputError, match="param: expected NAME=VALUE"):
        parse_assignment(text)


def test_bench_configs_carry_parameters_and_the_sampler_in_their_name() -> None:
    config = parse_config("rrtconnect[range=0.3,sampler=reuse,keep=0.75,local=0.2,scale=0.05,anchor=0.4]+shortcut")
    assert config.planner == "rrtconnect" and config.shortcut
    options = config.options()
    assert (options.sampler, options.reuse_keep, options.reuse_local, options.reuse_scale, options.reuse_anchor) == ("reuse", 0.75, 0.2, 0.05, 0.4)
    assert config.params == (("range", "0.3"),)
    assert config.name == "rrtconnect[range=0.3,sampler=reuse,keep=0.75,local=0.2,scale=0.05,anchor=0.4]+shortcut"
    assert parse_config("rrt").options().reuse_anchor is None  # the planner's own setting (PlannerSpec.reuse)
    with pytest.raises(InputError, match=r"reuse_anchor: expected a number in \[0, 1\]"):
        parse_config("rrt[anchor=-0.1]")
    with pytest.raises(InputError, match="sampler: expected one of uniform, free, reuse"):
        parse_config("rrt[sampler=gaussian]")
    with pytest.raises(InputError, match=r"reuse_keep: expected a number in \[0, 1\)"):
        parse_config("rrt[sampler=reuse,keep=1.5]")
    with pytest.raises(InputError, match="param rang: rrt has no parameter"):
        parse_config("rrt[rang=1]")
    assert parse_config("prm[parked=1]").options().reuse_parked == 1.0
    with pytest.raises(InputError, match=r"reuse_parked: expected a number in \[0, 1\]"):
        parse_config("prm[parked=2]")
    assert parse_config("rrtconnect[stations=0.5]").options().reuse_stations == 0.5
    with pytest.raises(InputError, match=r"reuse_stations: expected a number in \[0, 1\]"):
        parse_config("rrtconnect[stations=2]")


def test_bench_configs_set_the_unchecked_lead_as_a_whole_number() -> None:
    assert parse_config("rrtconnect[lead=0]").options().unchecked_lead == 0
    assert parse_config("rrtconnect").options().unchecked_lead is None  # the planner's own (PlannerSpec.unchecked_lead)
    for text in ("1.5", "many"):
        with pytest.raises(InputError, match=f"lead: expected a whole number, got '{text}'"):
            parse_config(f"rrtconnect[lead={text}]")
    with pytest.raises(InputError, match=r"unchecked_lead: expected a whole number of draws in \[0, 1,000,000\], got -1"):
        parse_config("rrtconnect[lead=-1]")


@pytest.mark.parametrize("lead", [-1, True, 2.0, "8", 1_000_001])
def test_plan_options_refuse_a_lead_that_is_not_a_bounded_count(lead: object) -> None:
    with pytest.raises(InputError, match=r"unchecked_lead: expected a whole number of draws in \[0, 1,000,000\]"):
        PlanOptions(unchecked_lead=lead)  # type: ignore[arg-type]
