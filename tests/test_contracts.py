"""Import contracts, checked on the source with an ast walk, and the OMPL-free paths, checked in fresh interpreters.

Layers flow one way, geometry -> robots -> planning -> scenarios: a module
never imports a higher layer. Only planning/ompl/ imports ompl. The viewer
imports neither planning nor robots. geometry/ and planning/ never import meshcat.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import REPO_ROOT

LAYERS = ("geometry", "robots", "planning", "scenarios")
GENERIC = set(LAYERS)


def _modules() -> list[tuple[str, Path]]:
    found = [("motionlab", path) for path in (REPO_ROOT / "motionlab").rglob("*.py")]
    for layer in LAYERS:
        found += [(layer, path) for path in (REPO_ROOT / layer).rglob("*.py")]
    return found


def _imports(path: Path) -> list[str]:
    """Every module name an import statement in ``path`` names (anywhere in the file)."""
    names = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.append(node.module)
            names += [f"{node.module}.{alias.name}" for alias in node.names]
    return names


SOURCES = _modules()
REL = [(layer, path.relative_to(REPO_ROOT).as_posix(), _imports(path)) for layer, path in SOURCES]


def _violations(condition) -> list[str]:
    return [f"{rel}: {name}" for layer, rel, names in REL for name in names if condition(layer, rel, name)]


def _layer_of(name: str) -> str | None:
    parts = name.split(".")
    return parts[1] if parts[0] == "motionlab" and len(parts) > 1 and parts[1] in LAYERS else None


def test_the_sources_were_found() -> None:
    assert len(REL) > 100


def test_no_module_imports_a_generic_top_level_name() -> None:
    assert _violations(lambda layer, rel, name: name.split(".")[0] in GENERIC) == []


def test_layers_import_only_downwards() -> None:
    def upward(layer: str, rel: str, name: str) -> bool:
        target = _layer_of(name)
        return layer in LAYERS and target is not None and LAYERS.index(target) > LAYERS.index(layer)

    assert _violations(upward) == []


def test_only_planning_ompl_imports_ompl() -> None:
    assert _violations(lambda layer, rel, name: name.split(".")[0] == "ompl" and not rel.startswith("planning/ompl/")) == []


def test_the_viewer_imports_neither_planning_nor_robots() -> None:
    def reaches(layer: str, rel: str, name: str) -> bool:
        return rel.startswith("scenarios/viewer/") and _layer_of(name) in ("planning", "robots")

    assert _violations(reaches) == []


@pytest.mark.parametrize("layer", ["geometry", "planning"])
def test_geometry_and_planning_never_import_meshcat(layer: str) -> None:
    assert _violations(lambda lyr, rel, name: lyr == layer and name.split(".")[0] == "meshcat") == []


OMPL_FREE = {
    "loading a scenario file": (
        "from motionlab.scenarios.problems.toml_format import load_scenario\n"
        "from motionlab.scenarios.ddrive.room import ROOM_FILE\n"
        "load_scenario(ROOM_FILE)\n"
        "from motionlab.scenarios.problems.catalog import resolve_scenario\n"
        "resolve_scenario('narrow_passage')\n"
    ),
    "listing scenarios": "from motionlab.scenarios.cli import main\nassert main(['scenarios']) == 0\n",
    "the lattice search": (
        "from motionlab.scenarios.ddrive.room import load_ddrive_scenario\n"
        "from motionlab.planning.lattice.search import LatticeOptions, lattice_search\n"
        "assert lattice_search(load_ddrive_scenario(), LatticeOptions(resolution=0.2)).status == 'solved'\n"
    ),
    "the wheel follower": (
        "import numpy as np\n"
        "from motionlab.scenarios.ddrive.room import load_ddrive_scenario\n"
        "from motionlab.planning.lattice.wheel_commands import follow_plan\n"
        "room = load_ddrive_scenario()\n"
        "follow_plan(np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 1.57]]), room.robot)\n"
    ),
    "the gripper grid": (
        "from motionlab.scenarios.gripper.env import DATA_DIR, load_gripper_env\n"
        "from motionlab.planning.gripper.grid import cspace_grid\n"
        "cspace_grid(load_gripper_env(DATA_DIR / 'gripper_cluttered.env'), (16, 16, 16))\n"
    ),
    "the benchmark report": (
        "import motionlab.scenarios.benchmark.report, motionlab.scenarios.benchmark.stats\n"
        "import motionlab.scenarios.benchmark.store, motionlab.scenarios.benchmark.record\n"
        "import motionlab.scenarios.benchmark.plots, motionlab.scenarios.benchmark.experiments\n"
        "from motionlab.planning.ompl.planners import PLANNERS, planner_spec\n"
        "from motionlab.planning.ompl.options import PlanOptions\n"
        "assert planner_spec('prmstar').optimizing and PlanOptions().motion_check == 'exact'\n"
    ),
}


@pytest.mark.parametrize("what", sorted(OMPL_FREE))
def test_ompl_free_work_loads_no_ompl(what: str) -> None:
    code = OMPL_FREE[what] + "import sys\nprint('ompl' in sys.modules)\n"
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=REPO_ROOT)
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.strip().splitlines()[-1] == "False", f"{what} loaded ompl"
