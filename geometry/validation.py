"""Input checks shared by every layer: one clear message naming the offending field."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.errors import InputError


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
        raise InputError(f"{field}: expected a number, got {_short(value)}") from None
    if isinstance(value, bool) or not math.isfinite(number):
        raise InputError(f"{field}: expected a finite number, got {_short(value)}")
    return number


def integer(value: Any, field: str, minimum: int = 1, expected: str | None = None) -> int:
    """Return ``value`` as an int >= ``minimum`` or raise naming ``field``.

    Python and numpy integers are accepted; booleans, floats and strings are not.
    The message says ``expected <expected>``: by default "a positive integer"
    for ``minimum`` 1, else "an integer >= <minimum>".
    """
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        wanted = expected or ("a positive integer" if minimum == 1 else f"an integer >= {minimum}")
        raise InputError(f"{field}: expected {wanted}, got {value!r}")
    return int(value)


def positive_float(value: Any, field: str) -> float:
    """Return ``value`` as a finite float > 0 or raise naming ``field``."""
    number = finite_float(value, field)
    if number <= 0.0:
        raise InputError(f"{field}: expected a positive number, got {_short(value)}")
    return number


def _float_array(value: Any, field: str, copy: bool) -> NDArray[np.float64]:
    """``value`` as a float array (a copy if ``copy``), refusing booleans and non-numbers."""
    if _has_bool(value):
        raise InputError(f"{field}: expected numbers, got a boolean in {_short(value)}")
    try:
        return np.array(value, dtype=float) if copy else np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{field}: expected numbers, got {_short(value)}") from None


def _require_finite(array: NDArray[np.float64], field: str) -> NDArray[np.float64]:
    """``array`` itself if it holds no NaN/inf; otherwise an error naming the first bad index."""
    bad = np.argwhere(~np.isfinite(array))
    if len(bad):
        index = ", ".join(str(int(i)) for i in bad[0])
        raise InputError(f"{field}: expected finite numbers, found NaN or inf ({array[tuple(bad[0])]} at index {index})")
    return array


def finite_array(value: Any, field: str, shape: Sequence[int | None]) -> NDArray[np.float64]:
    """Return ``value`` as a float array of ``shape`` (None = any length), all finite.

    Raises
    ------
    InputError
        If the value is not numeric, has the wrong shape, or holds NaN/inf.
    """
    array = _float_array(value, field, copy=True)
    expected = "x".join("N" if n is None else str(n) for n in shape)
    if array.ndim != len(shape) or any(n is not None and n != m for n, m in zip(shape, array.shape)):
        raise InputError(
            f"{field}: expected an array of shape ({expected}), got shape {array.shape}"
        )
    return _require_finite(array, field)


def finite_points(value: Any, field: str, last_axis: int) -> NDArray[np.float64]:
    """Return ``value`` as a float array of shape (..., ``last_axis``), all finite (no copy if already float).

    For batches of fixed-length rows with any leading shape: points (..., 2),
    boxes (..., 5).

    Raises
    ------
    InputError
        If the value is not numeric, is a scalar, its last axis is not
        ``last_axis`` long, or it holds NaN/inf.
    """
    array = _float_array(value, field, copy=False)
    if array.ndim == 0 or array.shape[-1] != last_axis:
        raise InputError(f"{field}: expected an array of shape (..., {last_axis}), got shape {array.shape}")
    return _require_finite(array, field)
