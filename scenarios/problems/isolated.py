"""``plan_isolated``: one seeded plan in a fresh warm process, so a seed means the same in a loop as in a new shell.

OMPL seeds its generators once per process (``motionlab.planning.ompl.solve``),
so a second seeded ``plan`` in one process is refused. ``plan_isolated`` runs
each call in its own worker process instead, forked from the benchmark's
warm fork server (``motionlab.scenarios.benchmark.preload``: the planning
stack imported and the kernels loaded, no OMPL generator created yet), and
returns that worker's ``PlanResult``. The first call starts the server
(about a second); later calls cost a fork and a pipe round trip.

The problem (scenario or C-space), the options and the planner are sent to
the worker by pickling: a C-space class must be importable by the worker
(defined in a module, not inside a function), and a planner added with
``register_planner`` must be registered on import of such a module too.
As with any ``multiprocessing`` fork server, the worker imports the main
script, so a script calling ``plan_isolated`` keeps its top-level code under
``if __name__ == "__main__":`` (notebooks need nothing).
"""

from __future__ import annotations

import functools
import multiprocessing
import pickle
from collections.abc import Mapping
from multiprocessing.connection import Connection
from multiprocessing.context import ForkServerContext
from multiprocessing.reduction import ForkingPickler
from typing import Any

from motionlab.geometry.errors import InputError, PlanningError
from motionlab.geometry.types import Array
from motionlab.planning.cspace.protocol import CSpace
from motionlab.planning.ompl.options import PlanOptions
from motionlab.planning.ompl.planner_params import ParamValue
from motionlab.planning.problem import Scenario
from motionlab.planning.result import PlanResult
from motionlab.scenarios.problems.plan import plan

PRELOAD_MODULE = "motionlab.scenarios.benchmark.preload"


@functools.cache
def _context() -> ForkServerContext:
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload([PRELOAD_MODULE])
    return context


def _plan_in_child(conn: Connection, sent: dict[str, bytes]) -> None:
    try:
        values = {field: _rebuilt(field, data) for field, data in sent.items()}
        problem, planner = values.pop("problem"), values.pop("planner")
        reply: tuple[str, object] = ("ok", plan(problem, planner, **values))
    except BaseException as error:  # noqa: BLE001 - shipped to the caller and re-raised there
        reply = ("error", error)
    conn.send(reply)
    conn.close()


def _rebuilt(field: str, data: bytes) -> Any:
    """Unpickle argument ``field`` in the worker, or raise ``InputError`` naming it.

    A class defined under the main script's ``if __name__ == "__main__":`` pickles in the caller but does not
    exist in the worker, which imports the script without running that block; unpickled by ``Process.start``,
    it killed the worker with a traceback on its stderr.
    """
    try:
        return pickle.loads(data)
    except Exception as error:  # noqa: BLE001 - whatever the user's class raises on unpickling
        raise InputError(
            f"cannot be rebuilt in the worker process ({error}); define it at the top level of a module the worker "
            "can import, not under `if __name__ == '__main__':`",
            field=field,
        ) from None


def _sendable(value: object, field: str) -> bytes:
    """``value`` pickled as the worker will receive it; ``InputError`` naming ``field`` if it does not pickle.

    ``Process.start`` raised pickle's own error (``Can't pickle <function <lambda>>: attribute lookup ... failed``).
    """
    try:
        return bytes(ForkingPickler.dumps(value))
    except (pickle.PicklingError, AttributeError, TypeError) as error:
        raise InputError(
            f"cannot be sent to the worker process ({error}); define it at the top level of a module the worker can import",
            field=field,
        ) from None


def plan_isolated(
    problem: Scenario | CSpace,
    planner: str = "rrtconnect",
    time_limit: float = 5.0,
    seed: int | None = None,
    shortcut: bool = False,
    options: PlanOptions = PlanOptions(),
    params: Mapping[str, ParamValue] | None = None,
    *,
    start: Array | None = None,
    goal: Array | None = None,
) -> PlanResult:
    """``plan`` with the same arguments, run in a fresh worker process; the same seed gives the same result every call.

    Raises
    ------
    InputError
        Naming the argument that cannot be sent to the worker (a lambda, a class defined inside a function)
        or rebuilt there (a class defined under the script's ``if __name__ == "__main__":``).
    Exception
        Whatever ``plan`` raised in the worker (``InputError``, ``PlanningError``, a hook's own error).
    PlanningError
        If the worker died without an answer.
    """
    arguments = {"time_limit": time_limit, "seed": seed, "shortcut": shortcut, "options": options,
                 "params": params, "start": start, "goal": goal}  # checked by plan() in the worker, as given
    sent = {field: _sendable(value, field) for field, value in (("problem", problem), ("planner", planner), *arguments.items())}
    context = _context()
    ours, theirs = context.Pipe(duplex=False)
    worker = context.Process(target=_plan_in_child, args=(theirs, sent), daemon=True)
    worker.start()
    theirs.close()
    try:
        status, payload = ours.recv()
    except EOFError:
        worker.join()
        raise PlanningError(
            f"plan_isolated: the worker process died (exit code {worker.exitcode}) without a result; "
            "a script that calls plan_isolated must keep its top-level code under `if __name__ == '__main__':`"
        ) from None
    finally:
        ours.close()
    worker.join()
    if status == "error":
        raise payload
    return payload
