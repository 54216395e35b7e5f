"""Periodic marching-cubes surface: closed away from the seams, closed across them once glued."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

from motionlab.planning.gripper.grid import cspace_grid
from motionlab.planning.gripper.surface import free_surface
from motionlab.scenarios.gripper.env import load_gripper_env, sample_env_paths


def glued(mesh: trimesh.Trimesh, shape: tuple[int, ...]) -> trimesh.Trimesh:
    """Identify the faces of the cube [0, 2 pi]^3 (the torus), merging coincident vertices."""
    step = 2 * math.pi / np.array(shape)
    half_cells = np.rint(mesh.vertices / step * 2).astype(np.int64) % (2 * np.array(shape))
    return trimesh.Trimesh(half_cells.astype(float), mesh.faces, process=True)


def edge_face_counts(mesh: trimesh.Trimesh) -> set[int]:
    _, counts = np.unique(np.sort(mesh.edges, axis=1), axis=0, return_counts=True)
    return set(counts.tolist())


@pytest.mark.parametrize("seed", range(5))
def test_blob_away_from_seams_is_watertight(seed: int) -> None:
    free = np.zeros((24, 24, 24), dtype=bool)
    free[3:21, 3:21, 3:21] = np.random.default_rng(seed).random((18, 18, 18)) < 0.55
    mesh = free_surface(free)
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert edge_face_counts(mesh) == {2}


def test_ball_volume_and_orientation() -> None:
    n = 40
    centre = np.indices((n, n, n)).transpose(1, 2, 3, 0) - 20
    free = np.linalg.norm(centre, axis=-1) < 9
    mesh = free_surface(free)
    assert mesh.is_watertight
    cell = (2 * math.pi / n) ** 3
    assert mesh.volume == pytest.approx(free.sum() * cell, rel=0.03)  # positive: normals point out of free space


@pytest.mark.parametrize("path", sample_env_paths(), ids=lambda p: p.stem)
def test_sample_surfaces_close_across_the_seams(path: Path) -> None:
    grid = cspace_grid(load_gripper_env(path), (40, 36, 32))
    mesh = free_surface(grid.free)
    assert len(mesh.faces) > 0
    assert np.all(mesh.vertices >= -1e-9) and np.all(mesh.vertices <= 2 * math.pi + 1e-9)
    torus = glued(mesh, grid.free.shape)
    assert torus.is_watertight and edge_face_counts(torus) == {2}


@pytest.mark.parametrize("seed", range(40))
def test_random_small_grids_close_on_the_torus(seed: int) -> None:
    rng = np.random.default_rng(seed)
    free = rng.random(tuple(rng.integers(3, 7, 3))) < rng.uniform(0.2, 0.8)
    mesh = free_surface(free)
    if len(mesh.faces):
        assert edge_face_counts(glued(mesh, free.shape)) == {2}


def test_slab_crossing_the_seam_closes_only_when_glued() -> None:
    free = np.zeros((12, 12, 12), dtype=bool)
    free[:, :, 4:8] = True  # a slab through the whole torus along axes 1 and 2
    mesh = free_surface(free)
    assert not mesh.is_watertight  # cut open at the faces of the cube
    assert glued(mesh, free.shape).is_watertight


@pytest.mark.parametrize("value", [True, False])
def test_uniform_grid_has_no_surface(value: bool) -> None:
    assert len(free_surface(np.full((5, 5, 5), value)).faces) == 0
