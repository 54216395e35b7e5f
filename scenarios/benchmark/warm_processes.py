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
"""

from __future__ import annotations

import multiprocessing
import signal
import threading
from collections import deque
from dataclasses import dataclass
from multiprocessing.connection import Connection
from multiprocessing.process import BaseProcess

from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.runs import RunSpec
from motionlab.scenarios.benchmark.worker import execute

PRELOAD_MODULE = "motionlab.scenarios.benchmark.preload"
"""What the fork server imports before it forks any worker."""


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
    """A forked worker process and the parent's end of its pipe."""

    process: BaseProcess
    conn: Connection


class WorkerDied(RuntimeError):
    """A worker process ended without sending a record."""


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
        """The record ``worker`` sends for ``spec`` (blocks until it does); re-raises the worker's exception.

        Raises
        ------
        WorkerDied
            If the worker exits without a record (killed, or crashed in C code).
        """
        try:
            status, payload = worker.conn.recv()
        except EOFError:
            worker.process.join()
            raise WorkerDied(
                f"benchmark worker died (exit code {worker.process.exitcode}) running {spec.config.name} "
                f"on {spec.scenario} with seed {spec.seed}"
            ) from None
        finally:
            self.retire(worker)
        if status == "error":
            raise payload
        return payload

    def run(self, spec: RunSpec, spares: int = 1) -> RunRecord:
        """Run ``spec`` in a warm worker and return its record, keeping ``spares`` spares forked."""
        worker = self.take(spares)
        worker.conn.send(spec)
        return self.collect(worker, spec)

    def retire(self, worker: Worker, stop: bool = False) -> None:
        """Close ``worker``'s pipe (terminating its process first if ``stop``); it is reaped by ``close``."""
        if stop:
            worker.process.terminate()
        worker.conn.close()
        with self._lock:
            self._exited = [p for p in self._exited if p.is_alive()] + [worker.process]

    def close(self) -> None:
        """Release the spares (each sees EOF and exits) and reap every worker."""
        with self._lock:
            spares, self._spares = list(self._spares), deque()
            exited, self._exited = self._exited + [w.process for w in spares], []
        for spare in spares:
            spare.conn.close()
        for process in exited:
            process.join()
