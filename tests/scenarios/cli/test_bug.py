"""``motionlab bug``: JSON output checked against the library and by hand, files written, one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from motionlab.planning.bug import run_bug
from motionlab.scenarios.bug.worlds import DATA, WORLDS, builtin_world
from motionlab.scenarios.cli import main


@pytest.mark.parametrize("algorithm", ["bug_a", "bug1", "bug2"])
def test_json_matches_the_library_and_files_are_written(capsys, tmp_path: Path, algorithm: str) -> None:
    world_file = DATA / WORLDS["trap"]
    expected = run_bug(builtin_world("trap"), algorithm)
    status = 0 if expected.status == "reached" else 1  # Bug A cycles: no path, though the input is fine
    assert main(["bug", "--world", str(world_file), "--algorithm", algorithm, "--out", str(tmp_path), "--json"]) == status
    summary = json.loads(capsys.readouterr().out)
    assert summary["status"] == expected.status == ("cycles" if algorithm == "bug_a" else "reached")
    assert summary["length"] == pytest.approx(expected.length)
    path = np.array(summary["path"])
    np.testing.assert_allclose(path, expected.path)
    assert summary["length"] == pytest.approx(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
    with Image.open(tmp_path / f"bug_trap_{algorithm}.png") as image:
        assert image.size[0] >= 600 and len(np.unique(np.asarray(image.convert("RGB")).reshape(-1, 3), axis=0)) > 20
    html = (tmp_path / f"bug_trap_{algorithm}.html").read_text(encoding="utf-8")
    assert "<html" in html.lower() and len(html) > 10_000


def test_builtin_name_and_text_output(capsys, tmp_path: Path) -> None:
    assert main(["bug", "--world", "enclosed", "--algorithm", "bug1", "--out", str(tmp_path)]) == 1  # unreachable
    out = capsys.readouterr().out
    assert "bug1: unreachable" in out and f"{tmp_path / 'bug_enclosed_bug1.html'}" in out
    assert (tmp_path / "bug_enclosed_bug1.png").is_file()


def test_bad_world_file_is_a_one_line_error_naming_file_and_line(capsys, tmp_path: Path) -> None:
    bad = tmp_path / "bad.world"
    bad.write_text("bounds 0 0 10 10\nstart 1 1\ngoal 9 9\npolygon bow 2 2  4 4  4 2  2 4\n", encoding="utf-8")
    assert main(["bug", "--world", str(bad), "--algorithm", "bug2", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "bad.world:4: polygon 'bow'" in err and "not simple" in err


@pytest.mark.parametrize("name", ["none.world", "none", "sub/trap"])
def test_missing_file_is_named_as_a_file(capsys, tmp_path: Path, name: str) -> None:
    # Any word with a path separator is a path: a missing one is "no such world file", not an unknown built-in name.
    assert main(["bug", "--world", str(tmp_path / name), "--algorithm", "bug1"]) == 2
    err = capsys.readouterr().err
    assert f"{tmp_path / name}: no such world file" in err and "expected one of" not in err


def test_unknown_builtin_name_and_unknown_algorithm(capsys) -> None:
    assert main(["bug", "--world", "nowhere", "--algorithm", "bug1"]) == 2
    assert "--world: unknown 'nowhere'; expected one of open, maze, trap, enclosed" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["bug", "--world", "trap", "--algorithm", "bug3"])


def test_binary_world_file_is_a_one_line_error_naming_the_file(capsys, tmp_path: Path) -> None:
    binary = tmp_path / "image.world"
    binary.write_bytes(b"bounds 0 0 10 10\n\x89PNG\r\n\x1a\n\xff\x00")
    assert main(["bug", "--world", str(binary), "--algorithm", "bug1", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert f"{binary}: not UTF-8 text (byte 17 is 0x89), expected a world file" in err


@pytest.mark.parametrize("algorithm", ["bug_a", "bug1", "bug2"])
def test_start_equal_to_goal_is_reached_at_once(capsys, tmp_path: Path, algorithm: str) -> None:
    world = tmp_path / "here.world"
    world.write_text("bounds 0 0 20 10\nstart 1 5\ngoal 1 5\npolygon wall 8 2 12 2 12 8 8 8\n", encoding="utf-8")
    assert main(["bug", "--world", str(world), "--algorithm", algorithm, "--out", str(tmp_path), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["status"] == "reached" and summary["length"] == 0.0 and summary["hits"] == 0
    assert np.all(np.array(summary["path"]) == [1.0, 5.0])
    assert (tmp_path / f"bug_here_{algorithm}.html").stat().st_size > 10_000
