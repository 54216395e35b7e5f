"""Benchmark runs: a scenario, a planner configuration, a seed and a time budget.

A run is keyed by a SHA-256 of the scenario text (its canonical JSON), the
planner configuration name, the time budget and the seed, so a rerun into the
same output directory recognises finished runs even if scenario names repeat.
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from motionlab.geometry.budget import WORK_LIMIT_S, Cost, require_memory
from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import integer
from motionlab.planning.ompl.options import PlanOptions, validate_time_limit
from motionlab.planning.ompl.planner_params import check_params, parse_assignments
from motionlab.planning.ompl.planners import planner_spec
from motionlab.planning.problem import Scenario
from motionlab.scenarios.benchmark.record import problem_name
from motionlab.scenarios.problems.json_format import scenario_to_json

if TYPE_CHECKING:
    from motionlab.planning.interop.klampt import KlamptPlanner
    from motionlab.scenarios.benchmark.record import RunRecord

KLAMPT_PREFIX = "klampt:"
"""Configs named ``klampt:PLANNER`` run Klampt's planners (the optional extra ``motionlab[peers]``)."""
MOTIONLAB_KEYS = {"sampler": "sampler", "keep": "reuse_keep", "local": "reuse_local", "scale": "reuse_scale", "anchor": "reuse_anchor", "stations": "reuse_stations", "parked": "reuse_parked", "lead": "unchecked_lead", "stop": "stop_at_first_solution"}
"""motionlab settings written among a config's OMPL parameters (``rrt[sampler=reuse,keep=0.75]``) -> ``PlanOptions`` field.

``stop=first`` ends an optimizing planner's run at its first solution
(``prmstar[stop=first]``, also for Klampt's: ``klampt:lazyprm*[stop=first]``),
for comparisons of the time to a first solution that need not wait out the budget.
"""
STOP_AT_FIRST = "first"
"""The one value of the ``stop`` setting."""
SHORTCUT_SUFFIX = "+shortcut"
"""Appended to a planner name to simplify its path with OMPL's ``PathSimplifier``."""

DEFAULT_CONFIGS = ("prm", "rrt", "prmstar" + SHORTCUT_SUFFIX, "lazyprmstar")
"""The planner configurations ``motionlab bench`` compares by default."""

FIRST_SEED = 1
"""Seeds run from here: OMPL silently replaces a seed of 0 by 1."""


@dataclass(frozen=True)
class PlannerConfig:
    """A registered planner, its parameters, plus post-processing.

    Attributes
    ----------
    planner
        A name from ``planning.PLANNERS``.
    shortcut
        Simplify the found path (OMPL's ``PathSimplifier``) and re-verify it.
    params
        OMPL parameters as (name, value text) pairs, in the order given;
        checked against the planner's own parameters.
    settings
        motionlab's own options (``MOTIONLAB_KEYS``: ``sampler``, the
        ``keep``, ``local``, ``scale``, ``anchor``, ``stations``, ``parked`` of the reuse sampler, the
        unchecked ``lead`` of the free-space samplers, and ``stop``) as
        (key, value text) pairs, written among the params.
    """

    planner: str
    shortcut: bool = False
    params: tuple[tuple[str, str], ...] = ()
    settings: tuple[tuple[str, str], ...] = ()

    def __post_init__(self) -> None:
        if self.is_klampt:
            klampt_planner(self.planner)
            if self.params or any(key != "stop" for key, _ in self.settings):
                raise InputError(f"planner {self.name}: Klampt configs take no parameters but stop={STOP_AT_FIRST}")
            try:
                self.options()
            except InputError as error:
                raise InputError(f"planner {self.name}: {error}") from None
            return
        planner_spec(self.planner)
        try:
            self.options()
        except InputError as error:
            raise InputError(f"planner {self.name}: {error}") from None
        if self.params:
            try:
                check_params(self.planner, dict(self.params))
            except InputError as error:
                raise InputError(f"planner {self.name}: {error}") from None

    @property
    def is_klampt(self) -> bool:
        """Whether this config runs one of Klampt's planners (``klampt:...``) instead of OMPL's."""
        return self.planner.startswith(KLAMPT_PREFIX)

    def options(self) -> PlanOptions:
        """The ``PlanOptions`` of this config's motionlab settings."""
        values: dict[str, object] = {}
        for key, text in self.settings:
            field = MOTIONLAB_KEYS[key]
            if field == "sampler":
                values[field] = text
                continue
            if field == "stop_at_first_solution":
                if text != STOP_AT_FIRST:
                    raise InputError(f"stop: expected {STOP_AT_FIRST!r} (end at the first solution), got {text!r}")
                values[field] = True
                continue
            parse, kind = (int, "a whole number") if field == "unchecked_lead" else (float, "a number")
            try:
                values[field] = parse(text)
            except ValueError:
                raise InputError(f"{key}: expected {kind}, got {text!r}") from None
        return PlanOptions(**values)  # type: ignore[arg-type]

    @property
    def name(self) -> str:
        """The configuration name used in tables and files, e.g. ``rrtconnect[range=0.3]+shortcut``."""
        listed = self.params + self.settings
        brackets = "[" + ",".join(f"{k}={v}" for k, v in listed) + "]" if listed else ""
        return self.planner + brackets + (SHORTCUT_SUFFIX if self.shortcut else "")

    @property
    def optimizing(self) -> bool:
        """True if the planner uses its whole budget to improve the path."""
        return klampt_planner(self.planner).optimizing if self.is_klampt else planner_spec(self.planner).optimizing


