"""``motionlab cobstacle``'s polygon options (``--robot``, ``--obstacle``, ``--polygon``) refuse a polygon below the
absolute size floor ``MIN_SIZE`` (the command has no world to measure against), naming the flag, before any work."""

from __future__ import annotations

import math

import pytest

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import MIN_SIZE
from motionlab.scenarios.cli import main
from motionlab.scenarios.cobstacle.examples import parse_polygon


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["polygon", "--robot", "0,0 1e-12,0 0,1e-12"], f"--robot: expected a bounding-box diagonal of at least 1e-09, got {math.sqrt(2) * 1e-12:.3g}"),
        (["polygon", "--obstacle", "3,3 3,3 3,3"], "--obstacle: expected a polygon, got all its vertices at one point"),
        (["sampled", "--obstacle", "2,2 5,2 5,4", "--obstacle", "7,6 7.0000000001,6 7,6.0000000001"],
         f"--obstacle: expected a bounding-box diagonal of at least 1e-09, got {math.sqrt(2) * 1e-10:.3g}"),
    ],
)
def test_a_polygon_below_the_floor_is_refused_naming_the_flag(tmp_path, capsys, argv: list[str], message: str) -> None:
    assert main(["cobstacle", *argv, "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err.strip() == f"motionlab cobstacle: error: {message}"
    assert not (tmp_path / "out").exists()


def test_the_floor_is_min_size() -> None:
    side = MIN_SIZE  # diagonal sqrt(2) * MIN_SIZE: above the floor
    assert parse_polygon(f"0,0 {side},0 0,{side}", "--robot").shape == (3, 2)
    with pytest.raises(InputError, match=r"^--robot: expected a bounding-box diagonal of at least 1e-09, got 7.07e-10$"):
        parse_polygon(f"0,0 {side / 2},0 0,{side / 2}", "--robot")
