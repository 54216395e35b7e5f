"""The distributions as a user gets them: build the sdist and the wheel, install the wheel into a fresh venv,
and run one command of each kind from a directory outside the repository.

Installing the wheel's dependencies again would take minutes, so the fresh venv gets the wheel with
``--no-deps`` and sees the dependencies of the environment running the tests through a ``.pth`` line
naming its site-packages. A ``.pth`` line only appends a directory to ``sys.path``: the ``.pth`` files
inside it are not run, so the editable install's import hook there never loads, and the fresh venv's own
site-packages comes first. The test checks that ``motionlab`` is imported from the wheel.
"""

from __future__ import annotations

import json
import os
import shutil
import site
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

from tests.conftest import REPO_ROOT

NOT_SOURCES = shutil.ignore_patterns(".venv", ".git", "build", "dist", "*.egg-info", "__pycache__", "out", "motionlab-out", ".pytest_cache", ".hypothesis")


def _run(args: list[str], cwd: Path, env: dict[str, str] | None = None, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    completed = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert completed.returncode == 0, f"{args}\n{completed.stdout}\n{completed.stderr}"
    return completed


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The sdist and the wheel, built as ``python -m build`` does: the sdist first, then the wheel from it."""
    root = tmp_path_factory.mktemp("distribution")
    source = root / "source"
    shutil.copytree(REPO_ROOT, source, ignore=NOT_SOURCES)  # building writes egg-info and build/ beside the sources
    log = _run([sys.executable, "-m", "build", "--no-isolation", "--outdir", str(root / "dist"), str(source)], root)
    (root / "build.log").write_text(log.stdout + log.stderr, encoding="utf-8")
    return {
        "log": root / "build.log",
        "sdist": next((root / "dist").glob("motionlab-*.tar.gz")),
        "wheel": next((root / "dist").glob("motionlab-*-py3-none-any.whl")),
    }


def test_the_build_has_no_packaging_warnings(built: dict[str, Path]) -> None:
    log = built["log"].read_text(encoding="utf-8")
    assert "SetuptoolsDeprecationWarning" not in log and "is absent from the `packages` configuration" not in log


def test_the_sdist_carries_license_data_and_tests(built: dict[str, Path]) -> None:
    with tarfile.open(built["sdist"]) as sdist:
        names = {name.split("/", 1)[1] for name in sdist.getnames() if "/" in name}
    assert {"LICENSE", "README.md", "pyproject.toml", "Makefile", "docs/ARCHITECTURE.md", "tests/test_distribution.py"} <= names
    assert {"scenarios/bug/data/bug_trap.world", "scenarios/ddrive/data/room.toml", "scenarios/gripper/data/gripper_cluttered.env"} <= names


def test_the_wheel_installs_only_the_motionlab_namespace_with_its_license(built: dict[str, Path]) -> None:
    with zipfile.ZipFile(built["wheel"]) as wheel:
        names = wheel.namelist()
        metadata = next(wheel.read(n).decode() for n in names if n.endswith(".dist-info/METADATA"))
    assert {name.split("/")[0] for name in names} == {"motionlab", built["wheel"].name.split("-py3")[0] + ".dist-info"}
    assert "License-Expression: BSD-3-Clause" in metadata and "License-File: LICENSE" in metadata
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    assert 'Requires-Dist: dask[diagnostics,distributed]>=2024.1; extra == "dask"' in metadata  # diagnostics: bokeh, for the dashboard
    assert not any(line.startswith("Requires-Dist: dask") and "extra ==" not in line for line in metadata.splitlines())


@pytest.fixture(scope="module")
def installed(built: dict[str, Path], tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, str], Path]:
    """(the fresh venv's bin directory, the environment to run it in, a working directory outside the repository)."""
    root = tmp_path_factory.mktemp("fresh")
    venv = root / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", str(venv)], root)
    python = venv / "bin" / "python"
    _run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index", "--no-compile", "--quiet", str(built["wheel"])], root)
    purelib = Path(_run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], root).stdout.strip())
    (purelib / "motionlab_test_dependencies.pth").write_text("\n".join(site.getsitepackages()) + "\n", encoding="utf-8")
    env = {key: value for key, value in os.environ.items() if key not in ("PYTHONPATH", "PYTHONHOME")}
    env["NUMBA_CACHE_DIR"] = str(root / "numba-cache")  # compile the kernels once for all the commands below
    work = root / "elsewhere"
    work.mkdir()
    return venv / "bin", env, work


def test_motionlab_comes_from_the_wheel(installed: tuple[Path, dict[str, str], Path]) -> None:
    bin_dir, env, work = installed
    code = "import motionlab, motionlab.scenarios.cli as cli; print(motionlab.__file__); print(cli.__file__); print(motionlab.__version__)"
    lines = _run([str(bin_dir / "python"), "-c", code], work, env).stdout.split()
    venv = bin_dir.parent.resolve()
    assert all(Path(line).resolve().is_relative_to(venv) for line in lines[:2]), lines
    assert lines[2] == "0.1.0"


def _motionlab(installed: tuple[Path, dict[str, str], Path], *args: str, status: int = 0) -> str:
    bin_dir, env, work = installed
    completed = subprocess.run([str(bin_dir / "motionlab"), *args], cwd=work, env=env, capture_output=True, text=True, timeout=300)
    assert completed.returncode == status, f"{args}\n{completed.stdout}\n{completed.stderr}"
    return completed.stdout


def test_one_command_of_each_kind_runs_from_outside_the_repository(installed: tuple[Path, dict[str, str], Path]) -> None:
    venv = installed[0].parent.resolve()
    assert _motionlab(installed, "--version") == "motionlab 0.1.0\n"
    assert "narrow_passage" in _motionlab(installed, "scenarios")
    listed = dict(line.split() for line in _motionlab(installed, "data").splitlines())
    assert {"bug_trap.world", "room.toml", "gripper_cluttered.env"} <= set(listed)
    assert all(Path(path).resolve().is_relative_to(venv) and Path(path).is_file() for path in listed.values())
    env_file = _motionlab(installed, "data", "gripper_cluttered").strip()
    runs = {
        # A cold numba cache compiles the kernels inside the first plan's budget; rrtconnect stops at its first solution.
        "plan": ["plan", "--scenario", "empty", "--seed", "1", "--time", "120"],
        "cspace": ["cspace", env_file, "--res", "16"],
        "ddrive": ["ddrive", "--res", "0.2"],
        "bug": ["bug", "--world", "trap", "--algorithm", "bug2"],
        "cobstacle": ["cobstacle", "polygon"],
        "traffic": ["traffic", "--n", "30", "--steps", "3"],
    }
    for command, args in runs.items():
        record = json.loads(_motionlab(installed, *args, "--json"))
        assert record["motionlab_version"] == "0.1.0" and record["command"] == command
    _motionlab(installed, "bench", "--scenarios", "empty", "--planners", "rrtconnect", "--seeds", "1", "--time", "2", "--jobs", "1", "-q")
    work = installed[2]
    assert (work / "motionlab-out" / "bench" / "report.md").is_file()
    assert sorted(p.name for p in work.iterdir()) == ["motionlab-out"]  # --json runs wrote nothing
