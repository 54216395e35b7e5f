"""results.jsonl and results.csv: one complete row per finished run, resumable.

Each record is appended with a single ``os.write`` of a whole line to each
file, so an interrupt (Ctrl-C, SIGKILL) between runs or during a run leaves
only complete rows. ``results.jsonl`` is the source of truth: opening a store
reads its complete, well-formed lines, drops anything else (a torn last line
after a power loss, say), and rewrites both files atomically (temporary file
plus ``os.replace``) from those rows before new rows are appended.
"""

from __future__ import annotations

import csv
import io
import json
import logging
import os
from collections.abc import Iterable
from pathlib import Path

from motionlab.scenarios.benchmark.record import SCALAR_FIELDS, RunRecord

logger = logging.getLogger(__name__)

JSONL_NAME = "results.jsonl"
CSV_NAME = "results.csv"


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
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def read_records(path: Path) -> dict[str, RunRecord]:
    """Complete, well-formed rows of a results.jsonl file by key (first occurrence wins)."""
    records: dict[str, RunRecord] = {}
    if not path.exists():
        return records
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(keepends=True), start=1):
        try:
            if not line.endswith("\n"):
                raise ValueError("no line end")
            record = RunRecord.from_json(json.loads(line))
        except (ValueError, KeyError, TypeError) as error:
            logger.warning("%s:%d: dropping an incomplete or malformed row (%s)", path, number, error)
            continue
        records.setdefault(record.key, record)
    return records


class ResultStore:
    """The result files of one output directory.

    Parameters
    ----------
    directory
        Created if missing; existing results in it are kept and reported by ``records``.
    """

    def __init__(self, directory: Path) -> None:
        directory.mkdir(parents=True, exist_ok=True)
        self.jsonl_path = directory / JSONL_NAME
        self.csv_path = directory / CSV_NAME
        self.records = read_records(self.jsonl_path)
        _atomic_write(self.jsonl_path, "".join(_json_line(r) for r in self.records.values()))
        _atomic_write(self.csv_path, _csv_text(self.records.values(), header=True))

    def append(self, record: RunRecord) -> None:
        """Append one finished run to both files (one ``write`` call per file)."""
        for path, text in ((self.jsonl_path, _json_line(record)), (self.csv_path, _csv_text([record], header=False))):
            fd = os.open(path, os.O_WRONLY | os.O_APPEND)
            try:
                os.write(fd, text.encode("utf-8"))
            finally:
                os.close(fd)
        self.records[record.key] = record
