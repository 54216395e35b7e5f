"""The API reference (``make docs``): pdoc builds a page for every module from its docstrings, with no import failure."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from tests.conftest import REPO_ROOT

KEY_PAGES = {
    "motionlab.html": ["plan_isolated", "register_planner", "motionlab/planning/cspace/protocol.html"],
    "motionlab/planning/cspace/protocol.html": ["is_motion_valid", "sample_free", "explain_invalid", "full_cspace", "SamplingError"],
    "motionlab/scenarios/problems/plan.html": ["start, goal", "SeedError", "register_planner"],
    "motionlab/planning/result.html": ["unverified_path", "first_collision", "min_clearance"],
    "motionlab/planning/ompl/planners.html": ["register_planner", "PythonPlanner", "BITstar"],
    "motionlab/planning/ompl/python_planners.html": ["PlanningProblem", "is_goal", "done"],
    "motionlab/planning/ompl.html": ["guard_ompl_imports", "public, safe handle"],
    "motionlab/planning/interop/klampt.html": ["from_klampt", "to_klampt", "klampt_solve"],
    "motionlab/scenarios/problems/isolated.html": ["plan_isolated", "__main__"],
    "motionlab/scenarios/benchmark/api.html": ["run_benchmark", "results.csv"],
}
"""Pages a planner author needs, and text each must contain."""


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, subprocess.CompletedProcess[str]]:
    out = tmp_path_factory.mktemp("api")
    completed = subprocess.run(
        [sys.executable, str(REPO_ROOT / "docs" / "build_api.py"), str(out)],
        capture_output=True, text=True, timeout=600, cwd=out,
    )
    return out, completed


def test_the_build_succeeds_without_pdoc_warnings(api: tuple[Path, subprocess.CompletedProcess[str]]) -> None:
    out, completed = api
    assert completed.returncode == 0, completed.stderr
    assert "pdoc warned" not in completed.stderr and "Couldn't import" not in completed.stderr
    assert (out / "index.html").is_file() and (out / "search.js").is_file()


def test_every_installed_package_has_a_page(api: tuple[Path, subprocess.CompletedProcess[str]]) -> None:
    out, _ = api
    packages = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    code_packages = [name for name in packages if not name.endswith(".data")]  # data/ folders hold files, no modules
    missing = [name for name in code_packages if not (out / (name.replace(".", "/") + ".html")).is_file()]
    assert not missing, f"no API page for {missing}"
    # the modules hidden from pdoc by their package's __all__ are there too
    for module in ("geometry/shapes", "planning/ompl/solve", "planning/cspace/disk_fleet", "scenarios/cli/plan"):
        assert (out / "motionlab" / f"{module}.html").is_file(), module


@pytest.mark.parametrize("page", sorted(KEY_PAGES))
def test_key_pages_carry_their_docstrings(api: tuple[Path, subprocess.CompletedProcess[str]], page: str) -> None:
    out, _ = api
    html = (out / page).read_text(encoding="utf-8")
    missing = [text for text in KEY_PAGES[page] if text not in html]
    assert not missing, f"{page} lacks {missing}"


def test_numpydoc_sections_are_rendered_as_sections(api: tuple[Path, subprocess.CompletedProcess[str]]) -> None:
    out, _ = api
    html = (out / "motionlab/scenarios/problems/plan.html").read_text(encoding="utf-8")
    assert '<h6 id="parameters">Parameters</h6>' in html and '<h6 id="raises">Raises</h6>' in html
