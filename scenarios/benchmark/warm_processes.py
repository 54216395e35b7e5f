"""Single-use planning processes, forked warm from a fork server, with spares forked ahead of time.

OMPL seeds once per process, so every seeded run needs a process that has
run no other plan. Starting an interpreter and importing OMPL, fcl and numba
costs about a second, so the processes come from a ``multiprocessing`` fork
server that has done that once (``motionlab.scenarios.benchmark.preload``:
the stack imported, the compiled kernels loaded, no OMPL random generator
created). A forked worker waits for one spec, runs it, sends back its record
and exits. Spares are forked ahead so the next run does not wait for a fork.

The local pool (``executors.LocalPool``) holds one ``WarmProcesses``; on Dask,
each worker holds one through a worker plugin (``dask_backend``), so a run
costs the same few milliseconds of overhead on both back ends.

Every run has a deadline (``run_deadline_s``): a planning process still
busy past it (a planner that ignores its termination condition, a C-space
callback that never returns) is killed and the run stored as a failure of
its own kind (``record.overran_record``), so no sweep waits for ever on one
run and a sweep goes on past a planner that hangs. Time this process
spends stopped (Ctrl-Z, SIGSTOP) moves the deadlines on (``waited``): a
sweep suspended and resumed is not taken for a stuck one.
"""

from __future__ import annotations

import multiprocessing
import signal
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar
from multiprocessing.connection import Connection
from multiprocessing.process import BaseProcess

from motionlab.scenarios.benchmark.record import RunRecord, overran_record
from motionlab.scenarios.benchmark.runs import RunSpec
from motionlab.scenarios.benchmark.worker import execute

PRELOAD_MODULE = "motionlab.scenarios.benchmark.preload"
"""What the fork server imports before it forks any worker."""

RUN_ALLOWANCE_S = 60.0
"""Seconds a run may take beyond twice its budget before its planning process is killed (``run_deadline_s``)."""


WAIT_SLICE_S = 1.0
"""Longest single wait for a reply (s), so that a pause of this process is noticed within about that much."""
PAUSE_GAP_S = 2.0
"""A wait that returns more than this much later than it asked (s) means the process was stopped meanwhile."""

REAP_WAIT_S = 5.0
"""Seconds ``WarmProcesses.close`` waits for a released worker to exit before it kills it."""

_T = TypeVar("_T")


def waited(wait: Callable[[float], _T], seconds: float) -> tuple[_T, float]:
    """``wait(seconds)``, and how long this process was stopped during it (s): the lateness beyond ``PAUSE_GAP_S``, else 0.

    A process stopped with Ctrl-Z or SIGSTOP keeps its monotonic clock running, and its waits return late
    once it is resumed; the runs it was waiting for were stopped too (Ctrl-Z stops the whole process group),
    so their deadlines move on by that time.
    """
    start = time.monotonic()
    result = wait(seconds)
    late = time.monotonic() - start - seconds
    return result, (late if late > PAUSE_GAP_S else 0.0)


def before_deadline(attempt: Callable[[float], _T | None], deadline: float, kill: Callable[[], None]) -> tuple[_T | None, float]:
    """The first result of ``attempt(seconds)`` that is not None, tried in waits of at most ``WAIT_SLICE_S``, and the deadline.

    ``deadline`` (``time.monotonic()``) moves on by the time this process spends stopped (``waited``).
    At the deadline ``kill()`` is called and the result is None. ``attempt`` is always tried at least
    once, with no wait if the deadline has passed already.
    """
    while True:
        result, paused = waited(attempt, max(0.0, min(WAIT_SLICE_S, deadline - time.monotonic())))
        deadline += paused
        if result is not None:
            return result, deadline
        if time.monotonic() >= deadline:
            kill()
            return None, deadline


def run_deadline_s(spec: RunSpec) -> float:
    """Wall-clock seconds ``spec``'s run may take in its planning process: twice its budget plus ``RUN_ALLOWANCE_S``.

    The solve gets the budget and a shortcut step at most the budget again;
    the allowance covers rebuilding the scenario, the set-up outside the
    budget and measuring the path, which take well under a second on the
    built-in and family problems.
    """
    return 2.0 * spec.time_limit + RUN_ALLOWANCE_S


def _serve_one(conn: Connection) -> None:
    """Body of a worker: wait for one spec, run it, send back ("ok", record) or ("error", exception)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C goes to the process group; the parent decides
    try:
        spec = conn.recv()
    except EOFError:
        return  # a spare that was never used
    try:
        reply: tuple[str, object] = ("ok", execute(spec))
    except Exception as error:  # noqa: BLE001 - shipped to the parent and re-raised there
        reply = ("error", error)
    try:
        conn.send(reply)
    except (BrokenPipeError, EOFError):
        return  # the parent is gone (killed): nobody wants the record
    except Exception:  # noqa: BLE001 - the exception itself did not pickle
        conn.send(("error", RuntimeError(repr(reply[1]))))


@dataclass
class Worker:
    """A forked worker process, the parent's end of its pipe, and when its run must end (``time.monotonic()``; inf until it has one)."""

    process: BaseProcess
    conn: Connection
    deadline: float = float("inf")

    def start(self, spec: RunSpec) -> None:
        """Send ``spec`` to the worker; its run must end within ``run_deadline_s(spec)`` from now."""
        self.deadline = time.monotonic() + run_deadline_s(spec)
        self.conn.send(spec)


