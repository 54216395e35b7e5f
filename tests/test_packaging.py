"""pyproject.toml maps every package of the repository under the motionlab namespace, with its data files.

tests/test_distribution.py builds the wheel and the sdist and runs the installed commands.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from tests.conftest import REPO_ROOT

TOP_LEVEL = ("geometry", "robots", "planning", "scenarios")


def _config() -> dict:
    return tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]


def test_every_package_and_data_directory_is_listed_under_motionlab() -> None:
    on_disk = {"motionlab"}
    for top in TOP_LEVEL:
        for folder in [init.parent for init in (REPO_ROOT / top).rglob("__init__.py")] + list((REPO_ROOT / top).rglob("data")):
            on_disk.add("motionlab." + ".".join(folder.relative_to(REPO_ROOT).parts))
    assert set(_config()["packages"]) == on_disk


def test_the_repository_folders_map_to_motionlab_names() -> None:
    mapping = _config()["package-dir"]
    assert mapping == {"motionlab": "motionlab", **{f"motionlab.{top}": top for top in TOP_LEVEL}}


def test_every_data_file_is_package_data() -> None:
    patterns = _config()["package-data"]["*"]
    data_files = [p for top in TOP_LEVEL for p in (REPO_ROOT / top).rglob("data/*") if p.is_file()]
    assert data_files
    for path in data_files:
        assert any(Path(path.name).match(pattern) for pattern in patterns), path
