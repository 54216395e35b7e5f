"""The disk fleet's compiled ``sample_free``: every sample free by shapely, uniform like plain rejection, bounded.

Oracles: shapely's planar geometry decides each sample's validity (walls,
obstacles, other disks), and plain rejection sampling (uniform draws of whole
configurations kept when shapely finds them free) gives the distribution the
samples must follow.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from scipy.stats import ks_2samp

from motionlab.geometry.errors import InputError, SamplingError
from motionlab.geometry.shapes import Disk, Rectangle
from motionlab.planning.cspace.disk_fleet import DiskFleetChecker
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import MAX_DISKS, DiskFleet
from motionlab.scenarios.disks.families import family_scenario
from motionlab.scenarios.problems.robot_kinds import cspace_for


def _obstacle_geometry(scenario: Scenario) -> list[shapely.Geometry]:
    return [
        shapely.Point(*shape.center).buffer(shape.radius, 256) if isinstance(shape, Disk) else shapely.Polygon(shape.vertices())
        for shape in scenario.obstacles
    ]


def _free_by_shapely(scenario: Scenario, q: np.ndarray, obstacles: list[shapely.Geometry]) -> bool:
    ws, radii = scenario.workspace, scenario.robot.radii
    centres = q.reshape(-1, 2)
    for k, (x, y) in enumerate(centres):
        r = radii[k]
        if not (ws.xmin + r <= x <= ws.xmax - r and ws.ymin + r <= y <= ws.ymax - r):
            return False
        if any(shapely.Point(x, y).distance(o) < r - 1e-9 for o in obstacles):  # buffered circles are inscribed: tolerance
            return False
    for i in range(len(centres)):
        for j in range(i + 1, len(centres)):
            if np.hypot(*(centres[i] - centres[j])) < radii[i] + radii[j]:
                return False
    return True


@pytest.mark.parametrize("family", ["crossing-corridor", "crossing-circle", "crossing-open"])
def test_every_sample_is_free_by_shapely(family: str) -> None:
    scenario = family_scenario(family, 3)
    samples = cspace_for(scenario).sample_free(np.random.default_rng(0), 300)
    obstacles = _obstacle_geometry(scenario)
    assert samples.shape == (300, 8)
    assert all(_free_by_shapely(scenario, q, obstacles) for q in samples)
    assert len(np.unique(samples, axis=0)) == len(samples)


def test_samples_follow_plain_rejection_sampling() -> None:
    scenario = family_scenario("crossing-corridor", 5)
    cspace = cspace_for(scenario)
    samples = cspace.sample_free(np.random.default_rng(1), 2000)
    obstacles = _obstacle_geometry(scenario)
    rng = np.random.default_rng(2)
    plain: list[np.ndarray] = []
    while len(plain) < 2000:
        q = rng.uniform(cspace.low, cspace.high)
        if _free_by_shapely(scenario, q, obstacles):
            plain.append(q)
    reference = np.array(plain)
    for column in range(samples.shape[1]):  # each coordinate's marginal, against the oracle's
        assert ks_2samp(samples[:, column], reference[:, column]).pvalue > 1e-3, column
    gap = np.hypot(*(samples[:, 0:2] - samples[:, 2:4]).T)  # a joint statistic: how far apart disks 0 and 1 are
    assert ks_2samp(gap, np.hypot(*(reference[:, 0:2] - reference[:, 2:4]).T)).pvalue > 1e-3


def test_the_same_generator_state_draws_the_same_samples() -> None:
    cspace = cspace_for(family_scenario("crossing-circle", 2))
    first = cspace.sample_free(np.random.default_rng(7), 50)
    np.testing.assert_array_equal(first, cspace.sample_free(np.random.default_rng(7), 50))
    assert not np.array_equal(first, cspace.sample_free(np.random.default_rng(8), 50))


def test_a_fleet_that_cannot_fit_stops_with_what_it_found() -> None:
    corridor = family_scenario("crossing-corridor", 1)
    crowded = DiskFleetChecker(corridor.workspace, DiskFleet(np.full(4, 0.3)), corridor.obstacles, corridor.obstacle_names)
    with pytest.raises(SamplingError, match=r"sample_free: found \d+ of 10 free configurations in \d+ draws") as error:
        crowded.sample_free(np.random.default_rng(0), 10)
    assert len(error.value.found) < 10


@pytest.mark.parametrize("count", [-1, 2.5, True, "3"])
def test_a_bad_count_is_refused_by_name(count: object) -> None:
    with pytest.raises(InputError, match="count: expected a non-negative integer"):
        cspace_for(family_scenario("crossing-open", 0)).sample_free(np.random.default_rng(0), count)  # type: ignore[arg-type]


def test_explain_invalid_names_the_first_overlapping_pair_like_shapely() -> None:
    scenario = family_scenario("crossing-open", 1000, 12)
    checker = DiskFleetChecker(scenario.workspace, scenario.robot, scenario.obstacles, scenario.obstacle_names)
    rng = np.random.default_rng(3)
    radii = scenario.robot.radii
    for _ in range(200):
        q = rng.uniform(checker._centre_low, checker._centre_high)
        centres = q.reshape(-1, 2)
        disks = [shapely.Point(*c).buffer(r, 256) for c, r in zip(centres, radii)]
        # shapely's first overlapping pair in (i, j) order; the buffered circles are inscribed polygons, so pairs
        # within 1e-4 of touching are left out of the comparison
        gaps = {(i, j): float(np.hypot(*(centres[i] - centres[j]))) - radii[i] - radii[j] for i in range(len(disks)) for j in range(i + 1, len(disks))}
        if any(abs(g) < 1e-4 for g in gaps.values()):
            continue
        overlapping = [pair for pair in gaps if disks[pair[0]].intersects(disks[pair[1]])]
        reason = checker.explain_invalid(q)
        if overlapping:
            i, j = overlapping[0]
            assert reason is not None and reason.startswith(f"disks {i} and {j} collide")
        else:
            assert reason is None


def test_free_batches_shrink_with_the_fleet_and_four_disks_keep_full_batches() -> None:
    limits = [cspace_for(family_scenario("crossing-corridor", 1000, disks)).free_batch_limit for disks in (1, 4, 8, 12)]
    assert limits == sorted(limits, reverse=True) and limits[-1] < limits[0]
    assert limits[1] >= 256  # four disks: the batches the defaults were tuned with
    crowd = DiskFleetChecker(Rectangle(0.0, 0.0, 1.0, 1.0), DiskFleet(np.full(MAX_DISKS, 0.01)), [], [])
    assert 1 <= crowd.free_batch_limit <= 2  # a few rows per call at most


def test_explain_invalid_judges_exactly_as_the_planners_check_does() -> None:
    # A disk tangent to a wall by the decimal numbers (0.9 + 0.1 == 1.0) is, in floating point, 2.8e-17 past
    # it; the loader and the planners must call it the same way, or a goal the file accepts is never reached.
    fleet = DiskFleet(np.array([0.1]))
    checker = DiskFleetChecker(Rectangle(0.0, 0.0, 1.0, 1.0), fleet, [], [])
    for q in ([0.5, 0.9], [0.9, 0.5], [0.1, 0.5], [0.5, 0.1], [0.5, 0.5]):
        valid = checker.state_clearance(np.array([q]))[0] >= 0.0
        assert (checker.explain_invalid(np.array(q)) is None) == valid
    scenario = family_scenario("crossing-open", 1000, 12)
    crowd = DiskFleetChecker(scenario.workspace, scenario.robot, scenario.obstacles, scenario.obstacle_names)
    for q in np.random.default_rng(5).uniform(crowd._centre_low, crowd._centre_high, (300, 24)):
        assert (crowd.explain_invalid(q) is None) == (crowd.state_clearance(q[None])[0] >= 0.0)
