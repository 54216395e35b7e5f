"""``--force``: the one flag that lifts the work limit of ``motionlab.geometry.budget`` (never the memory limit)."""

from __future__ import annotations

import argparse

from motionlab.geometry.budget import WORK_LIMIT_S


def add_force_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--force`` to a command that checks its estimated cost before starting."""
    parser.add_argument(
        "--force",
        action="store_true",
        help=f"run even if the estimated work exceeds {WORK_LIMIT_S / 3600:g} h of one core (the memory limit stays)",
    )
