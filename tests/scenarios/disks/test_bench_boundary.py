"""bench_boundary: its arguments are checked before any timing starts, and a small run prints every row with a finite ratio."""

from __future__ import annotations

import math
import re

import pytest

from motionlab.scenarios.disks import bench_boundary


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--scenario", "nowhere"], "--scenario: unknown built-in scenario 'nowhere'; expected one of: empty,"),
        (["--calls", "0"], "--calls: expected 1 to 1,000,000 calls per timing, got 0"),
        (["--calls", "10000000"], "--calls: expected 1 to 1,000,000 calls per timing, got 10,000,000"),
        (["--sizes", "999", "1000"], "--sizes: expected tree sizes from 1,000 to 100,000 states, got 999"),
        (["--sizes", "200000"], "got 200,000"),
    ],
)
def test_bad_arguments_exit_2_before_any_timing(argv: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        bench_boundary.main(argv)
    assert stop.value.code == 2
    out, err = capsys.readouterr()
    assert message in err and out == "" and "timing conversions" not in err  # refused before the first stage


def test_a_small_run_prints_every_measurement_with_a_finite_ratio(capsys: pytest.CaptureFixture[str]) -> None:
    assert bench_boundary.main(["--calls", "200", "--sizes", "1000"]) == 0
    out, err = capsys.readouterr()
    rows = re.findall(r"^\| (.+?) \| ([\d.]+) \| ([\d.]+) \| ([\d.]+)x \|$", out, flags=re.MULTILINE)
    assert [name for name, *_ in rows] == [
        "state -> array", "isValid callback (from C++)", "checkMotion (called through si)", "RRT-Connect iteration, trees of 1,000 states",
    ]
    for _, slow, fast, ratio in rows:
        assert float(slow) > 0 and float(fast) > 0
        assert float(ratio) == pytest.approx(float(slow) / float(fast), rel=0.05, abs=0.05)  # the ratio is of the printed figures
    assert math.isfinite(float(re.search(r"costs ([\d.]+)x that", out).group(1)))
    assert err.splitlines()[0] == "timing conversions and callbacks"
