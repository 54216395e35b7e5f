"""Planner parameters: OMPL's ``ParamSet`` of a planner, validated by name and value.

Every OMPL planner declares its parameters (``planner.params()``), each with
a range suggestion such as ``"0.:1.:10000."`` (low:step:high, a real),
``"1:1:1000000"`` (an integer: no decimal point) or ``"0,1"`` (booleans).
``apply_params`` checks each requested name against them, checks the value
against the type and range its suggestion gives, and sets it; an unknown
name is an error that lists the valid ones. ``NAME=VALUE`` text from the
command line or a benchmark config is split by ``parse_assignment``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

from typing import TYPE_CHECKING

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import decimal_number, finite_float, short_repr
from motionlab.planning import ompl as bindings

if TYPE_CHECKING:
    from motionlab.planning.ompl import ob

ParamValue = str | int | float | bool
"""What a parameter value may be given as; OMPL receives it as text."""


def parse_assignment(text: str, field: str = "param") -> tuple[str, str]:
    """``"range=0.3"`` -> ``("range", "0.3")``; raises ``InputError`` naming ``field`` otherwise."""
    name, equals, value = text.partition("=")
    if not equals or not name.strip() or not value.strip():
        raise InputError(f"{field}: expected NAME=VALUE, got {text!r}")
    return name.strip(), value.strip()


def parse_assignments(texts: Iterable[str], field: str) -> dict[str, str]:
    """``NAME=VALUE`` texts as a dict, in their order; a name given twice is refused naming ``field``, not overwritten."""
    assignments: dict[str, str] = {}
    for text in texts:
        name, value = parse_assignment(text, field)
        if name in assignments:
            raise InputError(f"{field} {name}: given twice ({assignments[name]} and {value}); give it once")
        assignments[name] = value
    return assignments


def param_names(planner: ob.Planner) -> list[str]:
    """The names of ``planner``'s OMPL parameters, sorted."""
    names = bindings.ou.vectorString()
    planner.params().getParamNames(names)
    return sorted(names)


def effective_params(planner: ob.Planner) -> dict[str, str]:
    """Every parameter of ``planner`` with its current value, as OMPL prints it."""
    params = planner.params()
    return {name: params.getParam(name).getValue() for name in param_names(planner)}


def _as_text(name: str, value: ParamValue) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, (int, float)):
        if not math.isfinite(value):
            raise InputError(f"param {name}: expected a finite number, got {value!r}")
        return repr(value)
    if isinstance(value, str) and value.strip():
        return value.strip()
    raise InputError(f"param {name}: expected a number, a boolean or text, got {value!r}")


def _checked_text(name: str, value: ParamValue, suggestion: str) -> str:
    """``value`` as the text OMPL is given, after checking it against the parameter's kind and range suggestion.

    OMPL's convention (``GenericParam::rangeSuggestion_``, which every
    geometric planner of 1.7.0 follows): ``"0,1"`` for a boolean, ``"a,b,c"``
    for a choice, ``"low:high"`` or ``"low:step:high"`` for a number, written
    with a decimal point for a real parameter (``"0.:1.:10000."``) and without
    for an integer one (``"1:1:1000000"``). A Python boolean is taken only by a
    boolean or choice parameter: for a number it would silently become 1 or 0.
    """
    if "," in suggestion:
        text = _as_text(name, value)
        allowed = [choice.strip() for choice in suggestion.split(",")]
        if text not in allowed:
            raise InputError(f"param {name}: expected one of {', '.join(allowed)}, got {text!r}")
        return text
    if suggestion:
        return _number_text(name, value, suggestion)
    if isinstance(value, bool):  # no range declared (KPIECE1's and TRRT's reals in 1.7.0): OMPL checks the text itself
        raise InputError(f"param {name}: expected a number or text (OMPL declares no boolean range for it), got {value!r}")
    return _as_text(name, value)


def _number_text(name: str, value: ParamValue, suggestion: str) -> str:
    """``value`` checked against the range ``low:step:high`` / ``low:high``, as the text of the number Python read.

    OMPL reads an integer parameter with ``std::stoi`` and friends, which stop
    at the first character that is not a digit: ``"2.5"`` would become 2 and
    ``"1e3"`` 1. So a non-integral value of an integer parameter is refused,
    and every number is handed on in plain digits, or as ``repr`` of a real.
    Text must be a plain decimal number (``decimal_number``): Python's
    ``float`` also reads ``"1_000"``, which OMPL's reader of reals cannot.
    """
    parts = suggestion.split(":")
    whole = "." not in suggestion
    expected = f"{'a whole number' if whole else 'a number'} in [{parts[0]}, {parts[-1]}]"
    number = _finite_number(value)
    if number is None or not float(parts[0]) <= number <= float(parts[-1]) or (whole and not number.is_integer()):
        raise InputError(f"param {name}: expected {expected}, got {short_repr(value)}")
    return str(int(number)) if whole else repr(number)


def _finite_number(value: ParamValue) -> float | None:
    """``value`` as a finite float: a number (not a boolean) or text in plain decimal notation; None for anything else."""
    try:
        return decimal_number(value.strip(), "param") if isinstance(value, str) else finite_float(value, "param")
    except InputError:
        return None


def require_mapping(params: object) -> None:
    """Refuse ``params`` unless it is a mapping (a ``dict`` of parameter names to values).

    Raises
    ------
    InputError
        ``params: expected a mapping ...`` naming what was given (a list of pairs, a ``"name=value"`` string, ...).
    """
    if not isinstance(params, Mapping):
        raise InputError(f"params: expected a mapping of parameter names to values such as {{'range': 0.3}}, got {short_repr(params)}")


def apply_params(planner: ob.Planner, params: Mapping[str, ParamValue], planner_name: str) -> None:
    """Set each of ``params`` on ``planner`` after checking its name, type and range.

    Raises
    ------
    InputError
        ``param NAME: ...`` for an unknown name (listing the valid ones) or a bad value.
    """
    require_mapping(params)
    valid = param_names(planner)
    ompl_params = planner.params()
    for name, value in params.items():
        if name not in valid:
            choices = ", ".join(valid) if valid else "none (this planner has no parameters)"
            raise InputError(f"param {name}: {planner_name} has no parameter {name!r}; valid: {choices}")
        text = _checked_text(name, value, ompl_params.getParam(name).getRangeSuggestion())
        if not ompl_params.setParam(name, text):
            raise InputError(f"param {name}: OMPL refused the value {text!r}")


def check_params(planner_name: str, params: Mapping[str, ParamValue]) -> None:
    """Validate ``params`` for the registered planner ``planner_name`` without a problem to plan.

    Builds the planner on a throwaway R^2 space and applies them (see
    ``apply_params``), so a bad name or value is caught before any run starts.
    """
    from motionlab.planning.ompl.planners import planner_spec, probe_space_information

    planner_spec(planner_name).create(probe_space_information(), params)
