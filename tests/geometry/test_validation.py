"""``finite_points``: (..., k) arrays of any leading shape, with the same messages as ``finite_array``."""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.geometry.errors import InputError

from motionlab.geometry.validation import decimal_number, finite_array, finite_float, finite_points


@pytest.mark.parametrize("shape", [(2,), (4, 2), (3, 5, 2)])
def test_any_leading_shape_is_accepted_without_a_copy(shape: tuple[int, ...]) -> None:
    array = np.arange(np.prod(shape), dtype=float).reshape(shape)
    assert finite_points(array, "points", 2) is array


def test_nan_message_matches_finite_array() -> None:
    value = [[1.0, 2.0], [3.0, float("nan")]]
    with pytest.raises(InputError) as fixed:
        finite_array(value, "points", (None, 2))
    with pytest.raises(InputError) as batch:
        finite_points(value, "points", 2)
    assert str(batch.value) == str(fixed.value) == "points: expected finite numbers, found NaN or inf (nan at index 1, 1)"


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ([1.0, 2.0, 3.0], r"^boxes: expected an array of shape \(\.\.\., 5\), got shape \(3,\)$"),
        (7.0, r"got the number 7.0$"),
        ("abc", "boxes: expected numbers"),
        ([[1, 2, 3, 4, False]], "boxes: expected numbers, got a boolean"),
    ],
)
def test_bad_values_are_refused_naming_the_field(value: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        finite_points(value, "boxes", 5)


def test_an_integer_beyond_the_float_range_is_refused_naming_the_field() -> None:
    # TOML reads 10**400 as a Python int, which float() cannot hold
    with pytest.raises(InputError, match=r"^wheel_base: expected a finite number, got an integer of 401 digits$"):
        finite_float(10**400, "wheel_base")
    with pytest.raises(InputError, match=r"^workspace: expected finite numbers, got an integer beyond the float range"):
        finite_array([0, 0, 10**400, 1], "workspace", (4,))


@pytest.mark.parametrize("text", ["\u0662.63", "\uff12.63", "1e\u0663"])
def test_plain_decimals_are_ascii_digits_only(text: str) -> None:
    # Python's float() and regex \d read Arabic-Indic and full-width digits; the file formats promise plain decimals
    with pytest.raises(InputError, match="^x: expected a decimal number, got"):
        decimal_number(text, "x")
    assert decimal_number("2.63", "x") == 2.63
