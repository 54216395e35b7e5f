"""The planner registry: names at the CLI and file boundary, OMPL (or Python) planners inside.

``PLANNERS`` is a read-only view of the registry. Besides the five built-in
names, ``planner_spec`` resolves any OMPL geometric planner class by its
name (``"RRTstar"``, ``"BITstar"``, ``"KPIECE1"``, ``"FMT"``, ...), reading
whether it optimizes from OMPL's own planner specs, and
``register_planner(name, factory)`` adds a planner of the user's: a factory
returning an OMPL planner, or a pure-Python planner (``PythonPlanner``) that
plans on the C-space's hooks. The table is plain data; OMPL is loaded only
when a planner is created or a class name is looked up.

References
----------
Kavraki, Svestka, Latombe, Overmars (1996), "Probabilistic roadmaps for path
planning in high-dimensional configuration spaces" (PRM).
LaValle (1998), "Rapidly-exploring random trees" (RRT).
Kuffner, LaValle (2000), "RRT-Connect".
Karaman, Frazzoli (2011), "Sampling-based algorithms for optimal motion
planning" (PRM*).
Bohlin, Kavraki (2000), "Path planning using Lazy PRM" (LazyPRM*).
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Protocol

from motionlab.geometry.errors import InputError, UnknownPlannerError
from motionlab.planning import ompl as ompl_bindings
from motionlab.planning.ompl.options import Reuse

if TYPE_CHECKING:
    from motionlab.geometry.types import Array
    from motionlab.planning.ompl import ob
    from motionlab.planning.ompl.options import Sampler
    from motionlab.planning.ompl.planner_params import ParamValue
    from motionlab.planning.ompl.python_planners import PlanningProblem


class PythonPlanner(Protocol):
    """A planner written in Python against the C-space's hooks (see ``python_planners.PlanningProblem``)."""

    def solve(self, problem: PlanningProblem) -> Array | None:
        """A (k, d) path from ``problem.start`` to a goal, or None; stop when ``problem.done()``."""
        ...


BEST_COST_PROPERTIES = ("best cost REAL", "best cost DOUBLE")
"""The names OMPL planners give their best-cost progress property (BIT*, ABIT*, AIT*, EIT*: DOUBLE)."""

PlannerFactory = Callable[["ob.SpaceInformation"], Any]
"""``factory(si)`` -> an ``ob.Planner`` on ``si``, or a ``PythonPlanner``."""


@dataclass(frozen=True)
class PlannerSpec:
    """One registered planner.

    Attributes
    ----------
    name
        Registry key, e.g. ``"prmstar"``.
    ompl_name
        The OMPL class name, e.g. ``"PRMstar"``, or "" for a factory.
    optimizing
        True if the planner keeps improving its path until the time budget ends.
    sampler
        The planner's default sampler (``PlanOptions.sampler``).
    citation
        The paper the algorithm comes from.
    roadmap_phases
        True for OMPL's PRM and PRM*, which (in the Python bindings) grow the
        roadmap in timed phases and look for a solution only between them
        (``first_connection``).
    range_fraction
        Default of the ``range`` parameter (the longest edge a tree adds) as a
        fraction of the space's maximum extent; None keeps OMPL's 0.2.
    defaults
        Other parameter defaults motionlab sets, as (name, value) pairs.
    reuse
        The planner's own settings of the ``"reuse"`` sampler (``PlanOptions.reuse_*`` override them).
    unchecked_lead
        Draws of the ``"free"`` and ``"reuse"`` samplers handed out before
        the first free batch, unchecked (``PlanOptions.unchecked_lead``
        overrides it).
    resumable
        A second ``solve`` call continues from what the first one built (its
        start states, tree or roadmap), so ``solve`` may run the planner's
        set-up in a first call before the clock. Not every OMPL planner can:
        FMT*, for one, takes its start state in the call and finds none the
        second time.
    factory
        For a registered planner: builds it on the space information.
    """

    name: str
    ompl_name: str
    optimizing: bool
    sampler: Sampler
    citation: str
    roadmap_phases: bool = False
    range_fraction: float | None = None
    defaults: tuple[tuple[str, ParamValue], ...] = ()
    reuse: Reuse = Reuse()
    unchecked_lead: int = 0
    resumable: bool = False
    factory: PlannerFactory | None = None

    def create(self, si: ob.SpaceInformation, params: Mapping[str, ParamValue]) -> Any:
        """A fresh planner on ``si``: an OMPL planner with motionlab's defaults, then ``params``, applied (validated), or a Python planner."""
        from motionlab.planning.ompl.planner_params import apply_params

        planner = self.factory(si) if self.factory is not None else getattr(ompl_bindings.og, self.ompl_name)(si)
        if not isinstance(planner, ompl_bindings.ob.Planner):
            if params:
                raise InputError(f"params: {self.name} is a Python planner and takes no OMPL parameters")
            if not callable(getattr(planner, "solve", None)):
                raise InputError(f"planner {self.name}: its factory returned {type(planner).__name__}, neither an OMPL planner nor an object with solve(problem)")
            return planner
        chosen = dict(self.defaults)
        if self.range_fraction is not None and "range" not in params:
            chosen["range"] = self.range_fraction * si.getMaximumExtent()
        chosen.update(params)
        apply_params(planner, chosen, self.name)
        return planner