class WorkerDied(RuntimeError):
    """A worker process ended without sending a record."""


def died(spec: RunSpec, exit_code: int | None) -> WorkerDied:
    """The error for ``spec``'s run, whose process exited with ``exit_code`` (negative: the signal) without a record."""
    return WorkerDied(f"benchmark worker died (exit code {exit_code}) running {spec.described}")


def overrun_message(spec: RunSpec, record: RunRecord) -> str:
    """One line for the user about ``spec``'s run, which overran (``record.overran``; its times are the deadline)."""
    allowance = record.total_time_s - 2.0 * spec.time_limit
    return (
        f"{spec.described} was still busy {record.total_time_s:g} s after it started, with a {spec.time_limit:g} s budget "
        f"(a run may take twice its budget plus {allowance:g} s): its planning process was killed, and the run is stored "
        "as a failure (overran)"
    )


class WarmProcesses:
    """Forks warm single-use workers and keeps spares; thread-safe."""

    def __init__(self) -> None:
        self._context = multiprocessing.get_context("forkserver")
        self._context.set_forkserver_preload([PRELOAD_MODULE])
        self._spares: deque[Worker] = deque()
        self._exited: list[BaseProcess] = []
        self._lock = threading.Lock()

    @property
    def spares(self) -> int:
        """Workers forked ahead and waiting for a spec."""
        return len(self._spares)

    def _fork(self) -> Worker:
        ours, theirs = self._context.Pipe()
        process = self._context.Process(target=_serve_one, args=(theirs,), daemon=True)
        process.start()
        theirs.close()
        return Worker(process, ours)

    def warm(self, spares: int) -> None:
        """Fork workers until ``spares`` wait for a spec (the first fork also starts the fork server)."""
        with self._lock:
            while len(self._spares) < spares:
                self._spares.append(self._fork())

    def take(self, spares: int) -> Worker:
        """A warm worker (a spare if there is one), after which ``spares`` spares are kept forked."""
        with self._lock:
            worker = self._spares.popleft() if self._spares else self._fork()
        self.warm(spares)
        return worker

    def collect(self, worker: Worker, spec: RunSpec) -> RunRecord:
        """The record ``worker`` sends for ``spec`` (blocks until it does, at most until the run's deadline); re-raises the worker's exception.

        A worker still running at the deadline, or still sending its record then, is killed, and the run's
        record is one that overran (``record.overran_record``).

        Raises
        ------
        WorkerDied
            If the worker exits without a record, or in the middle of sending it (killed, or crashed in C code).
        """
        try:
            reply = self._receive(worker) if self._await_reply(worker) else None
            if reply is None:
                return overran_record(spec, run_deadline_s(spec))
            status, payload = reply
        except (EOFError, OSError):  # exited before or while replying
            worker.process.join()
            raise died(spec, worker.process.exitcode) from None
        finally:
            self.retire(worker)
        if status == "error":
            raise payload
        return payload

    @staticmethod
    def _await_reply(worker: Worker) -> bool:
        """True once ``worker`` has replied or exited; False, having killed it, at its deadline (moved on by pauses, ``waited``)."""
        replied, worker.deadline = before_deadline(lambda seconds: worker.conn.poll(seconds) or None, worker.deadline, worker.process.kill)
        return replied is not None

    @staticmethod
    def _receive(worker: Worker) -> tuple[str, Any] | None:
        """The reply ``worker`` has begun to send, or None if it is unread at the deadline (at least ``REAP_WAIT_S`` from now): it is then killed.

        A worker stopped in the middle of a reply larger than the pipe's buffer (a long path) would leave
        ``recv`` waiting for the rest for ever; killing it ends the read with EOF.
        """
        fired = threading.Event()

        def kill() -> None:
            fired.set()
            worker.process.kill()

        timer = threading.Timer(max(worker.deadline - time.monotonic(), REAP_WAIT_S), kill)
        timer.start()
        try:
            reply: tuple[str, Any] = worker.conn.recv()
        except (EOFError, OSError):  # OSError: the end of the pipe came in the middle of a reply
            if fired.is_set():
                return None
            raise
        finally:
            timer.cancel()
        return reply

    def run(self, spec: RunSpec, spares: int = 1) -> RunRecord:
        """Run ``spec`` in a warm worker and return its record, keeping ``spares`` spares forked."""
        worker = self.take(spares)
        worker.start(spec)
        return self.collect(worker, spec)

    def retire(self, worker: Worker, stop: bool = False) -> None:
        """Close ``worker``'s pipe (killing its process first if ``stop``: SIGKILL, which a stopped process cannot hold back); it is reaped by ``close``."""
        if stop:
            worker.process.kill()
        worker.conn.close()
        with self._lock:
            self._exited = [p for p in self._exited if p.is_alive()] + [worker.process]

    def close(self) -> None:
        """Release the spares (each sees EOF and exits) and reap every worker, killing any still there after ``REAP_WAIT_S``."""
        with self._lock:
            spares, self._spares = list(self._spares), deque()
            exited, self._exited = self._exited + [w.process for w in spares], []
        for spare in spares:
            spare.conn.close()
        for process in exited:
            process.join(REAP_WAIT_S)
            if process.is_alive():  # stopped (SIGSTOP) before it could see EOF or exit
                process.kill()
                process.join()
