"""``RunRecord``: the measured outcome of one benchmark run, one row of results.csv / results.jsonl.

Plain data with no OMPL, so the store, the statistics, the report and the
plots can read results without loading a planner. ``run_record`` builds one
from a run and its ``PlanResult``.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, fields
from typing import TYPE_CHECKING, Any

import numpy as np

from motionlab import __version__
from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import finite_array, finite_float, integer, short_repr

if TYPE_CHECKING:
    from motionlab.planning.result import PlanResult
    from motionlab.scenarios.benchmark.runs import RunSpec


@dataclass(frozen=True)
class RunRecord:
    """The measured outcome of one run: one row of results.csv / results.jsonl.

    Times in seconds, lengths and clearances in workspace units, angles in
    radians, memory in MB. Path metrics are NaN when the run found no path.

    Attributes
    ----------
    key, scenario, config, planner, shortcut, seed, time_limit_s
        The run (see ``RunSpec``). ``scenario`` is the name the run is summarised under;
        ``seed`` is the planner's seed.
    problem
        The name of the problem instance the run planned on, as its ``scenario_json`` records it
        (``RunSpec.problem``): the same as ``scenario`` when a scenario is one problem, and e.g.
        ``crossing-circle@26`` for a row ``bench_families`` summarises under ``crossing-circle``,
        the name ``motionlab bench --scenarios`` reruns it by. Rows written before the field
        existed are read with the name their ``scenario_json`` records.
    solved, exact, status
        Whether a path that passed the exact continuous check was returned, whether
        it reaches the goal, and OMPL's status string (what the planner itself claimed;
        ``Crash`` for a run that overran).
    verified
        Whether the returned path passed the exact check (false when there is none).
    invalid_path
        The planner returned a path that fails the exact check (possible with
        discrete edge checks): the run counts as a failure, ``solved`` is false.
    time_to_first_solution_s, total_time_s, simplify_time_s
        First solution, the whole solve, and the shortcut step (NaN for Klampt's ``+shortcut``
        runs, which shortcut while they plan: not measured).
    first_solution_cost, final_cost
        Path length at the first solution and when the planner stopped.
    raw_length, length
        Length before and after shortcutting (``raw_length`` is NaN for Klampt's ``+shortcut``
        runs: Klampt returns only the shortcut path).
    smoothness_rad
        Sum of turning angles along the final path.
    min_clearance
        Exact smallest gap between a disk and an obstacle, wall or other disk along the final path.
    waypoints
        States on the final path.
    roadmap_vertices, roadmap_edges
        Size of the planner's graph; null when the planner's graph is not counted (EIT*).
    state_checks, edge_checks, sampled_states
        Validity-callback calls, edge-callback calls, states drawn by the batch sampler
        (null for a run that overran: not counted).
    optimizing
        Whether the planner kept improving its path until the budget ended.
    setup_s
        Set-up before the budget started (OMPL objects, self-tests, kernel compilation).
    params
        Every planner parameter with the value the run planned with, ``name=value`` joined by ``;``.
    peak_rss_mb
        Peak resident memory of the worker process during the run (Linux ``VmHWM``),
        including the interpreter and libraries, so it depends on the back end.
    run_memory_mb
        ``peak_rss_mb`` minus the resident memory when the run started: what planning added.
    worker_time_s
        Wall time inside the worker for this run: rebuilding the scenario, planning, measuring.
    motionlab_version
        The motionlab that made the run, so a resumed directory says which rows
        came from which version; "" in rows written before it was recorded.
    overran
        The run's planning process was still busy at the run's deadline (twice its budget plus
        a minute, ``warm_processes.run_deadline_s``) and was killed: a failure with its own key,
        status ``Crash``, ``total_time_s`` and ``worker_time_s`` the deadline, and nothing else
        measured (NaN, null counts, no path). False in rows written before it was recorded.
    progress
        (t, best cost) samples of optimizing planners.
    path
        The final path as rows of configurations.
    scenario_json
        The problem instance as canonical JSON (``motionlab.scenarios.problems.json_format``),
        so a row is self-contained: the viewer pages and reruns need nothing else.
    """

    key: str
    scenario: str
    problem: str
    config: str
    planner: str
    shortcut: bool
    seed: int
    time_limit_s: float
    solved: bool
    exact: bool
    verified: bool
    invalid_path: bool
    status: str
    time_to_first_solution_s: float
    total_time_s: float
    simplify_time_s: float
    first_solution_cost: float
    final_cost: float
    raw_length: float
    length: float
    smoothness_rad: float
    min_clearance: float
    waypoints: int
    roadmap_vertices: int | None
    roadmap_edges: int | None
    state_checks: int | None
    edge_checks: int | None
    sampled_states: int | None
    optimizing: bool
    setup_s: float
    params: str
    peak_rss_mb: float
    run_memory_mb: float
    worker_time_s: float
    motionlab_version: str = ""
    overran: bool = False
    progress: tuple[tuple[float, float], ...] = ()
    path: tuple[tuple[float, ...], ...] = ()
    scenario_json: str = ""

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict; NaN becomes None."""
        data = asdict(self)
        return {k: (None if isinstance(v, float) and not np.isfinite(v) else v) for k, v in data.items()}

    @classmethod
    def from_json(cls, data: object) -> RunRecord:
        """Inverse of ``to_json``, with every field's type checked.

        Raises
        ------
        InputError
            Naming the first missing or mistyped field, e.g. ``solved: expected
            true or false, got 'false'``: a row is never coerced.
        """
        if not isinstance(data, dict):
            raise InputError(f"expected a JSON object, got {short_repr(data)}")
        missing = [f.name for f in fields(cls) if f.name not in data and f.name not in _ADDED_LATER]
        if missing:
            raise InputError(f"{missing[0]}: missing")
        values = {f.name: _FIELD_READERS[f.type](data[f.name], f.name) for f in fields(cls) if f.name in data}
        if "problem" not in values:  # a row written before the field was recorded
            try:
                values["problem"] = problem_name(values["scenario_json"])
            except InputError as error:
                raise InputError(f"missing, and {error}", field="problem") from None
        if values["status"] not in STATUSES:
            raise InputError(f"status: expected one of {', '.join(STATUSES)}, got {short_repr(values['status'])}")
        return cls(**values)


