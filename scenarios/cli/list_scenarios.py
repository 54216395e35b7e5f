"""``motionlab scenarios``: list the built-in scenarios."""

from __future__ import annotations

import argparse

from motionlab.scenarios.cli.conventions import FOUND, command_parser


def register(subparsers: argparse._SubParsersAction, summary: str) -> None:  # type: ignore[type-arg]
    """Add the ``scenarios`` sub-command."""
    parser = command_parser(subparsers, "scenarios", help=summary, description=summary)
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Print one line per built-in scenario."""
    from motionlab.scenarios.disks.builtin import BUILDERS, INFEASIBLE, builtin_scenario

    print(f"{'name':<16} {'disks':>5} {'obstacles':>9}  feasible")
    for name in BUILDERS:
        scenario = builtin_scenario(name)
        feasible = "no" if name in INFEASIBLE else "yes"
        print(f"{name:<16} {scenario.robot.count:>5} {len(scenario.obstacles):>9}  {feasible}")
    return FOUND