_BUILT_IN = (
    PlannerSpec("prm", "PRM", False, "reuse", "Kavraki et al. 1996", roadmap_phases=True, resumable=True),
    PlannerSpec("rrt", "RRT", False, "reuse", "LaValle 1998", reuse=Reuse(anchor=0.3), resumable=True),  # README: planner defaults, stage 4
    PlannerSpec("rrtconnect", "RRTConnect", False, "reuse", "Kuffner & LaValle 2000", unchecked_lead=32, resumable=True),  # README: stage 5
    PlannerSpec("prmstar", "PRMstar", True, "reuse", "Karaman & Frazzoli 2011", roadmap_phases=True, resumable=True),
    PlannerSpec("lazyprmstar", "LazyPRMstar", True, "reuse", "Bohlin & Kavraki 2000; Karaman & Frazzoli 2011", resumable=True),
)
_REGISTRY: dict[str, PlannerSpec] = {spec.name: spec for spec in _BUILT_IN}
PLANNERS: Mapping[str, PlannerSpec] = MappingProxyType(_REGISTRY)
"""Registered planners by name (a read-only view; ``register_planner`` adds to it)."""

_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_.:*-]*$")


def register_planner(
    name: str, factory: PlannerFactory, *, optimizing: bool = False, sampler: Sampler = "reuse", citation: str = ""
) -> PlannerSpec:
    """Add planner ``name`` built by ``factory(si)`` (an OMPL planner or a ``PythonPlanner``) to the registry.

    Raises
    ------
    InputError
        If ``name`` is not a plain identifier, is already registered, or
        ``factory`` is not callable.
    """
    if not isinstance(name, str) or not _NAME.match(name) or "[" in name or "+" in name:
        raise InputError(f"name: expected a planner name of letters, digits and _.:*-, got {name!r}")
    if name in _REGISTRY:
        raise InputError(f"name: a planner called {name!r} is already registered")
    if not callable(factory):
        raise InputError(f"factory: expected a callable factory(si), got {type(factory).__name__}")
    from motionlab.planning.ompl.options import SAMPLERS

    if sampler not in SAMPLERS:
        raise InputError(f"sampler: expected one of {', '.join(SAMPLERS)}, got {sampler!r}")
    spec = PlannerSpec(name, "", bool(optimizing), sampler, citation, factory=factory)
    _REGISTRY[name] = spec
    return spec


def unregister_planner(name: str) -> None:
    """Remove a planner added with ``register_planner`` (built-in planners stay)."""
    if name in {spec.name for spec in _BUILT_IN} or name not in _REGISTRY:
        raise InputError(f"name: {name!r} is not a planner added with register_planner")
    del _REGISTRY[name]


@functools.cache
def _ompl_class_spec(name: str) -> PlannerSpec | None:
    """A spec for the OMPL geometric planner class ``name``; None if there is none.

    A built-in's class optimizes as the built-in does (OMPL's specs call PRM
    optimizing, but it stops at its first solution). Any other class is
    optimizing when OMPL's planner specs say it optimizes paths or when it
    publishes a best cost: LBTRRT, LazyLBTRRT and SST say they do not, yet
    refine their path until the budget ends, like any optimizing planner.
    """
    og, ob = ompl_bindings.og, ompl_bindings.ob
    cls = getattr(og, name, None)
    if not (isinstance(cls, type) and issubclass(cls, ob.Planner)):
        return None
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    try:
        probe = cls(ob.SpaceInformation(space))
    except Exception:  # noqa: BLE001 - planners that need more than a SpaceInformation are not usable by name
        return None
    base = next((spec for spec in _BUILT_IN if spec.ompl_name == name), None)
    if base is not None:
        return PlannerSpec(name, name, base.optimizing, "reuse", f"OMPL {name}", roadmap_phases=base.roadmap_phases, resumable=base.resumable)
    publishes_cost = any(prop in probe.getPlannerProgressProperties() for prop in BEST_COST_PROPERTIES)
    return PlannerSpec(name, name, bool(probe.getSpecs().optimizingPaths) or publishes_cost, "reuse", f"OMPL {name}")


def planner_spec(name: str) -> PlannerSpec:
    """The planner called ``name``: a registered one, or an OMPL geometric planner class by name.

    Raises
    ------
    UnknownPlannerError
        Listing the registered names, if ``name`` is neither.
    """
    if isinstance(name, str):
        if name in _REGISTRY:
            return _REGISTRY[name]
        if _NAME.match(name) and name[0].isupper():
            spec = _ompl_class_spec(name)
            if spec is not None:
                return spec
    raise UnknownPlannerError(
        f"planner: unknown planner {name!r}; expected one of: {', '.join(sorted(_REGISTRY))}, "
        "or an OMPL geometric planner class such as RRTstar, BITstar, KPIECE1"
    )
