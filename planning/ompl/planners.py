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
from motionlab.planning.cspace.protocol import verdict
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
    neighbors
        Default of the ``max_nearest_neighbors`` parameter given the space's
        dimension; None keeps OMPL's.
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
    neighbors: Callable[[int], int] | None = None
    defaults: tuple[tuple[str, ParamValue], ...] = ()
    reuse: Reuse = Reuse()
    unchecked_lead: int = 0
    resumable: bool = False
    factory: PlannerFactory | None = None

    def create(self, si: ob.SpaceInformation, params: Mapping[str, ParamValue]) -> Any:
        """A fresh planner on ``si``: an OMPL planner with motionlab's defaults, then ``params``, applied (validated), or a Python planner."""
        from motionlab.planning.ompl.planner_params import apply_params, require_mapping

        require_mapping(params)  # before anything reads it: a list of pairs or a string is not a mapping
        planner = self.factory(si) if self.factory is not None else self._construct(si)
        if not isinstance(planner, ompl_bindings.ob.Planner):
            if params:
                raise InputError(f"params: {self.name} is a Python planner and takes no OMPL parameters")
            if not callable(getattr(planner, "solve", None)):
                raise InputError(f"planner {self.name}: its factory returned {type(planner).__name__}, neither an OMPL planner nor an object with solve(problem)")
            return planner
        chosen = dict(self.defaults)
        if self.neighbors is not None and "max_nearest_neighbors" not in params:
            chosen["max_nearest_neighbors"] = self.neighbors(si.getStateDimension())
        chosen.update(params)
        apply_params(planner, chosen, self.name)
        return planner

    def _construct(self, si: ob.SpaceInformation) -> ob.Planner:
        """OMPL's ``ompl_name`` class on ``si``; a constructor that refuses the space (STRRTstar wants a space-time one) is an ``InputError``."""
        from motionlab.planning.ompl.quiet import ompl_silenced  # loads OMPL: not at import (module notes)

        if self.ompl_name in EXACT_GOAL_REFUSALS:
            raise InputError(f"planner: {self.name} cannot plan to motionlab's goals: {EXACT_GOAL_REFUSALS[self.ompl_name]}")

        try:
            with ompl_silenced():  # OMPL logs the refusal before raising it; the InputError reports it once
                return getattr(ompl_bindings.og, self.ompl_name)(si)
        except RuntimeError as error:
            raise cannot_plan(self.name, error) from None


EXACT_GOAL_REFUSALS = {
    "SST": "SST ends only within a goal region's threshold, since each new state is a random draw near an old one, "
    "and a motionlab goal is an exact configuration, which it never reaches",
}
"""OMPL classes that can never reach motionlab's goals, with the reason: refused up front rather than spending every budget."""


PRM_NEIGHBORS = 10
"""PRM's ``max_nearest_neighbors`` up to ``PRM_WIDE_DIMENSION - 1`` dimensions: OMPL's own default."""
PRM_WIDE_NEIGHBORS = 40
"""PRM's ``max_nearest_neighbors`` from ``PRM_WIDE_DIMENSION`` dimensions on (README: planner defaults, stages 11 and 13)."""
PRM_WIDE_DIMENSION = 10
"""The dimension (five disks) from which PRM tries ``PRM_WIDE_NEIGHBORS`` edges per milestone."""


def prm_neighbors(dimension: int) -> int:
    """PRM's default ``max_nearest_neighbors`` in a C-space of ``dimension``.

    With six and seven disks, 10 neighbours (OMPL's default) left most
    milestones in components that never joined: 40 solved 35 and 12 of 40
    tuning problems where 10 solved 24 and 2 (stage 11). With five disks 40
    solved 38 of 40 thicket tuning problems where 10 solved 31, and as many
    crossings (stage 13). With four disks 10 is as good and faster.
    """
    return PRM_WIDE_NEIGHBORS if dimension >= PRM_WIDE_DIMENSION else PRM_NEIGHBORS


UNCOUNTED_GRAPH_CLASSES = frozenset({"EITstar"})
"""OMPL classes whose graph is not counted unless it is recorded (``PlanOptions.record_graph``).

Counting a graph copies it into ``PlannerData`` after the budget, and EIT*'s
copy is slow: 0.25 s after a 1 s budget and 0.67 s after 2 s (6,000 states,
the tester's ring C-space; README "how far past --time a plan runs"), where
every other class, tree or roadmap, takes at most 20 ms. Its size is then
reported as unknown (None) rather than paid for past the budget.
"""


def cannot_plan(planner: str, reason: object) -> InputError:
    """The error for a planner that OMPL refuses to build or set up on a C-space's space, quoting OMPL's ``reason``."""
    return InputError(f"planner: {planner} cannot plan in this C-space; OMPL says: {reason}")


