"""``read_input_text``: real directories, devices, FIFOs and oversized files are refused by name, without blocking."""

from __future__ import annotations

import os
import threading
from pathlib import Path

import pytest

from motionlab.geometry.errors import InputError, ScenarioFileError
from motionlab.scenarios.problems.input_file import MAX_INPUT_BYTES, read_input_text


def call_with_deadline(function, *args, seconds: float = 20.0):
    """Run ``function(*args)`` in a thread; fail if it has not returned or raised after ``seconds``."""
    outcome: dict[str, object] = {}

    def target() -> None:
        try:
            outcome["value"] = function(*args)
        except BaseException as error:  # noqa: BLE001 - handed to the test
            outcome["error"] = error

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    thread.join(seconds)
    assert not thread.is_alive(), f"{function.__name__} blocked for {seconds} s"
    return outcome


def test_a_regular_file_is_read(tmp_path: Path) -> None:
    path = tmp_path / "ok.toml"
    path.write_text("name = 'é'\n", encoding="utf-8")
    assert read_input_text(path, "scenario file") == "name = 'é'\n"


@pytest.mark.parametrize(
    ("make", "kind"),
    [
        (lambda tmp: tmp, "a directory"),
        (lambda tmp: Path("/dev/zero"), "a character device"),
        (lambda tmp: (os.mkfifo(tmp / "pipe.toml"), tmp / "pipe.toml")[1], "a FIFO"),
        (lambda tmp: (os.symlink("/dev/zero", tmp / "zero.toml"), tmp / "zero.toml")[1], "a character device"),
    ],
    ids=["directory", "dev-zero", "fifo", "symlink-to-dev-zero"],
)
def test_non_regular_files_are_refused_by_name_without_blocking(tmp_path: Path, make, kind: str) -> None:
    path = make(tmp_path)
    outcome = call_with_deadline(read_input_text, path, "scenario file", ScenarioFileError)
    error = outcome.get("error")
    assert isinstance(error, ScenarioFileError)
    assert str(error) == f"{path}: is {kind}, expected a scenario file"


def test_a_file_over_the_limit_is_refused_before_it_is_read(tmp_path: Path) -> None:
    path = tmp_path / "huge.world"
    with path.open("wb") as handle:  # sparse: 16 MiB + 1 byte without writing them
        handle.truncate(MAX_INPUT_BYTES + 1)
    with pytest.raises(InputError, match=r"huge.world: 16.0 MiB is larger than the 16.0 MiB limit of a world file"):
        read_input_text(path, "world file")
    with path.open("r+b") as handle:
        handle.truncate(MAX_INPUT_BYTES)
    assert len(read_input_text(path, "world file")) == MAX_INPUT_BYTES  # exactly at the limit is fine


def test_missing_files_and_bad_bytes_name_the_file(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="none.env: no such environment file"):
        read_input_text(tmp_path / "none.env", "environment file")
    blob = tmp_path / "blob.env"
    blob.write_bytes(b"0 0 1 1 0\n\xc3\x28")
    with pytest.raises(InputError, match=r"blob.env: not UTF-8 text \(byte 10 is 0xc3\), expected an environment file"):
        read_input_text(blob, "environment file")
