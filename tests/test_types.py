"""mypy reports no error on the installed package (the issue's "types checked")."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parent.parent
PACKAGE_DIRECTORIES = ("geometry", "robots", "planning", "scenarios")


def _link_tree(root: Path) -> Path:
    """``root/motionlab`` laid out as installed: motionlab/'s files plus links to the top-level package directories."""
    package = root / "motionlab"
    package.mkdir(parents=True, exist_ok=True)
    sources = [*(REPOSITORY / "motionlab").iterdir(), *(REPOSITORY / name for name in PACKAGE_DIRECTORIES)]
    for source in sources:
        if source.name == "__pycache__":
            continue
        link = package / source.name
        if not link.is_symlink():
            link.symlink_to(source)
    return root


def test_mypy_reports_no_errors() -> None:
    cache = REPOSITORY / ".venv" / "mypy"
    tree = _link_tree(cache / "tree")
    command = [sys.executable, "-m", "mypy", "--config-file", str(REPOSITORY / "pyproject.toml"),
               "--cache-dir", str(cache / "cache"), "-p", "motionlab"]
    result = subprocess.run(command, cwd=tree, capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Success: no issues found" in result.stdout
