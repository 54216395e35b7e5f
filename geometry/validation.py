"""Input checks shared by every layer: one clear message naming the offending field."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray


class GeometryInputError(ValueError):
    """Raised when user-supplied geometry is malformed; the message names the field."""


def _short(value: Any, limit: int = 60) -> str:
    """A one-line, length-limited repr for error messages."""
    text = " ".join(repr(value).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _has_bool(value: Any) -> bool:
    """Whether a (nested) sequence or array holds booleans, which numpy would turn into 0/1."""
    if isinstance(value, (bool, np.bool_)):
        return True
    if isinstance(value, np.ndarray):
        return value.dtype == bool or (value.dtype == object and any(_has_bool(v) for v in value.ravel()))
    if isinstance(value, (list, tuple)):
        return any(_has_bool(v) for v in value)
    return False


def finite_float(value: Any, field: str) -> float:
    """Return ``value`` as a finite float or raise naming ``field``."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise GeometryInputError(f"{field}: expected a number, got {_short(value)}") from None
    if isinstance(value, bool) or not math.isfinite(number):
        raise GeometryInputError(f"{field}: expected a finite number, got {_short(value)}")
    return number


def positive_float(value: Any, field: str) -> float:
    """Return ``value`` as a finite float > 0 or raise naming ``field``."""
    number = finite_float(value, field)
    if number <= 0.0:
        raise GeometryInputError(f"{field}: expected a positive number, got {_short(value)}")
    return number


def finite_array(value: Any, field: str, shape: Sequence[int | None]) -> NDArray[np.float64]:
    """Return ``value`` as a float array of ``shape`` (None = any length), all finite.

    Raises
    ------
    GeometryInputError
        If the value is not numeric, has the wrong shape, or holds NaN/inf.
    """
    if _has_bool(value):
        raise GeometryInputError(f"{field}: expected numbers, got a boolean in {_short(value)}")
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise GeometryInputError(f"{field}: expected numbers, got {_short(value)}") from None
    expected = "x".join("N" if n is None else str(n) for n in shape)
    if array.ndim != len(shape) or any(n is not None and n != m for n, m in zip(shape, array.shape)):
        raise GeometryInputError(
            f"{field}: expected an array of shape ({expected}), got shape {array.shape}"
        )
    bad = np.argwhere(~np.isfinite(array))
    if len(bad):
        index = ", ".join(str(int(i)) for i in bad[0])
        raise GeometryInputError(f"{field}: expected finite numbers, found NaN or inf ({array[tuple(bad[0])]} at index {index})")
    return array
