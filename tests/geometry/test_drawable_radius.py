"""``disk_radius``: the radius of a disk C-obstacle is refused naming the field, with a bound checked by brute force."""

from __future__ import annotations

import re

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.geometry.minkowski import MAX_BOUNDARY_SAMPLES, DiskMinkowskiSum, boundary_sample_count, disk_radius
from motionlab.scenarios.cli import main
from motionlab.scenarios.cobstacle.examples import DISK_OBSTACLE

NOTCHED = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [2.0, 1.2], [0.0, 3.0]])  # the CLI's default polygon
FRACTION = 0.05


def _brute_force_smallest(vertices: np.ndarray) -> float:
    """The smallest radius R with ``boundary_sample_count(R, FRACTION R)`` within the cap, by bisection."""
    low, high = 1e-12, 10.0
    for _ in range(200):
        middle = np.sqrt(low * high)
        fits = boundary_sample_count(vertices, middle, FRACTION * middle) <= MAX_BOUNDARY_SAMPLES
        low, high = (low, middle) if fits else (middle, high)
    return high


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e4])
def test_the_named_radius_draws_and_is_within_a_percent_of_the_brute_force_bound(scale: float) -> None:
    vertices = NOTCHED * scale
    with pytest.raises(InputError, match=r"^--radius: expected a radius of at least (\S+) for this polygon") as error:
        disk_radius(1e-300, vertices, "--radius", FRACTION)
    bound = float(re.search(r"at least (\S+)", str(error.value)).group(1))  # type: ignore[union-attr]
    oracle = _brute_force_smallest(vertices)
    assert oracle <= bound <= 1.01 * oracle
    grown = DiskMinkowskiSum(vertices, disk_radius(bound, vertices, "--radius", FRACTION))
    assert sum(len(piece) for piece in grown.boundary(FRACTION * grown.radius)) <= MAX_BOUNDARY_SAMPLES


def test_the_cli_names_radius_not_the_spacing_it_derives(capsys: pytest.CaptureFixture[str], tmp_path) -> None:
    assert NOTCHED.tolist() == [[float(c) for c in p.split(",")] for p in DISK_OBSTACLE.split()]
    for kind in ("disk", "rotating-disk"):
        assert main(["cobstacle", kind, "--radius", "1e-300", "--out", str(tmp_path)]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1
        assert err.startswith("motionlab cobstacle: error: --radius: expected a radius of at least "), err
        assert "spacing" not in err.split("(")[0]
