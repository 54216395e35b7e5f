"""Benchmark: the differential drive in the room, SE(2) lattice search vs OMPL planners, in one run.

Run ``python -m motionlab.scenarios.ddrive.bench [--time S] [--seed K]``. Prints, for
the lattice at resolutions 0.1 and 0.05 (A* and Dijkstra, sampled and swept
edges) and for every registered OMPL planner (each in a fresh process,
``plan_isolated``, since OMPL seeds once per process): status, time (the
lattice's wall time, its up-front checks included; a planner's planning
time, its set-up excluded as from its budget), path length
(mean wheel travel), vertex/state checks, edge checks, lattice expansions or
roadmap vertices, and the time ratio
against the baseline (lattice A*, resolution 0.1, sampled edges). Every path
is converted to wheel commands and its simulated sweep re-checked.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import dataclass

from motionlab.planning.lattice.wheel_commands import commands_are_free, dd_path_follow
from motionlab.planning.lattice.search import LatticeOptions, lattice_search
from motionlab.scenarios.problems.isolated import plan_isolated
from motionlab.planning.ompl.planners import PLANNERS
from motionlab.planning.problem import robot_of
from motionlab.robots.diff_drive import DiffDrive
from motionlab.scenarios.ddrive.room import load_ddrive_scenario, room_cspace


@dataclass(frozen=True)
class Row:
    """One benchmark measurement."""

    method: str
    status: str
    seconds: float
    length: float
    vertex_checks: int
    edge_checks: int
    graph_size: int | None
    follow_free: bool


def run_benchmark(time_limit: float, seed: int) -> list[Row]:
    """Measure every method once on the built-in room."""
    room = load_ddrive_scenario()
    space = room_cspace(room)
    robot = robot_of(room, DiffDrive)
    rows = []
    for res in (0.1, 0.05):
        for algorithm in ("astar", "dijkstra"):
            for edge_check in ("sampled", "swept"):
                r = lattice_search(room, LatticeOptions(resolution=res, algorithm=algorithm, edge_check=edge_check))
                free = commands_are_free(space, r.path[0], dd_path_follow(r.path, robot))
                name = f"grid {algorithm} res={res:g} {edge_check}"
                rows.append(Row(name, r.status, r.seconds, r.cost, r.vertex_checks, r.edge_checks, r.expansions, free))
    for planner in PLANNERS:
        result = plan_isolated(room, planner, time_limit=time_limit, seed=seed)
        seconds = result.total_time_s
        free = result.solved and commands_are_free(space, result.path[0], dd_path_follow(result.path, robot))
        status = "solved" if result.solved else "unsolved"
        checks = (result.state_checks, result.edge_checks, result.roadmap_vertices)
        rows.append(Row(f"ompl {planner}", status, seconds, result.length, *checks, free))
    return rows


def format_rows(rows: Sequence[Row]) -> list[str]:
    """A Markdown table; time ratios are against the first row."""
    base = rows[0].seconds
    lines = [
        "| method | status | time (s) | x baseline | length | vertex/state checks | edge checks "
        "| expansions / roadmap vertices | wheel commands swept free |",
        "|---|---|---:|---:|---:|---:|---:|---:|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r.method} | {r.status} | {r.seconds:.3f} | {r.seconds / base:.2f} | {r.length:.3f} | "
            f"{r.vertex_checks} | {r.edge_checks} | {'-' if r.graph_size is None else r.graph_size} | {'yes' if r.follow_free else 'no'} |"
        )
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time", type=float, default=5.0, help="OMPL time budget per planner (s, default 5)")
    parser.add_argument("--seed", type=int, default=1, help="OMPL seed (default 1)")
    args = parser.parse_args(argv)
    print("\n".join(format_rows(run_benchmark(args.time, args.seed))))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
