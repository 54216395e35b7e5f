"""``motionlab ddrive`` end to end, its viewer scene, and its errors."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from motionlab.planning.lattice.wheel_commands import dd_path_follow
from motionlab.planning.lattice.search import LatticeOptions, lattice_search
from motionlab.planning.cobstacles.diff_drive import se2_cobstacles
from motionlab.scenarios.ddrive.room import ROOM_FILE, load_ddrive_scenario
from motionlab.scenarios.ddrive.scene import ddrive_scene

KEYS = {"status", "goal_error", "note", "path", "commands", "final_pose", "commands_free", "length", "vertex_checks", "edge_checks", "seconds"}


def _json(cli, *args):
    completed = cli("ddrive", "--json", *args)
    assert completed.stdout, completed.stderr
    return completed.returncode, json.loads(completed.stdout)


def test_grid_json_reaches_the_goal(cli, tmp_path):
    code, record = _json(cli, "--res", "0.1", "--headings", "8", "--out", str(tmp_path))
    assert code == 0 and set(record) == KEYS | {"motionlab_version", "command", "inputs"} and record["status"] == "solved"
    assert record["commands_free"] is True
    path = np.array(record["path"])
    np.testing.assert_allclose(path[0], [0.0, 0.0, 0.0])
    np.testing.assert_allclose(path[-1][:2], [3.2, 1.3], atol=1e-9)
    np.testing.assert_allclose(record["final_pose"][:2], [3.2, 1.3], atol=1e-6)
    assert record["goal_error"] <= 1e-6 and record["note"] == ""
    assert -math.pi <= record["final_pose"][2] < math.pi
    assert all(max(abs(vl), abs(vr)) <= 3.0 + 1e-12 and dt > 0 for vl, vr, dt in record["commands"])
    assert record["vertex_checks"] > 0 and record["edge_checks"] > 0
    for name in ("path.png", "cobstacles.png", "view.html", "result.json"):
        assert (tmp_path / name).stat().st_size > 1000 or name == "result.json"
    assert json.loads((tmp_path / "result.json").read_text()) == record


@pytest.mark.parametrize("planner", ["rrtconnect", "RRTstar"])  # a registered name, and an OMPL class by name as `plan` takes
def test_ompl_planner_through_the_cli(cli, planner):
    completed = cli("ddrive", "--json", "--planner", planner, "--seed", "7", "--time", "5")
    assert completed.stderr == ""  # no OMPL message about reseeding after the class was probed
    code, record = completed.returncode, json.loads(completed.stdout)
    assert code == 0 and record["status"] == "solved" and record["inputs"]["planner"] == planner
    np.testing.assert_allclose(record["final_pose"][:2], [3.2, 1.3], atol=1e-6)


def test_unreachable_goal_is_a_status_not_a_crash(cli, tmp_path):
    text = ROOM_FILE.read_text().replace('name = "stool"\ncircle = [3.3, 0.45, 0.15]', 'name = "wall"\nrect = [1.0, -1.0, 1.1, 4.0]')
    room = tmp_path / "walled.toml"
    room.write_text(text)
    code, record = _json(cli, "--scenario", str(room))
    assert code == 1 and record["status"] == "unreachable"
    assert np.array(record["path"])[-1][0] < 1.0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--res", "0"), "--res: expected a positive"),
        (("--res", "-0.1"), "--res: expected a positive"),
        (("--headings", "6"), "headings: expected 4 or 8"),
        (("--planner", "bogus"), "--planner: expected grid, one of"),
        (("--scenario", "/nonexistent/room.toml"), "no such scenario file"),
        (("--wheel-speed", "1e-300"), "--wheel-speed: expected a wheel speed of at least 0.001 rad/s, got 1e-300"),
        (("--wheel-speed", "0"), "--wheel-speed: expected a positive number"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(cli, args, message):
    completed = cli("ddrive", *args)
    assert completed.returncode == 2
    assert message in completed.stderr and len(completed.stderr.strip().splitlines()) == 1


def test_start_in_collision_says_with_what(cli, tmp_path):
    room = tmp_path / "bad.toml"
    room.write_text(ROOM_FILE.read_text().replace("start = [0.0, 0.0, 0.0]", "start = [2.3, 1.2, 0.0]"))
    completed = cli("ddrive", "--scenario", str(room))
    assert completed.returncode == 2 and "collides with obstacle 'table'" in completed.stderr


def test_viewer_scene_has_room_robot_animation_and_clouds():
    room = load_ddrive_scenario()
    result = lattice_search(room, LatticeOptions(resolution=0.2))
    commands = dd_path_follow(result.path, room.robot)
    clouds = se2_cobstacles(room.robot, room.workspace, room.obstacles, room.obstacle_names, (0.25, 0.25, math.pi / 6))
    viewer = ddrive_scene(room, result.path, commands, clouds, fps=10)
    names = viewer.nodes
    assert "workspace/robots/robot0" in names and "cspace/path" in names and "workspace/obstacles/table" in names
    assert sum(n.startswith("cspace/cobstacles/") for n in names) == len(room.obstacles)
    assert viewer.animation_frames == math.ceil(sum(c[2] for c in commands) * 10) + 1


def test_goal_off_the_lattice_and_any_start_heading_are_reached_exactly(cli, tmp_path):
    room = tmp_path / "off_lattice.toml"
    text = ROOM_FILE.read_text().replace("start = [0.0, 0.0, 0.0]", "start = [0.0, 0.0, 0.3]")
    room.write_text(text.replace("goal = [3.2, 1.3]", "goal = [3.23, 1.27]"))
    code, record = _json(cli, "--scenario", str(room))
    assert code == 0 and record["status"] == "solved" and record["goal_error"] <= 1e-6
    np.testing.assert_allclose(record["path"][0], [0.0, 0.0, 0.3], atol=1e-12)
    np.testing.assert_allclose(record["final_pose"][:2], [3.23, 1.27], atol=1e-6)
    assert math.hypot(record["final_pose"][0] - 3.23, record["final_pose"][1] - 1.27) == pytest.approx(record["goal_error"], abs=1e-12)


def test_an_ompl_planner_that_finds_no_path_still_draws_the_room(cli, tmp_path):
    """path.png and view.html were skipped without a word when OMPL found no path; they show the robot at its start."""
    text = ROOM_FILE.read_text().replace('name = "stool"\ncircle = [3.3, 0.45, 0.15]', 'name = "wall"\nrect = [1.0, -1.0, 1.1, 4.0]')
    room = tmp_path / "walled.toml"
    room.write_text(text)
    code, record = _json(cli, "--scenario", str(room), "--planner", "rrtconnect", "--time", "0.2", "--seed", "1", "--out", str(tmp_path / "o"))
    assert code == 1 and record["status"] == "unsolved" and record["path"] == []
    for name in ("path.png", "cobstacles.png", "view.html"):
        assert (tmp_path / "o" / name).stat().st_size > 1000, name


def test_a_path_that_stops_short_is_not_solved(cli):
    """With 10 m cells the lattice is the start alone, and the straight motion to the goal hits the table."""
    code, record = _json(cli, "--res", "10")
    assert code == 1 and record["status"] == "unreachable"
    assert record["path"] == [[0.0, 0.0, 0.0]]
    assert record["goal_error"] == pytest.approx(math.hypot(3.2, 1.3))
    assert record["note"] == (
        "no reachable lattice vertex reaches the goal (3.2, 1.3) by one free turn-drive-turn motion; "
        "the path ends at the reachable vertex closest to it, (0, 0), 3.45398 away"
    )


def test_a_start_at_the_goal_stays_put_and_writes_every_file(cli, tmp_path):
    # The one-pose path used to stop the viewer page: "polyline points: expected at least 2 points, got 1".
    room = tmp_path / "at_goal.toml"
    room.write_text(ROOM_FILE.read_text().replace("start = [0.0, 0.0, 0.0]", "start = [1.0, 1.0, 0.3]").replace("goal = [3.2, 1.3]", "goal = [1.0, 1.0]"))
    code, record = _json(cli, "--scenario", str(room), "--out", str(tmp_path / "o"))
    assert code == 0 and record["status"] == "solved" and record["commands"] == [] and record["length"] == 0.0
    np.testing.assert_allclose(record["path"], [[1.0, 1.0, 0.3]], atol=1e-12)
    assert (tmp_path / "o" / "view.html").stat().st_size > 1000


def test_a_room_file_heading_beyond_pi_is_that_heading(cli, tmp_path):
    room = tmp_path / "headings.toml"
    room.write_text(ROOM_FILE.read_text().replace("start = [0.0, 0.0, 0.0]", "start = [0.0, 0.0, 6.283185307179586]").replace("goal = [3.2, 1.3]", "goal = [3.2, 1.3, 4.71238898038469]"))
    code, record = _json(cli, "--scenario", str(room))
    assert code == 0 and record["status"] == "solved"
    np.testing.assert_allclose(record["path"][0], [0.0, 0.0, 0.0], atol=1e-12)
    assert math.remainder(record["final_pose"][2] - 1.5 * math.pi, 2 * math.pi) == pytest.approx(0.0, abs=1e-6)
