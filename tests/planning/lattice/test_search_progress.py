"""``lattice_search``'s progress callback: monotone, bounded by four passes over the lattice, ending at its total."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionlab.geometry.shapes import Disk, Pose2, Rectangle
from motionlab.planning.lattice.search import LatticeOptions, lattice_search
from motionlab.planning.problem import Scenario
from motionlab.robots.diff_drive import DiffDrive
from motionlab.scenarios.ddrive.room import load_ddrive_scenario

FOOTPRINT = np.array([[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]])


def _pebble_on_the_spin() -> Scenario:
    """A disk between two of the ten samples of a 45-degree spin: the sampled lattice searches twice (a repair round)."""
    rho, phi = float(np.hypot(*FOOTPRINT[3])), float(np.arctan2(FOOTPRINT[3, 1], FOOTPRINT[3, 0]))
    angle = phi + math.radians(2.5)
    pebble = Disk(0.002, Pose2(1.0 + rho * math.cos(angle), 1.0 + rho * math.sin(angle)))
    robot = DiffDrive(0.4, 0.2, FOOTPRINT)
    return Scenario("pebble", Rectangle(0, 0, 2, 2), robot, (pebble,), ("pebble",), np.array([1.0, 1.0, 0.0]), np.array([1.05, 1.0, math.pi / 4]))


def _lattice_vertices(scenario: Scenario, options: LatticeOptions) -> int:
    """Brute force: the positions start + (i, j) * resolution inside the workspace, times the headings."""
    ws, res, offsets = scenario.workspace, options.resolution, np.arange(-2000, 2001)
    xs, ys = scenario.start[0] + offsets * res, scenario.start[1] + offsets * res
    inside_x = np.count_nonzero((xs >= ws.xmin - 1e-9) & (xs <= ws.xmax + 1e-9))
    inside_y = np.count_nonzero((ys >= ws.ymin - 1e-9) & (ys <= ws.ymax + 1e-9))
    return int(inside_x * inside_y * options.headings)


CASES = {
    "room astar": (load_ddrive_scenario(), LatticeOptions(resolution=0.1)),
    "room dijkstra 4 headings": (load_ddrive_scenario(), LatticeOptions(resolution=0.1, headings=4, algorithm="dijkstra")),
    "room unreachable": (load_ddrive_scenario(), LatticeOptions(resolution=10.0)),
    "repair rounds": (_pebble_on_the_spin(), LatticeOptions(resolution=0.1)),
}


@pytest.mark.parametrize("case", CASES)
def test_progress_is_monotone_bounded_and_ends_at_four_passes(case: str) -> None:
    scenario, options = CASES[case]
    calls: list[tuple[int, int]] = []
    result = lattice_search(scenario, options, progress=lambda done, total: calls.append((done, total)))
    vertices = _lattice_vertices(scenario, options)
    assert result.vertex_checks == vertices
    total = 4 * vertices
    assert calls[0] == (0, total) and calls[-1] == (total, total)  # a bar from the start of the checks, full at the end
    assert {t for _, t in calls} == {total}
    done = [d for d, _ in calls]
    assert all(a < b for a, b in zip(done, done[1:]))  # and so within [0, total]
    checks_reported = [d for d in done if 0 < d <= 3 * vertices]
    assert len(checks_reported) == 1 + 2 * options.headings  # the vertices, then each heading's drives, then its turns
    if case == "repair rounds":
        assert result.repaired_edges >= 1


def test_progress_reports_the_search_itself() -> None:
    """Dijkstra closes every reachable vertex of the room: the fourth pass is reported as it goes, not only at the end."""
    scenario, options = CASES["room dijkstra 4 headings"]
    calls: list[int] = []
    result = lattice_search(scenario, options, progress=lambda done, total: calls.append(done))
    inside_search = [d for d in calls if 3 * result.vertex_checks < d < 4 * result.vertex_checks]
    assert len(inside_search) >= 10 and result.status == "solved"


def test_no_callback_gives_the_same_result() -> None:
    scenario, options = CASES["room astar"]
    silent, reported = lattice_search(scenario, options), lattice_search(scenario, options, progress=lambda done, total: None)
    np.testing.assert_array_equal(silent.path, reported.path)
    assert (silent.vertex_checks, silent.edge_checks, silent.expansions) == (reported.vertex_checks, reported.edge_checks, reported.expansions)
