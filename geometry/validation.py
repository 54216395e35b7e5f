"""Input checks shared by every layer: one clear message naming the offending field."""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.errors import InputError
from motionlab.geometry.types import ProgressCallback


def short_repr(value: Any, limit: int = 60) -> str:
    """A one-line, length-limited repr for error messages."""
    text = " ".join(repr(value).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def described(value: Any) -> str:
    """What a value read from a file or call is, for messages: ``the number 7``, ``the string 'a'``, ``a table {...}``.

    Anything else (a list, an array) is its ``short_repr``.
    """
    if isinstance(value, (bool, np.bool_)):
        return f"the boolean {str(bool(value)).lower()}"
    if _is_real_number(value):
        return f"the number {short_repr(value.item() if isinstance(value, (np.ndarray, np.generic)) else value)}"
    if isinstance(value, str):
        return f"the string {short_repr(value)}"
    if isinstance(value, Mapping):
        return f"a table {short_repr(dict(value))}"
    return short_repr(value)


def _has_bool(value: Any) -> bool:
    """Whether a (nested) sequence or array holds booleans, which numpy would turn into 0/1."""
    if isinstance(value, (bool, np.bool_)):
        return True
    if isinstance(value, np.ndarray):
        return value.dtype == bool or (value.dtype == object and any(_has_bool(v) for v in value.ravel()))
    if isinstance(value, (list, tuple)):
        return any(_has_bool(v) for v in value)
    return False


def _is_real_number(value: Any) -> bool:
    """Whether ``value`` is a real number: a Python or numpy int or float (or a 0-d array of one), not a bool or a string."""
    if isinstance(value, np.ndarray):
        return value.ndim == 0 and value.dtype.kind in "iuf"
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def finite_float(value: Any, field: str) -> float:
    """Return ``value`` as a finite float or raise naming ``field``.

    Python and numpy integers and floats are accepted; booleans and strings
    (even ``"0.2"``) are not: a file or caller that writes a number as text
    has made a mistake worth reporting.
    """
    if not _is_real_number(value):
        raise InputError(f"{field}: expected a number, got {described(value)}")
    try:
        number = float(value)
    except OverflowError:  # an integer beyond the float range
        raise InputError(f"{field}: expected a finite number, got an integer of {len(str(abs(int(value))))} digits") from None
    if not math.isfinite(number):
        raise InputError(f"{field}: expected a finite number, got {number!r}")
    return number


_DECIMAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?", re.ASCII)  # ASCII: \d is no Arabic or full-width digit
_NON_FINITE = frozenset({"nan", "inf", "infinity"})


def decimal_number(text: str, field: str) -> float:
    """A number written in a text file (``3``, ``-0.5``, ``1e-3``) as a finite float, or raise naming ``field``.

    Only plain decimal notation is accepted: not ``nan``, ``inf``, ``0x10``,
    ``1_000`` or words, which Python's ``float`` would take or misread.
    """
    if isinstance(text, str) and text.lstrip("+-").lower() in _NON_FINITE:
        raise InputError(f"{field}: expected a finite number, got {short_repr(text)}")
    if not isinstance(text, str) or _DECIMAL.fullmatch(text) is None:
        raise InputError(f"{field}: expected a decimal number, got {short_repr(text)}")
    number = float(text)
    if not math.isfinite(number):  # e.g. 1e400
        raise InputError(f"{field}: expected a finite number, got {short_repr(text)}")
    return number


def integer(value: Any, field: str, minimum: int = 1, expected: str | None = None) -> int:
    """Return ``value`` as an int >= ``minimum`` or raise naming ``field``.

    Python and numpy integers are accepted; booleans, floats and strings are not.
    The message says ``expected <expected>``: by default "a positive integer"
    for ``minimum`` 1, else "an integer >= <minimum>".
    """
    is_integer = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
    if not is_integer or value < minimum:
        wanted = expected or ("a positive integer" if minimum == 1 else f"an integer >= {minimum}")
        raise InputError(f"{field}: expected {wanted}, got {int(value) if is_integer else described(value)}")
    return int(value)


def require_type(value: object, expected: type | tuple[type, ...], field: str, what: str) -> None:
    """Refuse ``value`` unless it is an ``expected`` instance, naming ``field`` and ``what`` was expected."""
    if not isinstance(value, expected):
        raise InputError(f"{field}: expected {what}, got {type(value).__name__}")


def is_sequence(value: Any, ndim: int = 1) -> bool:
    """Whether ``value`` is a list, tuple or other sequence but a string, or an ``ndim``-dimensional array."""
    if isinstance(value, np.ndarray):
        return value.ndim == ndim
    return isinstance(value, Sequence) and not isinstance(value, (str, bytes))


def progress_callback(value: Any, field: str = "progress") -> ProgressCallback | None:
    """``value`` if it is None or callable (a ``progress(done, total)`` callback), else raise naming ``field``.

    Checked on entry, so a bad callback is refused before any work rather than on its first call.
    """
    if value is not None and not callable(value):
        raise InputError(f"{field}: expected None or a callable progress(done, total), got {described(value)}")
    return value


def unit_fraction(value: Any, field: str) -> float:
    """``value`` as a float in [0, 1], a fraction of the way along a motion, or raise naming ``field``."""
    fraction = finite_float(value, field)
    if not 0.0 <= fraction <= 1.0:
        raise InputError(f"{field}: expected a fraction in [0, 1], got {fraction!r}")
    return fraction


def positive_float(value: Any, field: str) -> float:
    """Return ``value`` as a finite float > 0 or raise naming ``field``."""
    number = finite_float(value, field)
    if number <= 0.0:
        raise InputError(f"{field}: expected a positive number, got {short_repr(value)}")
    return number


def numeric_array(value: Any, field: str) -> NDArray[np.float64]:
    """``value`` (a number or nested sequence of numbers, any shape) as a new float array; NaN and inf are kept.

    Raises
    ------
    InputError
        Naming ``field`` for booleans, strings, ragged nesting or other non-numbers.
    """
    return _float_array(value, field, copy=True)


def _float_array(value: Any, field: str, copy: bool) -> NDArray[np.float64]:
    """``value`` as a float array (a copy if ``copy``), refusing booleans, strings and other non-numbers."""
    if _has_bool(value):
        raise InputError(f"{field}: expected numbers, got a boolean in {short_repr(value)}")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):  # ragged nesting
        raise InputError(f"{field}: expected numbers, got {short_repr(value)}") from None
    numeric = raw.dtype.kind in "iuf" or (raw.dtype.kind == "O" and all(_is_real_number(v) for v in raw.ravel()))
    if not numeric:
        raise InputError(f"{field}: expected numbers, got {short_repr(value)}")
    try:
        return np.array(raw, dtype=float) if copy else np.asarray(raw, dtype=float)
    except OverflowError:  # an integer beyond the float range
        raise InputError(f"{field}: expected finite numbers, got an integer beyond the float range in {short_repr(value)}") from None


