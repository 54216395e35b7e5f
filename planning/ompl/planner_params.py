"""Planner parameters: OMPL's ``ParamSet`` of a planner, validated by name and value.

Every OMPL planner declares its parameters (``planner.params()``), each with
a range suggestion such as ``"0.:1.:10000."`` (low:step:high) or ``"0,1"``
(booleans). ``apply_params`` checks each requested name against them, checks
the value against its type and range, and sets it; an unknown name is an
error that lists the valid ones. ``NAME=VALUE`` text from the command line
or a benchmark config is split by ``parse_assignment``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from typing import TYPE_CHECKING

from motionlab.geometry.errors import InputError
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


def _check_range(name: str, text: str, suggestion: str) -> None:
    """Refuse ``text`` outside OMPL's range suggestion ``low:step:high`` / ``low:high``, or not in ``a,b,c``."""
    if not suggestion:
        return
    if "," in suggestion:
        allowed = [choice.strip() for choice in suggestion.split(",")]
        if text not in allowed:
            raise InputError(f"param {name}: expected one of {', '.join(allowed)}, got {text!r}")
        return
    parts = suggestion.split(":")
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"param {name}: expected a number in [{parts[0]}, {parts[-1]}], got {text!r}") from None
    low, high = float(parts[0]), float(parts[-1])
    if not (math.isfinite(value) and low <= value <= high):
        raise InputError(f"param {name}: expected a number in [{parts[0]}, {parts[-1]}], got {text!r}")


def apply_params(planner: ob.Planner, params: Mapping[str, ParamValue], planner_name: str) -> None:
    """Set each of ``params`` on ``planner`` after checking its name, type and range.

    Raises
    ------
    InputError
        ``param NAME: ...`` for an unknown name (listing the valid ones) or a bad value.
    """
    if not isinstance(params, Mapping):
        raise InputError(f"params: expected a mapping of parameter names to values, got {type(params).__name__}")
    valid = param_names(planner)
    ompl_params = planner.params()
    for name, value in params.items():
        if name not in valid:
            choices = ", ".join(valid) if valid else "none (this planner has no parameters)"
            raise InputError(f"param {name}: {planner_name} has no parameter {name!r}; valid: {choices}")
        text = _as_text(name, value)
        _check_range(name, text, ompl_params.getParam(name).getRangeSuggestion())
        if not ompl_params.setParam(name, text):
            raise InputError(f"param {name}: OMPL refused the value {text!r}")


def check_params(planner_name: str, params: Mapping[str, ParamValue]) -> None:
    """Validate ``params`` for the registered planner ``planner_name`` without a problem to plan.

    Builds the planner on a throwaway R^2 space and applies them (see
    ``apply_params``), so a bad name or value is caught before any run starts.
    """
    from motionlab.planning.ompl.planners import planner_spec

    spec = planner_spec(planner_name)
    space = bindings.ob.RealVectorStateSpace(2)
    bounds = bindings.ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    spec.create(bindings.ob.SpaceInformation(space), params)