_CONFIG = re.compile(r"^(?P<planner>[^\[\]+]+)(?:\[(?P<params>[^\]]+)\])?(?P<option>\+.*)?$")


def parse_config(name: str) -> PlannerConfig:
    """``"rrtconnect[range=0.3]+shortcut"`` -> ``PlannerConfig("rrtconnect", True, (("range", "0.3"),))``.

    Raises
    ------
    UnknownPlannerError
        If the planner part is not registered (the message lists the names).
    InputError
        For an unknown option, a malformed ``[NAME=VALUE,...]`` list, or a
        parameter the planner does not have or a value it cannot take.
    """
    match = _CONFIG.match(name)
    if match is None:
        raise InputError(f"planner: expected NAME, NAME[PARAM=VALUE,...] or either with {SHORTCUT_SUFFIX}, got {name!r}")
    option = match["option"]
    if option and option != SHORTCUT_SUFFIX:
        raise InputError(f"planner: unknown option {option!r} in {name!r}; the only option is {SHORTCUT_SUFFIX!r}")
    settings = list(parse_assignments(match["params"].split(","), f"planner {name!r}").items()) if match["params"] else []
    params = tuple((key, value) for key, value in settings if key not in MOTIONLAB_KEYS)
    ours = tuple((key, value) for key, value in settings if key in MOTIONLAB_KEYS)
    return PlannerConfig(match["planner"], shortcut=bool(option), params=params, settings=ours)


@dataclass(frozen=True)
class RunSpec:
    """One seeded planning run, self-contained so any worker process can rebuild it.

    Attributes
    ----------
    scenario
        Name the run is summarised under in tables and plots (several problem instances may
        share it, each with its own ``problem`` name).
    scenario_json
        The scenario as canonical JSON text (``motionlab.scenarios.problems.json_format``).
    config
        Planner configuration.
    seed
        Seed of OMPL and of the numpy free-space sampler, >= 1.
    time_limit
        Planning budget in seconds.
    """

    scenario: str
    scenario_json: str
    config: PlannerConfig
    seed: int
    time_limit: float

    @property
    def problem(self) -> str:
        """The problem instance's own name, the one ``scenario_json`` records (e.g. ``crossing-circle@26``)."""
        return problem_name(self.scenario_json)

    @property
    def described(self) -> str:
        """The run in words, for messages: ``rrtconnect on barrier with seed 2``."""
        return f"{self.config.name} on {self.scenario} with seed {self.seed}"

    @property
    def key(self) -> str:
        """Stable 16-hex-digit key of scenario text, configuration, budget and seed."""
        text = "\n".join((self.scenario_json, self.config.name, repr(float(self.time_limit)), str(self.seed)))
        return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


RUN_MEMORY_BYTES = 20_000
"""Memory per run of a sweep, bytes: its spec, its record with path and progress (~5 kB), and the tables
built from it, rounded up."""
RUN_OVERHEAD_S = 0.1
"""Runner time per run besides planning, seconds: forking, shipping the spec and the record, storing the row
(measured 16-36 ms, see ``throughput``), rounded up."""


def sweep_cost(runs: int, time_limit: float, what: str, count_field: str = "seeds") -> Cost:
    """Estimated cost of ``runs`` runs of ``time_limit`` s each: their records in memory, their budgets plus overhead.

    ``what`` says where the count comes from (``"1,000 seeds x 4 planners x 5 scenarios"``). The cost
    names the library's parameter ``time_limit`` when one run's budget alone is over the work limit,
    else ``count_field``, the parameter that multiplies the runs most (``max_disks`` for a scaling
    study); a command maps them to its flags (``motionlab.scenarios.flag_names``).
    """
    field = "time_limit" if time_limit > WORK_LIMIT_S else count_field
    return Cost(field, f"{runs:,} runs ({what}) of {time_limit:g} s", float(runs) * RUN_MEMORY_BYTES, runs * (time_limit + RUN_OVERHEAD_S))


def validate_sweep(seeds: int, time_limit: float) -> None:
    """Reject a sweep with no runs or a budget that is not in (0, ``MAX_TIME_LIMIT_S``] seconds, naming ``seeds`` or ``time_limit``."""
    integer(seeds, "seeds", 1, "a positive number of runs per planner and scenario")
    validate_time_limit(time_limit, "time_limit")


