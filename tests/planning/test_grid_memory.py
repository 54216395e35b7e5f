"""The shared grid memory guard refuses oversized grids up front, in every grid builder and through the CLI."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from motionlab.geometry.minkowski import DiskMinkowskiSum
from motionlab.geometry.errors import InputError
from motionlab.planning import grid_memory
from motionlab.planning.cobstacles.rotating_disk import rotating_disk_cobstacle
from motionlab.planning.grid_memory import require_grid_fits
from motionlab.planning.lattice.search import LatticeOptions, lattice_search
from motionlab.planning.cobstacles.pr_arm import pr_cobstacle
from motionlab.planning.cobstacles.sampled import sampled_cobstacle
from motionlab.robots.pr_arm import PRArm
from motionlab.scenarios.cli import main
from motionlab.scenarios.ddrive.room import ROOM_FILE, load_ddrive_scenario

SQUARE = np.array([[2.0, 2.0], [4.0, 2.0], [4.0, 4.0], [2.0, 4.0]])
TRIANGLE = np.array([[-0.5, -0.3], [0.5, -0.3], [0.0, 0.5]])


@pytest.fixture
def one_mebibyte(monkeypatch: pytest.MonkeyPatch) -> None:
    class TinyMachine:
        available = 2**20  # bytes

    monkeypatch.setattr(grid_memory.psutil, "virtual_memory", lambda: TinyMachine())


def test_helper_message_names_field_cells_and_sizes(one_mebibyte: None) -> None:
    require_grid_fits(1024, 1024, "counts")  # exactly 1 MiB fits
    with pytest.raises(InputError, match=r"^counts: a grid of 1,025 cells needs ~0\.0 GiB, more than the 0\.0 GiB available$"):
        require_grid_fits(1025, 1024, "counts")


BUILDERS: dict[str, Callable[[], object]] = {
    "rotating-disk": lambda: rotating_disk_cobstacle(DiskMinkowskiSum(SQUARE, 0.5), (0, 6), (0, 6), (120, 120, 36)),
    "sampled": lambda: sampled_cobstacle(TRIANGLE, [SQUARE], (0, 6), (0, 6), (60, 60, 36)),
    "pr": lambda: pr_cobstacle(PRArm(), [SQUARE], 251, 360),  # 90 k cells, ~45 MB of edge tests
}


@pytest.mark.parametrize("kind", sorted(BUILDERS))
def test_cobstacle_grids_refuse_before_allocating(one_mebibyte: None, kind: str) -> None:
    with pytest.raises(InputError, match=r"^counts: a grid of [\d,]+ cells needs"):
        BUILDERS[kind]()


@pytest.mark.parametrize("kind", sorted(BUILDERS))
def test_cobstacle_grids_within_memory_still_run(kind: str) -> None:
    assert BUILDERS[kind]().occupied.any()  # type: ignore[attr-defined]


def test_lattice_refuses_a_fine_resolution(one_mebibyte: None) -> None:
    scenario = load_ddrive_scenario(ROOM_FILE)
    with pytest.raises(InputError, match=r"^resolution: a grid of [\d,]+ cells needs"):
        lattice_search(scenario, LatticeOptions(resolution=0.05))


@pytest.mark.parametrize(
    "argv",
    [
        ["cobstacle", "rotating-disk", "--counts", "100000", "100000", "1000"],
        ["cobstacle", "sampled", "--counts", "100000", "100000", "1000"],
        ["cobstacle", "pr", "--counts", "10000000", "36000"],
        ["ddrive", "--res", "0.0001"],
    ],
)
def test_cli_refuses_huge_grids_with_one_line(capsys: pytest.CaptureFixture[str], tmp_path, argv: list[str]) -> None:
    assert main([*argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "cells needs" in err and "GiB available" in err