def numbers_found(value: Any) -> str:
    """What a numeric ``value`` (a number or nested sequence) holds, for a count mismatch: ``the number 7``, or ``3 numbers``."""
    return described(value) if np.ndim(value) == 0 else f"{np.size(value)} numbers"


def _shape_found(value: Any, array: NDArray[np.float64]) -> str:
    """What a numeric ``value`` (read as ``array``) is, for a shape mismatch: ``the number 7``, or ``shape (3,)``."""
    return described(value) if array.ndim == 0 else f"shape {array.shape}"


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
            f"{field}: expected an array of shape ({expected}), got {_shape_found(value, array)}"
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
        raise InputError(f"{field}: expected an array of shape (..., {last_axis}), got {_shape_found(value, array)}")
    return _require_finite(array, field)


MAX_COORDINATE = 1e6
"""Largest magnitude of a coordinate, length or bound that a file or command line may give (workspace units).

Beyond it the relative tolerances of the geometry (about 1e-9 of the world's
size) approach the spacing of float64 numbers, and sizes like 1e308 overflow
to inf in the first product. Inside it every check keeps ~7 significant digits
of headroom.
"""


def bounded_float(value: Any, field: str, limit: float = MAX_COORDINATE) -> float:
    """``finite_float(value, field)`` at most ``limit`` in magnitude; raises naming ``field`` and the limit."""
    return float(bounded_array([finite_float(value, field)], field, (1,), limit)[0])


