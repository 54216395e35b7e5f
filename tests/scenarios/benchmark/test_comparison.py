"""The report's Comparison section: every sentence agrees with the table it was derived from.

Tables are built by hand (and at random) with known winners, ties and overlapping
intervals; the winners and overlaps are recomputed here from the table, then
looked for in the sentences.
"""

from __future__ import annotations

import math
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.scenarios.benchmark.comparison import compare, comparison_section
from motionlab.scenarios.benchmark.stats import ConfigSummary, Quartiles, wilson_interval

NONE = Quartiles(math.nan, math.nan, math.nan, 0)


def _q(q1: float, median: float, q3: float, count: int) -> Quartiles:
    return Quartiles(q1, median, q3, count)


def _summary(config, successes, runs, time=None, length=None, turning=None, clearance=None, scenario="s") -> ConfigSummary:
    def q(values):
        return NONE if values is None or successes == 0 else _q(*values, successes)

    return ConfigSummary(
        scenario, config, runs, successes, wilson_interval(successes, runs),
        q(time), q(length), q(clearance), q(turning), 100.0,
    )


TABLE = [
    _summary("prm", 20, 20, (0.10, 0.11, 0.12), (7.0, 7.5, 8.0), (30.0, 31.0, 32.0), (0.001, 0.002, 0.003)),
    _summary("rrt", 5, 20, (0.50, 0.60, 0.70), (8.0, 9.0, 10.0), (40.0, 44.0, 48.0), (0.0005, 0.0007, 0.0009)),
    _summary("prmstar+shortcut", 20, 20, (0.11, 0.13, 0.20), (5.0, 5.6, 6.0), (9.0, 9.6, 10.0), (0.0002, 0.0004, 0.0006)),
    _summary("lazyprmstar", 0, 20),
]


def test_hand_table_sentences():
    found = {f.criterion: f for f in compare(TABLE)["s"]}
    assert found["success"].sentence == (
        "**Success**: `prm` and `prmstar+shortcut` succeed most often, 100% (20/20 runs each, 95% interval 84-100%). "
        "Next is `rrt` with 25% (5/20, 95% interval 11-47%); the intervals do not overlap."
    )
    assert found["time"].sentence == (
        "**Time**: `prm` is fastest: median time to the first solution 0.110 s [IQR 0.100-0.120] over 20 successful runs. "
        "Next is `prmstar+shortcut` with 0.130 s [IQR 0.110-0.200] over 20 successful runs; "
        "the interquartile ranges overlap, so this ranking is not certain."
    )
    assert found["length"].winners == ("prmstar+shortcut",) and not found["length"].overlaps
    assert found["smoothness"].winners == ("prmstar+shortcut",) and found["smoothness"].runner_up == "prm"
    assert found["proximity"].winners == ("prmstar+shortcut",)
    assert "stays closest to obstacles: median clearance 0.0004" in found["proximity"].sentence
    assert found["proximity"].overlaps  # rrt's Q1 0.0005 <= the winner's Q3 0.0006


def test_ties_name_every_winner():
    table = [
        _summary("a", 10, 10, (1.0, 2.0, 3.0), (5.0, 6.0, 7.0), (1.0, 1.0, 1.0), (0.1, 0.1, 0.1)),
        _summary("b", 10, 10, (1.0, 2.0, 3.0), (5.0, 6.0, 7.0), (1.0, 1.0, 1.0), (0.1, 0.1, 0.1)),
    ]
    for finding in compare(table)["s"]:
        assert finding.winners == ("a", "b") and finding.runner_up is None
        assert "`a` and `b`" in finding.sentence and "No other configuration to compare with." in finding.sentence


def test_a_scenario_nobody_solved_says_so():
    table = [_summary("prm", 0, 10, scenario="barrier"), _summary("rrt", 0, 10, scenario="barrier")]
    assert compare(table) == {"barrier": []}
    assert "- No configuration found a path in any of the 20 runs; there is nothing to compare." in comparison_section(table)


