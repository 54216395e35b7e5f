"""The planner registry: names at the CLI and file boundary, OMPL planners inside.

The table is plain data; OMPL is loaded only when a planner is created.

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

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING

from motionlab.geometry.errors import UnknownPlannerError
from motionlab.planning import ompl as ompl_bindings

if TYPE_CHECKING:
    from motionlab.planning.ompl import ob
    from motionlab.planning.ompl.options import Sampler
    from motionlab.planning.ompl.planner_params import ParamValue


@dataclass(frozen=True)
class PlannerSpec:
    """One registered planner.

    Attributes
    ----------
    name
        Registry key, e.g. ``"prmstar"``.
    ompl_name
        The OMPL class name, e.g. ``"PRMstar"``.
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
    """

    name: str
    ompl_name: str
    optimizing: bool
    sampler: Sampler
    citation: str
    roadmap_phases: bool = False
    range_fraction: float | None = None
    defaults: tuple[tuple[str, ParamValue], ...] = ()

    def create(self, si: ob.SpaceInformation, params: Mapping[str, ParamValue]) -> ob.Planner:
        """A fresh OMPL planner on ``si`` with motionlab's defaults, then ``params``, applied (validated)."""
        from motionlab.planning.ompl.planner_params import apply_params

        planner = getattr(ompl_bindings.og, self.ompl_name)(si)
        chosen = dict(self.defaults)
        if self.range_fraction is not None:
            chosen["range"] = self.range_fraction * si.getMaximumExtent()
        chosen.update(params)
        apply_params(planner, chosen, self.name)
        return planner


PLANNERS: Mapping[str, PlannerSpec] = MappingProxyType({
    spec.name: spec
    for spec in (
        PlannerSpec("prm", "PRM", False, "uniform", "Kavraki et al. 1996", roadmap_phases=True),
        PlannerSpec("rrt", "RRT", False, "uniform", "LaValle 1998"),
        PlannerSpec("rrtconnect", "RRTConnect", False, "uniform", "Kuffner & LaValle 2000"),
        PlannerSpec("prmstar", "PRMstar", True, "uniform", "Karaman & Frazzoli 2011", roadmap_phases=True),
        PlannerSpec("lazyprmstar", "LazyPRMstar", True, "free", "Bohlin & Kavraki 2000; Karaman & Frazzoli 2011"),
    )
})


def planner_spec(name: str) -> PlannerSpec:
    """The registered planner called ``name``; raises listing the valid names otherwise."""
    try:
        return PLANNERS[name]
    except (KeyError, TypeError):
        raise UnknownPlannerError(
            f"planner: unknown planner {name!r}; expected one of: {', '.join(sorted(PLANNERS))}"
        ) from None