def bounded_array(value: Any, field: str, shape: Sequence[int | None], limit: float = MAX_COORDINATE) -> NDArray[np.float64]:
    """``finite_array(value, field, shape)`` whose every entry is at most ``limit`` in magnitude.

    Raises
    ------
    InputError
        As ``finite_array``, or naming ``field`` and the limit for an entry beyond it.
    """
    array = finite_array(value, field, shape)
    beyond = np.flatnonzero(np.abs(array) > limit)
    if len(beyond):
        limit_text = f"{limit:.0e}".replace("e+0", "e")
        raise InputError(f"{field}: expected numbers within +-{limit_text}, got {float(array.ravel()[beyond[0]])!r}")
    return array


MIN_RELATIVE_SIZE = 1e-7
"""Smallest length a file or command line may give, as a fraction of the extent it lives in (the
workspace's diagonal, or the robot body or polygon it belongs to).

Below it a size is noise next to the coordinates around it: the relative tolerances of the geometry
(about 1e-9 of the world's size) would be a hundredth of it, and a differential drive's wheel of
radius 1e-300 asks for wheel speeds of 1e300 rad/s. Walls and gaps of 1e-6 in a unit room (the
thin-feature tests) stay well above it.
"""

MIN_SIZE = 1e-9
"""Smallest length where no extent is known (workspace units): the smallest bounds diagonal a C-space
accepts (``motionlab.planning.cspace.protocol.MIN_EXTENT``)."""


def rounded_up(value: float, digits: int = 3) -> float:
    """A positive finite ``value`` rounded up to ``digits`` significant digits: a lower bound a user can type back."""
    scale = 10.0 ** (math.floor(math.log10(value)) - digits + 1)
    return float(f"{math.ceil(round(value / scale, 6)) * scale:.{digits}g}")  # round(): 5e-06 / 1e-08 is 500.00000000000006


def smallest_size(extent: float | None) -> float:
    """The smallest meaningful length in something of ``extent`` (workspace units)."""
    return MIN_SIZE if extent is None else max(MIN_RELATIVE_SIZE * extent, MIN_SIZE)


def meaningful_length(value: Any, field: str, extent: float | None = None, of: str = "", quantity: str = "a length") -> float:
    """``value`` as a length (workspace units) of at least ``smallest_size(extent)`` (rounded up to 3 digits), at most ``MAX_COORDINATE``.

    Parameters
    ----------
    value
        The length as given.
    field
        Its name in messages (``robot.wheel_radius``, ``--radius``).
    extent
        The size of what the length lives in, e.g. the workspace's diagonal;
        None for the absolute floor ``MIN_SIZE``.
    of
        What ``extent`` measures, for the message (``"the workspace's diagonal"``).
    quantity
        What ``value`` is, for the message (``"a radius"``, ``"a bounding-box diagonal"``).

    Raises
    ------
    InputError
        Naming ``field`` and the smallest accepted value, if ``value`` is not a
        finite number, is not positive, or is below that size.
    """
    return above_floor(bounded_float(positive_float(value, field), field), field, extent, of, quantity)


def above_floor(length: float, field: str, extent: float | None = None, of: str = "", quantity: str = "a length") -> float:
    """A finite ``length`` (workspace units) if it is at least ``smallest_size(extent)`` rounded up to 3 digits.

    The floor of ``meaningful_length``, for a length derived from checked input rather than given, such as a
    polygon's bounding-box diagonal (which may exceed ``MAX_COORDINATE``); the arguments are ``meaningful_length``'s.

    Raises
    ------
    InputError
        Naming ``field`` and the smallest accepted value, if ``length`` is below it.
    """
    floor = smallest_size(extent)
    smallest = rounded_up(floor)  # the bound printed is the bound applied
    if length < smallest:
        scale = "" if floor == MIN_SIZE else f" ({MIN_RELATIVE_SIZE:g} of {of or 'the extent'} {extent:.6g})"
        raise InputError(f"{field}: expected {quantity} of at least {smallest:g}{scale}, got {length:.3g}")
    return length
