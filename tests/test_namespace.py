"""motionlab is importable only under its own name: a user's own planning/, geometry/, robots/ or scenarios/ cannot shadow it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

GENERIC = ("geometry", "robots", "planning", "scenarios")

PLAN = (
    "import sys\n"
    "import motionlab\n"
    "from motionlab import builtin_scenario, plan\n"
    "result = plan(builtin_scenario('empty'), 'rrtconnect', 5.0, seed=1)\n"
    "assert result.solved\n"
    "assert not set(sys.modules) & set({generic!r}), 'motionlab imported a generic top-level name'\n"
    "print('planned', motionlab.__version__)\n"
)


def _user_project(root: Path) -> Path:
    """A project whose own top-level packages share motionlab's folder names; importing any of them fails loudly."""
    for name in GENERIC:
        package = root / name
        package.mkdir()
        (package / "__init__.py").write_text(f"raise ImportError('this is the user project\\'s own {name} package')\n")
    return root


def test_motionlab_imports_and_plans_beside_a_project_with_generic_package_names(tmp_path: Path) -> None:
    cwd = _user_project(tmp_path)
    completed = subprocess.run(
        [sys.executable, "-c", PLAN.format(generic=GENERIC)], capture_output=True, text=True, timeout=120, cwd=cwd
    )
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.startswith("planned ")


def test_the_cli_runs_beside_a_project_with_generic_package_names(tmp_path: Path) -> None:
    cwd = _user_project(tmp_path)
    completed = subprocess.run(
        [sys.executable, "-m", "motionlab.scenarios.cli", "scenarios"], capture_output=True, text=True, timeout=120, cwd=cwd
    )
    assert completed.returncode == 0, completed.stderr
    assert "narrow_passage" in completed.stdout


def test_importing_motionlab_is_cheap_and_loads_no_ompl() -> None:
    code = "import sys, motionlab\nprint(sorted(m for m in ('ompl', 'numba', 'meshcat', 'matplotlib') if m in sys.modules))\n"
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.strip() == "[]"
