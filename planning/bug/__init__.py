"""Bug algorithms for a point robot among simple polygonal obstacles, with exact boundary following.

One algorithm per module (``bug_a``, ``bug1``, ``bug2``); ``boundary`` holds the
shared exact geometry, ``loops`` the loops that bound the free space (obstacles
touching the world border merge with it) and ``result`` the options, result and
common driver.
``ALGORITHMS`` maps the CLI names to the functions.
"""

from __future__ import annotations

from collections.abc import Callable

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import described
from motionlab.planning.bug.bug1 import bug1
from motionlab.planning.bug.bug2 import bug2
from motionlab.planning.bug.bug_a import bug_a
from motionlab.planning.bug.result import BugOptions, BugResult
from motionlab.planning.bug.world import BugObstacle, BugWorld

ALGORITHMS: dict[str, Callable[[BugWorld, BugOptions], BugResult]] = {"bug_a": bug_a, "bug1": bug1, "bug2": bug2}
"""Bug algorithms by name."""


def run_bug(world: BugWorld, algorithm: str, options: BugOptions = BugOptions()) -> BugResult:
    """Run the bug algorithm named ``algorithm`` (a key of ``ALGORITHMS``) on ``world``.

    Raises
    ------
    InputError
        Naming ``algorithm`` if it is not a string or not a key of ``ALGORITHMS``.
    """
    if not isinstance(algorithm, str):
        raise InputError(f"algorithm: expected the name of a bug algorithm ({', '.join(ALGORITHMS)}), got {described(algorithm)}")
    if algorithm not in ALGORITHMS:
        raise InputError(f"algorithm: unknown {algorithm!r}; expected one of {', '.join(ALGORITHMS)}")
    return ALGORITHMS[algorithm](world, options)


__all__ = ["ALGORITHMS", "BugObstacle", "BugOptions", "BugResult", "BugWorld", "bug1", "bug2", "bug_a", "run_bug"]
