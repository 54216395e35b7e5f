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


def run_json(capsys: pytest.CaptureFixture[str], *args: str, status: int = 0) -> dict:
    assert main(["cspace", *args, "--json"]) == status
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
    apart = run_json(capsys, DISCONNECTED, "--res", "40", "--connect", "0,1,0.5", f"{math.pi},1,0.5", status=1)
    assert apart["connect"]["connected"] is False
    assert "different free components" in apart["connect"]["reason"]
    together = run_json(capsys, DISCONNECTED, "--res", "40", "--connect", "0,1,0.5", "0,-1,0.5")
    assert together["connect"]["connected"] is True and together["connect"]["path_cells"] > 1


def test_connect_takes_negative_angles(capsys: pytest.CaptureFixture[str]) -> None:
    summary = run_json(capsys, DISCONNECTED, "--res", "40", "--connect", "-1.2,1,0.5", "-.5,-1,0.5")
    assert summary["connect"]["start_cell"][0] == round((2 * math.pi - 1.2) * 40 / (2 * math.pi))
    assert summary["connect"]["goal_cell"][0] == round((2 * math.pi - 0.5) * 40 / (2 * math.pi))


def test_connect_does_not_step_over_thin_obstacles(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # Link 1 cannot pass either post (tests/planning/gripper/test_joint_steps.py shows it with fcl);
    # a 16-point grid has free cells on both sides of each, so only the step check tells them apart.
    posts = tmp_path / "posts.env"
    posts.write_text("0 0 2 1.5 0\n-0.198 0.9802 0.03 0.03 0\n0.198 -0.9802 0.03 0.03 0\n")
    summary = run_json(capsys, str(posts), "--res", "16", "--connect", "0,1.5,1", f"{math.pi},1.5,1", status=1)
    assert summary["components"] == 1  # the grid alone joins the two sides
    assert summary["connect"]["connected"] is False and summary["connect"]["blocked_steps"] > 0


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
    assert (out / "cspace.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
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
        (["--connect", "0,0,0", "1e20,0,0"], "--connect Q2: expected numbers within +-1e6, got 1e+20"),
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


def test_builtin_names_and_list(capsys: pytest.CaptureFixture[str]) -> None:
    by_name = run_json(capsys, "cluttered", "--res", "16")
    by_file = run_json(capsys, CLUTTERED, "--res", "16")
    assert by_name["free_fraction"] == by_file["free_fraction"] and by_name["env"] == "gripper_cluttered"
    assert main(["cspace", "--list"]) == 0
    listed = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in listed] == ["cluttered", "disconnected", "empty", "one_box"]
    assert listed[0].split()[1:3] == ["10", "obstacles"]


@pytest.mark.parametrize(
    ("args", "message"),
    [([], "ENV: expected a built-in environment name or an environment file; --list prints the names"),
     (["nowhere"], "nowhere: neither a built-in environment (cluttered, disconnected, empty, one_box) nor an environment file")],
)
def test_missing_or_unknown_env_exit_2_with_one_line(capsys: pytest.CaptureFixture[str], args: list[str], message: str) -> None:
    assert main(["cspace", *args]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_degrees_flag_and_the_unitless_warning(tmp_path: Path, capsys: pytest.CaptureFixture[str], caplog: pytest.LogCaptureFixture) -> None:
    degrees = tmp_path / "box45.env"
    degrees.write_text("0 0 2 1.5 0\n2.63 0.71 0.45 0.30 45\n")
    radians = tmp_path / "box_rad.env"
    radians.write_text(f"# orientation: radians\n0 0 2 1.5 0\n2.63 0.71 0.45 0.30 {math.radians(45)!r}\n")
    expected = cspace_grid(load_gripper_env(radians), 20).free_fraction
    assert run_json(capsys, str(degrees), "--res", "20", "--degrees")["free_fraction"] == expected
    assert not caplog.records
    as_radians = run_json(capsys, str(degrees), "--res", "20")
    assert [r.getMessage() for r in caplog.records] == [
        f"{degrees}:2: orientation 45 has |angle| > 2 pi and the file declares no unit, so it is read as radians; "
        "if it means degrees, add the header line '# orientation: degrees' or pass --degrees"
    ]
    assert as_radians["free_fraction"] == cspace_grid(load_gripper_env(degrees), 20).free_fraction != expected
