"""results.jsonl and results.csv: one complete row per finished run, resumable.

``results.jsonl`` is the source of truth and is only ever appended to: each
record is one ``os.write`` of a whole line, so an interrupt (Ctrl-C,
SIGKILL) between runs or during a run leaves only complete rows, and no
byte a user or an earlier run wrote is ever deleted. Opening a store reads
the readable rows; a row that is not UTF-8, not JSON, or has a missing or
mistyped field (``"solved": "false"``) is skipped with a warning naming
``file:line``, and stays in the file. A torn last line (a crash mid-write)
gets its line end first, so new rows start on their own line.
``results.csv`` holds the readable rows' scalar fields; it is rewritten
atomically (temporary file plus ``os.replace``) when the store opens and
appended to with each record. A Ctrl-C that arrives between a record's two
writes is held until both are done, so it never leaves the files disagreeing
(a SIGKILL there can cut the CSV's last row; the next open rewrites it).

The store assumes one writer per directory (``directory_lock``).
"""

from __future__ import annotations

import csv
import io
import json
import logging
import os
import signal
import tempfile
import threading
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.record import SCALAR_FIELDS, RunRecord
from motionlab.scenarios.problems.input_file import input_path, read_input_bytes

logger = logging.getLogger(__name__)

JSONL_NAME = "results.jsonl"
CSV_NAME = "results.csv"
MAX_RESULTS_BYTES = 2**30
"""Largest results.jsonl read (1 GiB, about 300k runs): larger than hand-written inputs, since bench writes it."""


def _json_line(record: RunRecord) -> str:
    return json.dumps(record.to_json(), allow_nan=False) + "\n"


def _csv_text(rows: Iterable[RunRecord], header: bool) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    if header:
        writer.writerow(SCALAR_FIELDS)
    for record in rows:
        data = record.to_json()
        writer.writerow(["" if data[name] is None else data[name] for name in SCALAR_FIELDS])
    return buffer.getvalue()


def _atomic_write(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _row(line: bytes) -> RunRecord:
    """One results.jsonl line (without its line end) as a record; ``ValueError`` says what is wrong."""
    try:
        text = line.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ValueError(f"not UTF-8 text (byte {error.start} is {line[error.start]:#04x})") from None
    try:
        data = json.loads(text)
    except RecursionError:
        raise ValueError("nested too deeply") from None
    except json.JSONDecodeError as error:
        raise ValueError(f"not JSON ({error.msg} at column {error.colno})") from None
    try:
        return RunRecord.from_json(data)
    except InputError as error:
        raise ValueError(str(error)) from None


def read_records(path: Path | str) -> dict[str, RunRecord]:
    """The readable rows of a results.jsonl file (a ``Path`` or a string) by key (first occurrence wins); missing file: none.

    Raises
    ------
    InputError
        If ``path`` is neither a string nor a path (naming ``path``), is not a regular file, or is larger
        than ``MAX_RESULTS_BYTES``.
    """
    path = input_path(path, "results file")
    if not path.exists():
        return {}
    data = read_input_bytes(path, "results file", limit=MAX_RESULTS_BYTES)
    lines = data.split(b"\n")
    records: dict[str, RunRecord] = {}
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            if number == len(lines):
                raise ValueError("incomplete: no line end (cut off while it was written?)")
            record = _row(line)
        except ValueError as error:
            logger.warning("%s:%d: skipping an unreadable row (%s); its bytes stay in the file", path, number, error)
            continue
        records.setdefault(record.key, record)
    return records


def _append(path: Path, text: str) -> None:
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_CLOEXEC, 0o644)
    try:
        os.write(fd, text.encode("utf-8"))
    finally:
        os.close(fd)


@contextmanager
def _ctrl_c_held() -> Iterator[None]:
    """Hold a SIGINT that arrives inside the block, then deliver it to the handler that was in place.

    Only the main thread gets ``KeyboardInterrupt`` and may set handlers, so
    elsewhere (and under a handler not set from Python) the block runs as is.
    """
    previous = signal.getsignal(signal.SIGINT)
    if threading.current_thread() is not threading.main_thread() or previous is None:
        yield
        return
    held: list[int] = []
    signal.signal(signal.SIGINT, lambda signum, _frame: held.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if held:
            signal.raise_signal(signal.SIGINT)


class ResultStore:
    """The result files of one output directory.

    Parameters
    ----------
    directory
        Created if missing; existing readable results in it are kept and reported by ``records``.
    """

    def __init__(self, directory: Path) -> None:
        directory.mkdir(parents=True, exist_ok=True)
        self.jsonl_path = directory / JSONL_NAME
        self.csv_path = directory / CSV_NAME
        self.records = read_records(self.jsonl_path)
        if self.jsonl_path.exists() and self.jsonl_path.stat().st_size:
            with self.jsonl_path.open("rb") as handle:
                handle.seek(-1, os.SEEK_END)
                torn = handle.read(1) != b"\n"
            if torn:
                _append(self.jsonl_path, "\n")
        _atomic_write(self.csv_path, _csv_text(self.records.values(), header=True))

    def append(self, record: RunRecord) -> None:
        """Append one finished run to both files (one ``write`` call per file, Ctrl-C held in between)."""
        with _ctrl_c_held():
            _append(self.jsonl_path, _json_line(record))
            _append(self.csv_path, _csv_text([record], header=False))
            self.records[record.key] = record