_BUILT_IN = (
    PlannerSpec("prm", "PRM", False, "reuse", "Kavraki et al. 1996", roadmap_phases=True, neighbors=prm_neighbors, resumable=True),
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
        If ``name`` is not a plain identifier, is already registered, is the
        name of an OMPL geometric planner class (``planner_spec`` resolves
        those, so a planner of the user's must not shadow one), ``factory``
        is not callable, ``optimizing`` is not True or False, ``sampler`` is
        not one of ``options.SAMPLERS`` or ``citation`` is not a string.
    """
    if not isinstance(name, str) or not _NAME.match(name) or "[" in name or "+" in name:
        raise InputError(f"name: expected a planner name of letters, digits and _.:*-, got {name!r}")
    if name in _REGISTRY:
        raise InputError(f"name: a planner called {name!r} is already registered")
    if _ompl_planner_class(name) is not None:
        raise InputError(f"name: {name!r} is an OMPL geometric planner class, which that name already resolves to; choose another name")
    if not callable(factory):
        raise InputError(f"factory: expected a callable factory(si), got {type(factory).__name__}")
    from motionlab.planning.ompl.options import SAMPLERS

    if sampler not in SAMPLERS:
        raise InputError(f"sampler: expected one of {', '.join(SAMPLERS)}, got {sampler!r}")
    if not isinstance(citation, str):
        raise InputError(f"citation: expected a string, got {type(citation).__name__}")
    spec = PlannerSpec(name, "", verdict(optimizing, "optimizing"), sampler, citation, factory=factory)
    _REGISTRY[name] = spec
    return spec


def unregister_planner(name: str) -> None:
    """Remove a planner added with ``register_planner`` (built-in planners stay)."""
    if name in {spec.name for spec in _BUILT_IN} or name not in _REGISTRY:
        raise InputError(f"name: {name!r} is not a planner added with register_planner")
    del _REGISTRY[name]


FIRST_SOLUTION_CLASSES = frozenset({"PRM", "LazyPRM"})
"""OMPL classes whose planner specs say they optimize, but that stop at their first solution.

Without the star strategy, ``PRM::setup`` and ``LazyPRM::setup`` (OMPL 1.7.0,
``PRM.cpp`` and ``LazyPRM.cpp``) give the path-length objective they allocate
an infinite cost threshold: the first path satisfies it, and the solve ends
(LazyPRM breaks out of its loop, PRM's solution thread stops it). SPARS and
SPARStwo, which say they optimize too, keep OMPL's default threshold, which
no path meets, and grow their roadmap until the budget or their failure
limit ends it.
"""


def _ompl_planner_class(name: str) -> type | None:
    """The OMPL geometric planner class called ``name`` (``"RRTstar"``), or None."""
    if not (_NAME.match(name) and name[0].isupper()):
        return None
    cls = getattr(ompl_bindings.og, name, None)
    return cls if isinstance(cls, type) and issubclass(cls, ompl_bindings.ob.Planner) else None


def probe_space_information() -> ob.SpaceInformation:
    """A throwaway ``SpaceInformation`` on the unit square R^2, to build a planner on without a problem to plan."""
    ob = ompl_bindings.ob
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    return ob.SpaceInformation(space)


def _says_it_optimizes(cls: type) -> bool:
    """Whether OMPL's planner specs of ``cls`` say it optimizes paths, or it publishes a best cost.

    LBTRRT and LazyLBTRRT say they do not, yet refine their path until
    the budget ends, like any optimizing planner. The specs are read from a
    planner on a plain R^2 space; a class whose constructor refuses that
    space (STRRTstar wants a space-time one) is taken as not optimizing: it
    cannot plan in a motionlab C-space either, and ``create`` says so.
    """
    from motionlab.planning.ompl.quiet import ompl_silenced

    try:
        with ompl_silenced():  # a refusal is logged by OMPL before it raises
            probe = cls(probe_space_information())
    except RuntimeError:
        return False
    publishes_cost = any(prop in probe.getPlannerProgressProperties() for prop in BEST_COST_PROPERTIES)
    return bool(probe.getSpecs().optimizingPaths) or publishes_cost


@functools.cache
def _ompl_class_spec(name: str) -> PlannerSpec | None:
    """A spec for the OMPL geometric planner class ``name``; None if there is none.

    It optimizes when OMPL says it does (``_says_it_optimizes``), unless it is
    one of the ``FIRST_SOLUTION_CLASSES``. A built-in's class also takes the
    built-in's ``roadmap_phases`` and ``resumable``.
    """
    cls = _ompl_planner_class(name)
    if cls is None:
        return None
    spec = PlannerSpec(name, name, name not in FIRST_SOLUTION_CLASSES and _says_it_optimizes(cls), "reuse", f"OMPL {name}")
    base = next((built_in for built_in in _BUILT_IN if built_in.ompl_name == name), None)
    return spec if base is None else replace(spec, roadmap_phases=base.roadmap_phases, resumable=base.resumable)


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
        spec = _ompl_class_spec(name)
        if spec is not None:
            return spec
    raise UnknownPlannerError(
        f"planner: unknown planner {name!r}; expected one of: {', '.join(sorted(_REGISTRY))}, "
        "or an OMPL geometric planner class such as RRTstar, BITstar, KPIECE1"
    )
