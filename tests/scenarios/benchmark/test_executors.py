"""The same seeds give the same runs on the local pool and on a real 2-worker Dask LocalCluster."""

from __future__ import annotations

import pytest

from motionlab.scenarios.benchmark.dask_backend import DaskBackend, run_in_subprocess
from motionlab.scenarios.benchmark.executors import LocalPool
from motionlab.scenarios.benchmark.runs import build_runs, parse_config, spec_to_json
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.disks.builtin import builtin_scenario

DETERMINISTIC = ("solved", "exact", "path", "length", "raw_length", "min_clearance", "state_checks", "edge_checks", "roadmap_vertices", "roadmap_edges", "waypoints")
"""Fields fixed by the seed for planners that stop at their first solution (times and memory are not)."""


def _specs() -> list:
    # RRT and RRT-Connect are single-threaded and stop at their first solution, so a seed fixes their whole run.
    # Every run must solve: a run that times out depends on the clock, not only on the seed.
    return build_runs([builtin_scenario("empty")], [parse_config("rrt"), parse_config("rrtconnect+shortcut")], 3, 2.0)


def _fingerprint(record: RunRecord) -> tuple:
    return tuple(getattr(record, name) for name in DETERMINISTIC)


@pytest.fixture(scope="module")
def local_records() -> dict[str, RunRecord]:
    pool = LocalPool(2)
    try:
        return {r.key: r for r in pool.run(_specs())}
    finally:
        pool.close()


def test_local_pool_runs_every_spec_once(local_records: dict[str, RunRecord]) -> None:
    assert sorted(local_records) == sorted(s.key for s in _specs())
    assert all(r.solved for r in local_records.values())


def test_dask_local_cluster_gives_identical_results(local_records: dict[str, RunRecord]) -> None:
    backend = DaskBackend("local", jobs=2)
    try:
        assert backend.jobs == 2
        dask_records = {r.key: r for r in backend.run(_specs())}
    finally:
        backend.close()
    assert dask_records.keys() == local_records.keys()
    for key, record in local_records.items():
        assert _fingerprint(dask_records[key]) == _fingerprint(record)


def test_fresh_interpreter_matches_forked_worker(local_records: dict[str, RunRecord]) -> None:
    spec = _specs()[1]
    again = RunRecord.from_json(run_in_subprocess(spec_to_json(spec)))
    assert _fingerprint(again) == _fingerprint(local_records[spec.key])


def test_unreachable_scheduler_is_one_clear_error() -> None:
    with pytest.raises(ValueError, match="--dask: cannot connect to a Dask scheduler at 'tcp://127.0.0.1:9'"):
        DaskBackend("tcp://127.0.0.1:9", jobs=1)