def build_runs(
    scenarios: Iterable[Scenario],
    configs: Sequence[PlannerConfig],
    seeds: int,
    time_limit: float,
) -> list[RunSpec]:
    """Every (scenario, configuration, seed) combination, seeds ``FIRST_SEED .. FIRST_SEED + seeds - 1``.

    Runs are ordered seed-major so a partial sweep covers every planner evenly. A scenario given
    twice is run once.

    Raises
    ------
    InputError
        As ``validate_sweep``, or naming ``seeds`` (``time_limit`` for a budget over the work limit) if the
        runs' records would not fit in the memory available (``sweep_cost``), before any run is built.
    """
    validate_sweep(seeds, time_limit)
    texts = list(dict.fromkeys((scenario.name, scenario_to_json(scenario)) for scenario in scenarios))  # a scenario given twice runs once
    what = f"{seeds:,} seeds x {len(configs)} planners x {len(texts)} scenarios"
    require_memory(sweep_cost(seeds * len(configs) * len(texts), time_limit, what))
    return [
        RunSpec(name, text, config, seed, float(time_limit))
        for seed in range(FIRST_SEED, FIRST_SEED + seeds)
        for name, text in texts
        for config in configs
    ]


def require_comparable_results(specs: Sequence[RunSpec], stored: Iterable[RunRecord]) -> None:
    """Refuse a sweep whose summaries would pool runs that do not measure the same thing.

    Results are summarised per scenario name and configuration, and each row names
    its problem instance (``RunSpec.problem``), so these would mislead: two different
    problems with one problem name, in this sweep or between it and the results
    already in the output directory (a scenario file edited between two runs, a
    family generator changed since); and runs summarised under one scenario name
    and configuration with different budgets. Several problems may share a
    scenario name when each has its own problem name (``bench_families``).

    Raises
    ------
    InputError
        Naming the library's parameter (``scenarios``, ``time_limit`` or ``out``, which a
        command maps to its flag: ``motionlab.scenarios.flag_names``) and the scenario.
    """
    problems: dict[str, str] = {}
    budgets: dict[tuple[str, str], float] = {}
    for spec in specs:
        if problems.setdefault(spec.problem, spec.scenario_json) != spec.scenario_json:
            raise InputError(f"two different problems are both named {spec.problem!r}; give each its own name", field="scenarios")
        budgets.setdefault((spec.scenario, spec.config.name), spec.time_limit)
    for record in stored:
        if record.scenario_json and problems.get(record.problem, record.scenario_json) != record.scenario_json:
            raise InputError(
                f"it holds results of a different problem also named {record.problem!r} (the scenario changed since); "
                "use another output directory, or give the scenario a new name",
                field="out",
            )
        budget = budgets.get((record.scenario, record.config))
        if budget is not None and record.time_limit_s != budget:
            raise InputError(
                f"the output directory holds {record.config} runs on {record.scenario!r} with a {record.time_limit_s:g} s budget, "
                f"and this sweep's is {budget:g} s; summaries would pool them, so use another output directory",
                field="time_limit",
            )


def spec_to_json(spec: RunSpec) -> dict[str, object]:
    """A JSON-ready dict of ``spec`` (for worker subprocesses and Dask tasks)."""
    return {
        "scenario": spec.scenario,
        "scenario_json": spec.scenario_json,
        "planner": spec.config.planner,
        "shortcut": spec.config.shortcut,
        "params": [list(pair) for pair in spec.config.params],
        "settings": [list(pair) for pair in spec.config.settings],
        "seed": spec.seed,
        "time_limit": spec.time_limit,
    }


def spec_from_json(data: Mapping[str, Any]) -> RunSpec:
    """Inverse of ``spec_to_json`` (``data`` as ``json.loads`` gives it)."""
    params = tuple((str(k), str(v)) for k, v in data.get("params", ()))
    settings = tuple((str(k), str(v)) for k, v in data.get("settings", ()))
    config = PlannerConfig(str(data["planner"]), bool(data["shortcut"]), params, settings)
    return RunSpec(str(data["scenario"]), str(data["scenario_json"]), config, int(data["seed"]), float(data["time_limit"]))


def klampt_planner(name: str) -> KlamptPlanner:
    """Klampt's planner ``name`` (imports Klampt only when a Klampt config is used).

    Raises
    ------
    InputError
        Naming the extra to install when Klampt is not installed, or listing the valid names.
    """
    try:
        import klampt  # noqa: F401
    except ModuleNotFoundError:
        raise InputError(f"planner: {name} runs Klampt, the optional extra motionlab[peers]; install it with pip install 'motionlab[peers]'") from None
    from motionlab.planning.interop.klampt import klampt_planner as lookup

    return lookup(name)
