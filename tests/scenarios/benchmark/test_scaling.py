"""The N-disk scaling study: valid random problems, the stopping rule, and a real tiny study."""

from __future__ import annotations

import math
from collections.abc import Generator, Sequence
from pathlib import Path

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.runs import RunSpec, parse_config
from motionlab.scenarios.benchmark.scaling import ScalingOptions, run_scaling, scaling_scenario, scaling_specs
from motionlab.scenarios.benchmark.store import ResultStore, read_records
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.cli import main


@pytest.mark.parametrize("disks", [2, 5, 9])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_random_problems_are_collision_free(disks: int, seed: int) -> None:
    options = ScalingOptions()
    scenario = scaling_scenario(disks, seed, options)
    r = options.radius
    for q in (scenario.start, scenario.goal):
        c = q.reshape(disks, 2)
        assert np.all((c >= r) & (c <= 1 - r))
        assert np.all(np.linalg.norm(c - 0.5, axis=1) >= r + options.obstacle_radius)
        gaps = np.linalg.norm(c[:, None] - c[None], axis=2) + np.eye(disks) * 10
        assert gaps.min() >= 2 * r
    assert scaling_scenario(disks, seed, options).start.tolist() == scenario.start.tolist()  # reproducible


class _FakeBackend:
    """Solves every run with at most ``solvable`` disks; records what it was asked to run."""

    jobs = 1

    def __init__(self, solvable: int) -> None:
        self.solvable = solvable
        self.asked: list[RunSpec] = []

    def run(self, specs: Sequence[RunSpec]) -> Generator[RunRecord, None, None]:
        for spec in specs:
            self.asked.append(spec)
            disks = int(spec.scenario.split("_")[0])
            solved = disks <= self.solvable
            value = 1.0 if solved else math.nan
            yield RunRecord(
                key=spec.key,
                scenario=spec.scenario,
                problem=spec.problem,
                config=spec.config.name,
                planner=spec.config.planner,
                shortcut=spec.config.shortcut,
                seed=spec.seed,
                time_limit_s=spec.time_limit,
                solved=solved,
                exact=solved,
                verified=solved,
                invalid_path=False,
                status="Exact solution" if solved else "Timeout",
                time_to_first_solution_s=value,
                total_time_s=0.1,
                simplify_time_s=0.0,
                first_solution_cost=value,
                final_cost=value,
                raw_length=value,
                length=value,
                smoothness_rad=value,
                min_clearance=value,
                waypoints=2 if solved else 0,
                roadmap_vertices=1,
                roadmap_edges=1,
                state_checks=1,
                edge_checks=1,
                sampled_states=0,
                optimizing=spec.config.optimizing,
                setup_s=0.0,
                params="",
                peak_rss_mb=1.0,
                run_memory_mb=0.0,
                worker_time_s=0.1,
            )

    def close(self) -> None:
        pass


def test_study_stops_at_the_first_collapsed_n(tmp_path: Path) -> None:
    backend = _FakeBackend(solvable=4)
    result = run_scaling([parse_config("rrt")], 3, 0.1, ResultStore(tmp_path), backend, ScalingOptions(max_disks=9), show_progress=False)
    assert list(result.disk_counts.values()) == [2, 3, 4, 5]
    assert result.collapsed
    assert [s.success_rate for s in result.summaries] == [1.0, 1.0, 1.0, 0.0]
    assert len(backend.asked) == 4 * 3


def test_study_stops_at_max_disks_without_collapse(tmp_path: Path) -> None:
    result = run_scaling([parse_config("rrt")], 2, 0.1, ResultStore(tmp_path), _FakeBackend(solvable=99), ScalingOptions(max_disks=4), show_progress=False)
    assert list(result.disk_counts.values()) == [2, 3, 4] and not result.collapsed


def test_scaling_specs_use_one_problem_per_seed() -> None:
    specs = scaling_specs(3, [parse_config("rrt"), parse_config("prm")], 2, 0.5, ScalingOptions())
    assert len(specs) == 4 and len({s.scenario_json for s in specs}) == 2
    assert {s.scenario for s in specs} == {"3_disks"}


def test_scaling_cli_writes_plot_and_report(tmp_path: Path) -> None:
    argv = ["bench", "--scaling", "--max-disks", "3", "--planners", "rrtconnect", "--seeds", "2", "--time", "0.3"]
    assert main([*argv, "--jobs", "2", "--out", str(tmp_path), "--quiet"]) == 0
    assert (tmp_path / "scaling.png").read_bytes()[:4] == b"\x89PNG"
    report = (tmp_path / "report.md").read_text()
    assert "## N-disk scaling" in report and "| 2 | " in report and "| 3 | " in report
    assert {r.scenario for r in read_records(tmp_path / "results.jsonl").values()} == {"2_disks", "3_disks"}


def test_scaling_specs_that_cannot_fit_in_memory_are_refused_before_any_problem_is_drawn() -> None:
    # A trillion seeds drew random problems, one by one, before anything was checked.
    with pytest.raises(InputError, match=r"^seeds: 2,000,000,000,000 runs \(1,000,000,000,000 seeds x 2 planners at 3 disks\) of 0\.5 s needs ~"):
        scaling_specs(3, [parse_config("rrt"), parse_config("prm")], 10**12, 0.5, ScalingOptions())
