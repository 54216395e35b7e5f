"""Too few vehicles for the section they set: the error names ``n`` (``--n``) and the fewest that fit, checked by placing them."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.scenarios.cli import main
from motionlab.scenarios.traffic.simulation import HighwayOptions, initial_traffic

TRUCK_LENGTH = 12.0  # simulation.TRUCK, by its definition


@pytest.mark.parametrize(("lanes", "density"), [(4, 30.0), (3, 45.0), (6, 20.0)])
def test_too_few_trucks_name_n_and_the_fewest_that_fit(lanes: int, density: float) -> None:
    options = HighwayOptions(lanes=lanes, density=density, truck_share=1.0)  # every vehicle the longest kind
    fewest = math.ceil((TRUCK_LENGTH + options.min_gap) * lanes * density / 1000.0)  # one truck per lane, by hand
    assert 1 < fewest <= lanes
    with pytest.raises(InputError, match=rf"^n: {fewest - 1} vehicles on {lanes} lanes .* expected at least {fewest} vehicles$"):
        initial_traffic(fewest - 1, options, np.random.default_rng(0))
    for seed in range(5):  # the number named is enough, whatever the draw
        _, state, width = initial_traffic(fewest, options, np.random.default_rng(seed))
        for lane in range(lanes):  # brute force: every pair of trucks in a lane keeps min_gap on the ring
            x = np.sort(state.x[state.lane_to == lane])
            gaps = np.diff(np.r_[x, x[:1] + width]) - TRUCK_LENGTH
            assert len(x) == 0 or gaps.min() >= options.min_gap - 1e-9


def test_a_density_too_high_for_any_n_still_names_the_density() -> None:
    options = dataclasses.replace(HighwayOptions(), density=400.0)  # 2.5 m per vehicle in a full lane
    with pytest.raises(InputError, match=r"^highway\.density: 400\.0 vehicles/km/lane leaves"):
        initial_traffic(100, options, np.random.default_rng(0))


def test_the_cli_names_the_flag_the_user_gave(capsys: pytest.CaptureFixture[str], tmp_path) -> None:
    assert main(["traffic", "--n", "1", "--steps", "10", "--seed", "3", "--no-gif", "--json", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert err.startswith("motionlab traffic: error: --n: 1 vehicles on 4 lanes"), err
    assert "highway.density" not in err and err.endswith("expected at least 2 vehicles")


def test_whether_n_fits_does_not_depend_on_the_draw() -> None:
    """With the default 15 % trucks, one vehicle on 4 lanes (an 8.3 m section) is refused for every seed: a truck
    (12 m + 2 m gap) could be drawn. It used to pass on the seeds that drew a car (4.5 m + 2 m) and fail on the others."""
    options = HighwayOptions()
    fewest = math.ceil((TRUCK_LENGTH + options.min_gap) * options.lanes * options.density / 1000.0)  # by hand: 2
    for seed in range(20):
        with pytest.raises(InputError, match=rf"^n: 1 vehicles on 4 lanes .* expected at least {fewest} vehicles$"):
            initial_traffic(1, options, np.random.default_rng(seed))
        initial_traffic(fewest, options, np.random.default_rng(seed))
