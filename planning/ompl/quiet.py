"""Silencing OMPL's own log for one call whose outcome motionlab reports itself.

OMPL prints its errors straight to stderr. Around a call whose failure
motionlab turns into one clear error of its own (a planner that cannot plan
in the space), or whose message would mislead (reseeding after a probe made
a generator), that print would be a second, rawer line for the same thing.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from motionlab.planning.ompl import ou


@contextmanager
def ompl_silenced() -> Iterator[None]:
    """Run the body with OMPL's log level at ``LOG_NONE``, then restore the level it had."""
    previous = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)
    try:
        yield
    finally:
        ou.setLogLevel(previous)
