"""The free-space surface written as STL and GLB: what is read back, and what is refused before writing."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
import trimesh

from motionlab.geometry.errors import InputError
from motionlab.planning.gripper.surface import free_surface
from motionlab.scenarios.gripper.surface_files import export_surface


def _box_surface() -> trimesh.Trimesh:
    free = np.zeros((10, 10, 10), dtype=bool)
    free[2:6, 3:7, 1:5] = True
    return free_surface(free)


def test_export_writes_stl_and_glb_that_read_back_as_the_mesh(tmp_path: Path) -> None:
    mesh = _box_surface()
    stl, glb = export_surface(mesh, tmp_path / "new")
    assert (stl.name, glb.name) == ("free.stl", "free.glb")
    for file in (stl, glb):
        loaded = trimesh.load(file, force="mesh")
        assert len(loaded.faces) == len(mesh.faces)
        assert loaded.volume == pytest.approx(mesh.volume, rel=1e-5)


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"mesh": "mesh"}, r"^mesh: expected a trimesh.Trimesh \(free_surface's answer\), got str$"),
        ({"directory": None}, r"^directory: expected the path of a directory, got None$"),
        ({"directory": ""}, r"^directory: expected the path of a directory, got the string ''$"),
        ({"stem": "../up"}, r"^stem: expected a file name of letters, digits, '_', '\.' and '-', got the string '\.\./up'$"),
        ({"stem": 3}, r"^stem: expected a file name .*, got the number 3$"),
    ],
)
def test_export_names_the_wrong_argument(tmp_path: Path, arguments: dict[str, object], message: str) -> None:
    call = {"mesh": _box_surface(), "directory": tmp_path, "stem": "free", **arguments}
    with pytest.raises(InputError, match=message):
        export_surface(**call)  # type: ignore[arg-type]


@pytest.mark.parametrize("kind", ["file directory", "file parent", "fifo target", "directory target"])
def test_export_refuses_what_it_cannot_write_before_writing_anything(tmp_path: Path, kind: str) -> None:
    """A FIFO named free.glb blocked the GLB write until a reader came, after free.stl was written."""
    directory = tmp_path / "out"
    if kind == "file directory":
        directory.write_text("")
    elif kind == "file parent":
        (tmp_path / "file").write_text("")
        directory = tmp_path / "file" / "out"
    else:
        directory.mkdir()
        target = directory / "free.glb"
        os.mkfifo(target) if kind == "fifo target" else target.mkdir()
    with pytest.raises(InputError, match="directory"):
        export_surface(_box_surface(), directory)
    assert not (directory / "free.stl").exists()