def problem_name(scenario_json: str) -> str:
    """The name a scenario's canonical JSON text records (``scenario_to_json`` writes it), e.g. ``crossing-circle@26``.

    Raises
    ------
    InputError
        Naming ``scenario_json`` when the text is not a JSON object with a string ``name``.
    """
    try:
        data = json.loads(scenario_json)
    except (ValueError, RecursionError):  # json.JSONDecodeError is a ValueError
        data = None
    name = data.get("name") if isinstance(data, dict) else None
    if not isinstance(name, str):
        raise InputError(f"expected a scenario as a JSON object with a string name, got {short_repr(scenario_json)}", field="scenario_json")
    return name


def _read_str(value: object, field: str) -> str:
    if not isinstance(value, str):
        raise InputError(f"{field}: expected a string, got {short_repr(value)}")
    return value


def _read_bool(value: object, field: str) -> bool:
    if not isinstance(value, bool):
        raise InputError(f"{field}: expected true or false, got {short_repr(value)}")
    return value


def _read_int(value: object, field: str) -> int:
    return integer(value, field, 0, "a non-negative integer")


def _read_count(value: object, field: str) -> int | None:
    """A non-negative JSON integer, or null for a count not taken."""
    return None if value is None else _read_int(value, field)


def _read_float(value: object, field: str) -> float:
    """A JSON number, or null for NaN (``to_json`` writes NaN as null)."""
    return math.nan if value is None else finite_float(value, field)


def _empty(value: object) -> bool:
    """An empty JSON array (a list from a file, a tuple from ``to_json`` in memory)."""
    return isinstance(value, (list, tuple)) and len(value) == 0


def _read_progress(value: object, field: str) -> tuple[tuple[float, float], ...]:
    rows = np.zeros((0, 2)) if _empty(value) else finite_array(value, field, (None, 2))
    return tuple((float(t), float(c)) for t, c in rows)


def _read_path(value: object, field: str) -> tuple[tuple[float, ...], ...]:
    rows = np.zeros((0, 0)) if _empty(value) else finite_array(value, field, (None, None))
    return tuple(tuple(float(x) for x in row) for row in rows)


_ADDED_LATER = frozenset({"motionlab_version", "problem", "overran"})
"""Fields older results.jsonl rows lack; such rows are read with the field's default, ``problem`` with the
name their ``scenario_json`` records."""

_FIELD_READERS: dict[object, Callable[[object, str], Any]] = {
    "str": _read_str,
    "bool": _read_bool,
    "int": _read_int,
    "int | None": _read_count,
    "float": _read_float,
    "tuple[tuple[float, float], ...]": _read_progress,
    "tuple[tuple[float, ...], ...]": _read_path,
}
"""``RunRecord`` field annotation -> its strict reader (annotations are strings under ``from __future__ import annotations``)."""

SCALAR_FIELDS = tuple(f.name for f in fields(RunRecord) if f.name not in ("progress", "path", "scenario_json"))
"""Columns of results.csv (the jsonl rows also carry ``progress``, ``path`` and ``scenario_json``)."""

STATUSES = ("Exact solution", "Approximate solution", "Timeout", "Crash")
"""The OMPL statuses a run records: what the planner returned, before our exact check (``Crash``: it overran)."""


