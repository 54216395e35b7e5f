"""``python -m motionlab.scenarios.disks.bench``: its table when a mode solves nothing, and its output off a terminal."""

from __future__ import annotations

import pytest

from motionlab.scenarios.disks import bench


def test_a_mode_that_solves_nothing_prints_dashes_not_nan_and_no_carriage_returns(capsys: pytest.CaptureFixture[str]) -> None:
    # 0.1 ms is far too little for rrt on either scenario (tens of milliseconds at best), so both modes solve none
    assert bench.main(["--seeds", "1", "--time", "0.0001", "--planners", "rrt", "--jobs", "1"]) == 0
    out, err = capsys.readouterr()
    rows = [line for line in out.splitlines() if line.split()[:2] in (["narrow_passage", "rrt"], ["big_circle", "rrt"])]
    assert len(rows) == 2
    for row in rows:
        assert row.split()[2:] == ["0/1", "-", "0/1", "-", "-"]
    assert "nan" not in out and "\r" not in err  # the progress counter ran its lines together off a terminal
