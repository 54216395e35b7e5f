"""Writing the gripper's free-space surface (``motionlab.planning.gripper.surface.free_surface``) as mesh files."""

from __future__ import annotations

import os
import re
from pathlib import Path

import trimesh

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import described, require_type
from motionlab.scenarios.output_files import checked_directory, checked_outputs
from motionlab.scenarios.problems.input_file import input_path

_STEM = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*", re.ASCII)


def export_surface(mesh: trimesh.Trimesh, directory: str | os.PathLike[str], stem: str = "free") -> tuple[Path, Path]:
    """Write ``mesh`` as ``<stem>.stl`` and ``<stem>.glb`` into ``directory`` (created if missing); returns both paths.

    Raises
    ------
    InputError
        Naming the field: ``mesh`` not a ``trimesh.Trimesh``, ``directory`` not a path or not a directory
        that exists or can be created and written (``checked_directory``),
        ``stem`` not a plain file name (letters, digits, ``_``, ``.``, ``-``), or a directory, FIFO or device
        where a file would go, all before anything is written.
    """
    require_type(mesh, trimesh.Trimesh, "mesh", "a trimesh.Trimesh (free_surface's answer)")
    if not isinstance(stem, str) or not _STEM.fullmatch(stem):
        raise InputError(f"stem: expected a file name of letters, digits, '_', '.' and '-', got {described(stem)}")
    out = checked_directory(input_path(directory, "directory", field="directory"), "directory")
    stl, glb = out / f"{stem}.stl", out / f"{stem}.glb"
    checked_outputs(out, (stl.name, glb.name), "directory")
    out.mkdir(parents=True, exist_ok=True)
    mesh.export(stl, file_type="stl")
    trimesh.Scene(mesh).export(glb, file_type="glb")
    return stl, glb