def _status(result: PlanResult, invalid: bool) -> str:
    """OMPL's status of what the planner returned (``STATUSES``), before our exact check.

    A path the exact check refused (``invalid``) is one the planner returned as an exact solution:
    ``solve`` keeps such a path only when it reaches the goal or approximate solutions are allowed,
    and no benchmark run allows them (``PlannerConfig.options`` has no such setting). Its
    ``result.exact`` is false, as for every unsolved run, so it does not say what the planner claimed.
    """
    if result.solved:
        return STATUSES[0] if result.exact else STATUSES[1]
    return STATUSES[0] if invalid else STATUSES[2]


def _invalid_path(result: PlanResult) -> bool:
    """Whether the planner returned a path that fails the exact check (``solve`` keeps it as ``unverified_path``)."""
    return len(result.unverified_path) > 0


def format_params(params: dict[str, str]) -> str:
    """``{"range": "0.3", "goal_bias": "0.05"}`` -> ``"goal_bias=0.05;range=0.3"`` (sorted, one cell of results.csv)."""
    return ";".join(f"{name}={value}" for name, value in sorted(params.items()))


_RUN_FIELDS = frozenset({"key", "scenario", "problem", "config", "planner", "shortcut", "seed", "time_limit_s"})
"""Fields that come from the run itself (``RunSpec``)."""
_MEASURED_FIELDS = frozenset(
    {
        "solved", "params", "invalid_path", "status", "overran", "waypoints", "peak_rss_mb", "run_memory_mb", "worker_time_s", "motionlab_version",
        "progress", "path", "scenario_json",
    }
)
"""Fields the worker measures or derives; every other field is copied from the ``PlanResult`` of the same name."""
_RESULT_FIELDS = tuple(f.name for f in fields(RunRecord) if f.name not in _RUN_FIELDS | _MEASURED_FIELDS)
_FIELD_TYPES = {f.name: str(f.type) for f in fields(RunRecord)}
"""``RunRecord`` field name -> its annotation (a string under ``from __future__ import annotations``)."""


def _run_fields(spec: RunSpec) -> dict[str, Any]:
    """The fields of a record that come from the run itself (``_RUN_FIELDS``)."""
    return {
        "key": spec.key,
        "scenario": spec.scenario,
        "problem": spec.problem,
        "config": spec.config.name,
        "planner": spec.config.planner,
        "shortcut": spec.config.shortcut,
        "seed": spec.seed,
        "time_limit_s": spec.time_limit,
    }


def run_record(spec: RunSpec, result: PlanResult, peak_rss_mb: float, run_memory_mb: float, worker_time_s: float) -> RunRecord:
    """The record of run ``spec`` from its ``PlanResult`` and the worker's measurements (MB, MB, s).

    The planning metrics are the ``PlanResult`` fields of the same names, so a
    metric added to both classes flows through without a line here. ``solved``
    is the planner's success *and* the exact check's: a path that fails the
    check is an ``invalid_path`` failure.
    """
    invalid = _invalid_path(result)
    return RunRecord(
        **_run_fields(spec),
        solved=result.solved and not invalid,
        invalid_path=invalid,
        status=_status(result, invalid),
        waypoints=len(result.path),
        params=format_params(result.params),
        peak_rss_mb=peak_rss_mb,
        run_memory_mb=run_memory_mb,
        worker_time_s=worker_time_s,
        motionlab_version=__version__,
        progress=tuple(result.progress),
        path=tuple(tuple(row) for row in result.path.tolist()),
        scenario_json=spec.scenario_json,
        **{name: getattr(result, name) for name in _RESULT_FIELDS},
    )


_NOT_MEASURED: dict[str, Any] = {"float": math.nan, "int | None": None, "bool": False}
"""What a record of a run that overran holds in a planning metric of each type: nothing was measured."""


def overran_record(spec: RunSpec, deadline_s: float) -> RunRecord:
    """The record of run ``spec``, whose planning process was killed still busy ``deadline_s`` s after the run started.

    A failure with its own key (``overran``) and OMPL's ``Crash`` status. Its times are the
    deadline; nothing else was measured (the process took its measurements with it).
    """
    planning: dict[str, Any] = {name: _NOT_MEASURED[_FIELD_TYPES[name]] for name in _RESULT_FIELDS}
    return RunRecord(
        **_run_fields(spec),
        **{**planning, "total_time_s": deadline_s},
        solved=False,
        invalid_path=False,
        status="Crash",
        waypoints=0,
        params="",
        peak_rss_mb=math.nan,
        run_memory_mb=math.nan,
        worker_time_s=deadline_s,
        motionlab_version=__version__,
        overran=True,
        scenario_json=spec.scenario_json,
    )
