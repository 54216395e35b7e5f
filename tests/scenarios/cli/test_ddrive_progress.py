"""``motionlab ddrive``'s lattice draws a progress bar on a terminal, and ``-q`` removes it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tests.scenarios.cli.test_conventions import _stderr_on_a_terminal

GRID = ["ddrive", "--res", "0.1", "--json"]
ROOM_VERTICES = 51 * 31 * 8
"""The built-in room [0, 5] x [0, 3] from (0, 0) at 0.1 with 8 headings; the bar counts each vertex in 4 passes."""


def test_the_lattice_search_draws_a_bar(tmp_path: Path) -> None:
    drawn = _stderr_on_a_terminal(tmp_path, *GRID)
    total = 4 * ROOM_VERTICES
    assert re.search(rf"plan \(grid\): 100%\|.*\| {total}/{total} ", drawn), drawn


@pytest.mark.parametrize("where", ["before", "after"])
def test_quiet_draws_nothing(tmp_path: Path, where: str) -> None:
    drawn = _stderr_on_a_terminal(tmp_path, *(["-q", *GRID] if where == "before" else [*GRID, "-q"]))
    assert drawn == ""
