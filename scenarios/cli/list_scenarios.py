"""``motionlab scenarios``: list the built-in scenarios and the problem families."""

from __future__ import annotations

import argparse

from motionlab.scenarios.cli.conventions import FOUND, command_parser


def register(subparsers: argparse._SubParsersAction, summary: str) -> None:
    """Add the ``scenarios`` sub-command."""
    parser = command_parser(subparsers, "scenarios", help=summary, description=summary)
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Print one line per built-in scenario, then the problem families and their seed ranges."""
    from motionlab.planning.problem import robot_of
    from motionlab.robots.disk_fleet import DiskFleet
    from motionlab.scenarios.disks.builtin import BUILDERS, INFEASIBLE, builtin_scenario
    from motionlab.scenarios.disks.families import EVALUATION_SEEDS, FAMILIES, TUNING_SEEDS

    print(f"{'name':<16} {'disks':>5} {'obstacles':>9}  feasible")
    for name in BUILDERS:
        scenario = builtin_scenario(name)
        feasible = "no" if name in INFEASIBLE else "yes"
        print(f"{name:<16} {robot_of(scenario, DiskFleet).count:>5} {len(scenario.obstacles):>9}  {feasible}")
    print(
        f"\nfamilies, by seed (FAMILY@SEED, or FAMILY:N@SEED for N disks; tuning seeds {TUNING_SEEDS.start}-{TUNING_SEEDS.stop - 1}, "
        f"evaluation seeds {EVALUATION_SEEDS.start}-{EVALUATION_SEEDS.stop - 1}):"
    )
    for family, spec in FAMILIES.items():
        print(f"  {family}{'  (infeasible)' if spec.infeasible else ''}")
    return FOUND
