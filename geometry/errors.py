"""Every motionlab error class, in the lowest layer so that every layer can raise them.

::

    MotionlabError
    ├── InputError (also a ValueError): bad user input; optional file, line, field
    │   ├── ScenarioFileError     a TOML scenario file
    │   ├── GripperEnvError       a gripper .env file
    │   ├── WorldFileError        a bug .world file
    │   ├── ScenarioError         a well-formed scenario whose start or goal is invalid
    │   ├── PlacementError        a family problem whose disks do not fit (its message names the problem)
    │   └── UnknownPlannerError   a planner name that is not registered
    ├── PlanningError (also a RuntimeError): a failure inside planning, not the input's fault
    │   └── SeedError             a second, different OMPL seed in one process
    └── LiveServerError: the live viewer could not start

The CLI turns ``InputError`` and ``OSError`` into one line and exit status 2
(the benchmark's ``RunsLost``, an ``OSError``, into status 4); anything else is
a bug and keeps its traceback (exit status 3).
"""

from __future__ import annotations


class MotionlabError(Exception):
    """Base class of every error motionlab raises on purpose."""


class InputError(MotionlabError, ValueError):
    """User input is malformed or unusable; the message says where and what was expected.

    Parameters
    ----------
    message
        What is wrong, e.g. ``"expected 5 numbers, got 4"``.
    file, line, field
        Where: the file (path or name), the 1-based line in it, and the field or
        option (``"obstacles[2].box"``, ``"--res"``). Each is optional; the ones
        given prefix the message as ``file:line: field: message``.
    """

    def __init__(self, message: str, *, file: object = None, line: int | None = None, field: str | None = None) -> None:
        self.message = message
        self.file = None if file is None else str(file)
        self.line = line
        self.field = field
        super().__init__(self._formatted())

    def _formatted(self) -> str:
        where = ""
        if self.file is not None:
            where = self.file if self.line is None else f"{self.file}:{self.line}"
            where += ": "
        if self.field is not None:
            where += f"{self.field}: "
        return where + self.message


class ScenarioFileError(InputError):
    """A TOML scenario file is malformed; the message starts with the file name and field."""


class GripperEnvError(InputError):
    """A gripper ``.env`` file is malformed; the message names the file, the line and the column."""


class WorldFileError(InputError):
    """A bug ``.world`` file is malformed; the message names the file and the line."""


class ScenarioError(InputError):
    """The scenario is well-formed but unusable, e.g. its start is in collision."""


class PlacementError(InputError):
    """A generated family problem whose disks cannot be placed; the message names the problem (``FAMILY:N@SEED``)."""


class UnknownPlannerError(InputError):
    """A planner name that is not registered; the message lists the valid names."""


class PlanningError(MotionlabError, RuntimeError):
    """Planning failed in a way that is not the input's fault (e.g. a planner broke its own contract)."""


class SamplingError(PlanningError):
    """A C-space found fewer free configurations than were asked for.

    Attributes
    ----------
    found
        The (m, d) free configurations it did find, m < the number asked for.
    """

    def __init__(self, message: str, found: object) -> None:
        super().__init__(message)
        self.found = found


class SeedError(PlanningError):
    """A second, different seed was requested in a process whose OMPL RNG is already seeded."""


class LiveServerError(MotionlabError):
    """The live server could not start (no free port, or the loop did not come up)."""
