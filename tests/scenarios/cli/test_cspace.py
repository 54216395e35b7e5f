"""``motionlab cspace``: JSON summary, outputs, --connect, and one-line errors with exit status 2."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

from motionlab.planning.gripper.grid import cspace_grid
from motionlab.planning.gripper.components import torus_components
from motionlab.scenarios.cli import main
from motionlab.scenarios.gripper.env import DATA_DIR, load_gripper_env

CLUTTERED = str(DATA_DIR / "gripper_cluttered.env")
DISCONNECTED = str(DATA_DIR / "gripper_disconnected.env")


def run_json(capsys: pytest.CaptureFixture[str], *args: str) -> dict:
    assert main(["cspace", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_summary_matches_the_library(capsys: pytest.CaptureFixture[str]) -> None:
    summary = run_json(capsys, CLUTTERED, "--res", "24,20,16")
    grid = cspace_grid(load_gripper_env(CLUTTERED), (24, 20, 16))
    assert summary["resolution"] == [24, 20, 16]
    assert summary["free_fraction"] == grid.free_fraction
    assert summary["components"] == torus_components(grid.free).count
    assert summary["seconds"] > 0 and summary["configs_per_s"] == pytest.approx(24 * 20 * 16 / summary["seconds"])


def test_switches_change_the_map(capsys: pytest.CaptureFixture[str]) -> None:
    env = load_gripper_env(CLUTTERED)
    no_self = run_json(capsys, CLUTTERED, "--res", "16", "--no-self")
    self_only = run_json(capsys, CLUTTERED, "--res", "16", "--self-only")
    assert no_self["free_fraction"] == cspace_grid(env, 16, self_collision=False).free_fraction
    assert self_only["free_fraction"] == cspace_grid(env.without_obstacles(), 16).free_fraction
    assert self_only["obstacles"] == 0 and not no_self["self_collision"]


def test_connect_reports_components(capsys: pytest.CaptureFixture[str]) -> None:
    apart = run_json(capsys, DISCONNECTED, "--res", "40", "--connect", "0,1,0.5", f"{math.pi},1,0.5")
    assert apart["connect"]["connected"] is False
    assert "different free components" in apart["connect"]["reason"]
    together = run_json(capsys, DISCONNECTED, "--res", "40", "--connect", "0,1,0.5", "0,-1,0.5")
    assert together["connect"]["connected"] is True and together["connect"]["path_cells"] > 1


def test_out_directory_gets_grid_meshes_and_page(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    assert main(["cspace", DISCONNECTED, "--res", "24", "--out", str(out), "--connect", "0,1,0.5", "0,-1,0.5"]) == 0
    assert str(out) in capsys.readouterr().out
    data = np.load(out / "grid.npz")
    grid = cspace_grid(load_gripper_env(DISCONNECTED), 24)
    np.testing.assert_array_equal(data["free"], grid.free)
    np.testing.assert_array_equal(data["labels"], grid.labels)
    assert len(data["path_cells"]) > 1
    stl = trimesh.load(out / "free.stl", force="mesh")
    glb = trimesh.load(out / "free.glb", force="mesh")
    assert len(stl.faces) == len(glb.faces) > 0
    html = (out / "view.html").read_text()
    assert "<html" in html.lower() and len(html) > 10_000


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--res", "0"], "n1: expected an integer >= 2, got 0"),
        (["--res", "10,-4,10"], "n2: expected an integer >= 2, got -4"),
        (["--res", "10,x,10"], "--res: expected 1 or 3 comma-separated integers"),
        (["--res", "100000"], "GiB available"),
        (["--connect", "0,1", "0,0,0"], "--connect Q1: expected 3 comma-separated angles"),
        (["--connect", "0,0,0", "0,nan,0"], "--connect Q2"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(capsys: pytest.CaptureFixture[str], args: list[str], message: str) -> None:
    assert main(["cspace", CLUTTERED, *args]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_bad_env_file_exit_2_names_file_and_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "bad.env"
    path.write_text("0 0 2 1.5 0\n1 2 3\n")
    assert main(["cspace", str(path)]) == 2
    assert f"{path}:2: expected 5 numbers" in capsys.readouterr().err
    assert main(["cspace", str(tmp_path / "missing.env")]) == 2
    assert "missing.env: no such environment file" in capsys.readouterr().err


def test_no_self_and_self_only_are_exclusive(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as error:
        main(["cspace", CLUTTERED, "--no-self", "--self-only"])
    assert error.value.code == 2
    assert "not allowed with" in capsys.readouterr().err
