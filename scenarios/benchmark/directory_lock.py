"""One writer per benchmark directory: an exclusive ``fcntl.flock`` on a lock file inside it.

``motionlab bench`` and ``run_benchmark`` hold the lock from before they read
the directory's results until the last output is written, so two processes
on one ``--out`` never run a run twice nor overwrite each other's
benchmark.db and report.md. The holder writes its PID into the lock file; a
second process either fails at once with an error naming the directory and
that PID, or (``wait=True``, the CLI's ``--wait``) says whom it waits for and
blocks until the lock is free, then reads the results the first one left.

The lock belongs to the open file description, which is opened close-on-exec
and is never inherited by the worker processes (they are started from a
fork server or a fresh interpreter), so it ends with the process that took
it, however that process ends. The file itself stays: removing a lock file
while another process waits on it would let a third one lock a new file.
"""

from __future__ import annotations

import fcntl
import logging
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from motionlab.geometry.errors import InputError

logger = logging.getLogger(__name__)

LOCK_NAME = ".motionlab-bench.lock"
"""The lock file inside a benchmark directory."""


def _holder(fd: int) -> str:
    """The PID the current holder wrote into the lock file, or ``unknown`` (it may not have written it yet)."""
    text = os.pread(fd, 32, 0).decode("ascii", errors="replace").strip()
    return text if text.isdigit() else "unknown"


@contextmanager
def locked_directory(directory: Path, wait: bool = False, option: str = "out", wait_option: str = "wait=True") -> Iterator[Path]:
    """Hold the exclusive lock of benchmark ``directory`` (which must exist) for the ``with`` block.

    Parameters
    ----------
    directory
        The output directory.
    wait
        Block until another holder releases the lock instead of failing.
    option, wait_option
        How the caller's user names the directory and the waiting, for the error: the library's
        ``out`` and ``wait=True`` by default, a command's ``--out`` and ``--wait``.

    Raises
    ------
    InputError
        ``"out: DIR is in use by another motionlab bench (PID N); pass wait=True ..."`` when
        another process holds the lock and ``wait`` is false.
    """
    fd = os.open(directory / LOCK_NAME, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _holder(fd)
            if not wait:
                raise InputError(
                    f"{directory} is in use by another motionlab bench (PID {holder}); "
                    f"pass {wait_option} to wait for it, or choose another directory",
                    field=option,
                ) from None
            logger.warning("waiting for the motionlab bench with PID %s to finish writing %s", holder, directory)
            fcntl.flock(fd, fcntl.LOCK_EX)
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode("ascii"), 0)
        yield directory
    finally:
        os.close(fd)  # releases the lock
