"""run_benchmark refuses anything but a regular file at a name it writes, before any run, as ``motionlab bench`` does.

The oracle of which names must be checked is what a first call really writes into an empty directory;
then a directory is put at each of those names in a fresh directory, and the call must refuse it before
any run (no result row) and leave the directory as it was.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from motionlab import builtin_scenario, run_benchmark
from motionlab.geometry.errors import InputError


def _call(out: Path) -> None:
    run_benchmark([builtin_scenario("empty")], ["rrtconnect"], seeds=1, time_limit=0.2, out=out)


def _tree(root: Path) -> list[str]:
    return sorted(str(path.relative_to(root)) + ("/" if path.is_dir() else "") for path in root.rglob("*"))


def test_a_directory_at_any_written_name_is_refused_before_any_run(tmp_path: Path) -> None:
    first = tmp_path / "first"
    _call(first)
    written = [str(path.relative_to(first)) for path in first.rglob("*") if path.is_file()]
    assert "report.md" in written and "logs/empty.log" in written and "results.jsonl" in written
    for name in written:
        out = tmp_path / name.replace("/", "_")
        (out / name).mkdir(parents=True)
        before = _tree(out)
        with pytest.raises(InputError, match=rf"^out: {re.escape(str(out / name))} is a directory; expected a regular file there, or nothing$"):
            _call(out)
        assert _tree(out) == before, name
