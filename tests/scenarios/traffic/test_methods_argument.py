"""``simulate_traffic(methods=...)`` takes a list of names; a bare string is not read letter by letter."""

from __future__ import annotations

import pytest

from motionlab.geometry.errors import InputError
from motionlab.scenarios.traffic.simulation import simulate_traffic


def test_a_string_of_methods_is_named_as_such() -> None:
    with pytest.raises(InputError, match=r"^methods: expected a list of method names such as \['grid', 'fcl'\], got the string 'grid'$"):
        simulate_traffic(10, 2, seed=1, methods="grid")


def test_a_list_of_one_method_runs_that_method() -> None:
    assert set(simulate_traffic(10, 2, seed=1, methods=["grid"]).seconds) == {"grid"}