def test_section_lists_each_scenario_with_its_findings():
    table = [*TABLE, *(_summary(s.config, s.successes, s.runs, scenario="other") for s in TABLE[:2])]
    text = comparison_section(table)
    assert text.startswith("## Comparison\n")
    assert text.index("### s") < text.index("### other")
    assert text.count("- **Success**") == 2 and text.count("- **Time**") == 1  # "other" has no metric values


quartile = st.tuples(st.sampled_from([0.1, 0.2, 0.3, 0.5]), st.sampled_from([0.0, 0.1, 0.4])).map(
    lambda t: (t[0], t[0] + t[1], t[0] + 2 * t[1])
)
row = st.tuples(st.integers(0, 10), quartile, quartile, quartile, quartile)


@settings(max_examples=150, deadline=None)
@given(st.lists(row, min_size=1, max_size=5))
def test_random_tables_every_sentence_agrees_with_its_table(rows):
    table = [_summary(f"p{i}", k, 10, *quartiles) for i, (k, *quartiles) in enumerate(rows)]
    findings = compare(table)["s"]
    if not any(s.successes for s in table):
        assert findings == []
        return
    keys = {
        "success": lambda s: -s.success_rate,
        "time": lambda s: s.time.median,
        "length": lambda s: s.length.median,
        "smoothness": lambda s: s.smoothness.median,
        "proximity": lambda s: s.clearance.median,
    }
    assert [f.criterion for f in findings] == list(keys)
    for finding in findings:
        key = keys[finding.criterion]
        rows_in = table if finding.criterion == "success" else [s for s in table if s.successes]
        best = min(key(s) for s in rows_in)
        winners = [s for s in rows_in if math.isclose(key(s), best, rel_tol=1e-9)]  # the documented tie rule
        rest = [s for s in rows_in if s not in winners]
        assert finding.winners == tuple(s.config for s in winners)
        named = re.findall(r"`(p\d+)`", finding.sentence.split("Next is")[0])
        assert named == [s.config for s in winners]
        if not rest:
            assert finding.runner_up is None and not finding.overlaps
            continue
        runner = min(rest, key=key)
        assert finding.runner_up == runner.config and f"Next is `{runner.config}`" in finding.sentence
        if finding.criterion == "success":
            overlaps = runner.success_interval[1] >= winners[0].success_interval[0]
            assert f"{100 * winners[0].success_rate:.0f}% ({winners[0].successes}/10" in finding.sentence
        else:
            quart = {"time": "time", "length": "length", "smoothness": "smoothness", "proximity": "clearance"}[finding.criterion]
            overlaps = any(getattr(runner, quart).q1 <= getattr(w, quart).q3 for w in winners)
            digits = {"time": 3, "length": 2, "smoothness": 1, "proximity": 4}[finding.criterion]
            assert f"{best:.{digits}f}" in finding.sentence.split("Next is")[0]
        assert finding.overlaps == overlaps
        assert ("so this ranking is not certain" in finding.sentence) == overlaps


@pytest.mark.parametrize("criterion", ["time", "length"])
def test_lower_is_better_even_with_fewer_successes(criterion):
    fast = {"time": (0.1, 0.1, 0.1), "length": (1.0, 1.0, 1.0)}[criterion]
    slow = {"time": (0.9, 1.0, 1.1), "length": (9.0, 9.5, 9.9)}[criterion]
    kwargs_fast = {criterion: fast, **{k: (1, 1, 1) for k in ("time", "length", "turning", "clearance") if k != criterion}}
    kwargs_slow = {criterion: slow, **{k: (1, 1, 1) for k in ("time", "length", "turning", "clearance") if k != criterion}}
    table = [_summary("many", 10, 10, **kwargs_slow), _summary("few", 2, 10, **kwargs_fast)]
    found = {f.criterion: f for f in compare(table)["s"]}
    assert found["success"].winners == ("many",)
    assert found[criterion].winners == ("few",) and "over 2 successful runs" in found[criterion].sentence
