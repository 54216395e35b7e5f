"""``motionlab plan`` and ``motionlab scenarios`` from the command line, in fresh processes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from motionlab.scenarios.disks.builtin import builtin_scenario
from tests.conftest import REPO_ROOT

JSON_KEYS = {
    "solved", "verified", "exact", "time_to_first_solution_s", "total_time_s", "setup_s", "length", "min_clearance", "path",
    "state_checks", "edge_checks", "params", "first_collision", "unverified_path",
}


def test_plan_json_has_the_documented_keys_and_a_real_path(plan_json) -> None:
    record = plan_json("--scenario", "big_circle", "--planner", "rrtconnect", "--seed", "3", "--shortcut")
    assert set(record) == JSON_KEYS | {"motionlab_version", "command", "inputs"}
    assert record["solved"] and record["verified"] and record["exact"]
    assert record["setup_s"] > 0.0 and record["first_collision"] is None and record["unverified_path"] == []
    assert set(record["params"]) == {"range", "intermediate_states"}
    path = np.array(record["path"])
    scenario = builtin_scenario("big_circle")
    np.testing.assert_allclose(path[0], scenario.start)
    np.testing.assert_allclose(path[-1], scenario.goal)
    assert record["min_clearance"] >= 0.0


def test_an_unsolved_plan_exits_1_with_no_path(cli) -> None:
    completed = cli("plan", "--scenario", "barrier", "--planner", "rrt", "--time", "0.3", "--json")
    assert completed.returncode == 1
    assert '"path": []' in completed.stdout


def test_param_sets_an_ompl_parameter_and_is_echoed(plan_json) -> None:
    record = plan_json("--scenario", "empty", "--planner", "rrt", "--param", "range=0.3", "--param", "goal_bias=0.2")
    assert record["solved"] and record["params"]["range"] == "0.3" and record["params"]["goal_bias"] == "0.2"
    steps = np.diff(np.array(record["path"]), axis=0).reshape(-1, 4, 2)
    assert np.linalg.norm(steps, axis=2).sum(axis=1).max() <= 0.3 + 1e-9  # RRT's range bounds every edge of its tree


def test_iterations_bound_the_collision_checks_of_an_unsolvable_plan(plan_json) -> None:
    record = plan_json("--scenario", "barrier", "--planner", "rrt", "--time", "60", "--iterations", "300")
    assert not record["solved"]
    assert 300 <= record["state_checks"] + record["edge_checks"] <= 300 + 64


def test_a_discrete_path_through_a_wall_is_reported_unsolved_with_its_collision(cli, tmp_path: Path) -> None:
    wall = tmp_path / "wall.toml"
    wall.write_text('workspace = [0, 0, 1, 1]\n[robot]\nkind = "disks"\nradii = [0.002]\nstart = [[0.2, 0.5]]\n'
                    'goal = [[0.8, 0.5]]\n[[obstacles]]\nrect = [0.4995, 0.0, 0.5005, 1.0]\n', encoding="utf-8")
    completed = cli("plan", "--scenario", str(wall), "--motion", "discrete", "--resolution", "0.3", "--time", "0.5", "--json")
    assert completed.returncode == 1, completed.stderr
    record = json.loads(completed.stdout)
    assert not record["solved"] and not record["verified"] and record["path"] == []
    assert record["first_collision"]["what"].startswith("disk 0") and "rect0" in record["first_collision"]["what"]
    unverified = np.array(record["unverified_path"])
    assert unverified[0].tolist() == [0.2, 0.5] and unverified[-1].tolist() == [0.8, 0.5]


def test_scenarios_lists_every_builtin(cli) -> None:
    completed = cli("scenarios")
    assert completed.returncode == 0
    for name in ("empty", "narrow_passage", "big_circle", "barrier", "too_big_circle"):
        assert name in completed.stdout
    assert "FAMILY@SEED" in completed.stdout and "evaluation seeds 1000-1049" in completed.stdout
    assert "  crossing-corridor\n" in completed.stdout and "  crossing-circle-infeasible  (infeasible)\n" in completed.stdout


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--planner", "dijkstra"], "unknown planner 'dijkstra'; expected one of: lazyprmstar, prm, prmstar, rrt, rrtconnect"),
        (["--time", "-1"], "--time: expected a positive number of seconds"),
        (["--scenario", "nowhere.toml"], "nowhere.toml: no such scenario file"),
        (["--scenario", "nowhere"], "neither a built-in scenario"),
        (["--param", "rnage=0.3"], "--param rnage: rrtconnect has no parameter 'rnage'; valid: intermediate_states, range"),
        (["--param", "range"], "--param: expected NAME=VALUE, got 'range'"),
        (["--param", "range=-1"], "--param range: expected a number in [0."),
        (["--iterations", "0"], "--iterations: expected a positive whole number of collision checks, got 0"),
        (["--resolution", "0.01"], "--resolution: only the discrete edge check has a step; add --motion discrete"),
        (["--scenario", ""], "--scenario: expected a built-in name, a family problem (FAMILY@SEED) or a file, got ''"),
        (["--scenario", "crossing-circle:0@3"], "--scenario: crossing-circle:0@3: disks: expected a positive integer, got 0"),
        (["--planner", "KPIECE1"], "--planner: KPIECE1 cannot plan in this C-space; OMPL says: No projection evaluator"),  # and no OMPL line
    ],
)
def test_bad_arguments_get_one_clear_line(cli, args: list[str], message: str) -> None:
    base = {"--scenario": "empty", "--planner": "rrtconnect"}
    for flag, value in zip(args[::2], args[1::2]):
        base[flag] = value
    completed = cli("plan", *[item for pair in base.items() for item in pair])
    assert completed.returncode == 2
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], completed.stderr
    assert "Traceback" not in completed.stderr


def test_a_bad_port_is_refused_before_planning(cli) -> None:
    completed = cli("plan", "--scenario", "empty", "--json", "--serve", "--port", "70000")
    assert completed.returncode == 2
    assert completed.stderr.strip() == "motionlab plan: error: --port: expected an integer in [1, 65535], got 70000"
    assert completed.stdout == ""  # no result printed: nothing was planned


def test_a_parameter_given_twice_is_refused(cli) -> None:
    completed = cli("plan", "--scenario", "empty", "--param", "range=0.3", "--param", "range=0.5")
    assert completed.returncode == 2
    assert completed.stderr.strip() == "motionlab plan: error: --param range: given twice (0.3 and 0.5); give it once"


def test_bad_scenario_file_gets_one_line_naming_the_field(cli, tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text('workspace = [0, 0, 1, 1]\n[robot]\nkind = "disks"\nradii = [0.1]\nstart = [[0.5, 0.5]]\ngoal = [[0.05, 0.5]]\n')
    completed = cli("plan", "--scenario", str(path))
    assert completed.returncode == 2
    assert completed.stderr.strip() == (
        f"motionlab plan: error: {path}: scenario 'bad': goal is invalid: disk 0 at (0.05, 0.5) with radius 0.1 "
        "leaves the workspace [0, 0, 1, 1]"
    )


def test_ompl_free_commands_do_not_load_ompl(tmp_path: Path) -> None:
    """``motionlab bug`` imports only its own command module, so OMPL (and its exit crash) stays out."""
    code = (
        "import sys\n"
        "from motionlab.scenarios.cli import main\n"
        f"rc = main(['bug', '--world', 'scenarios/bug/data/bug_maze.world', '--algorithm', 'bug1', '--json', '--out', {str(tmp_path)!r}])\n"
        "print('ompl loaded:', 'ompl' in sys.modules, 'rc:', rc)\n"
    )
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=REPO_ROOT)
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.strip().endswith("ompl loaded: False rc: 0")

