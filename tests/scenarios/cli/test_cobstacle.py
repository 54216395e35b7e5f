"""``motionlab cobstacle``: every kind writes its files, JSON checked against shapely and by hand, one-line errors."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import shapely
from PIL import Image

from motionlab.scenarios.cli import main


def run_json(capsys: pytest.CaptureFixture[str], tmp_path: Path, *args: str) -> dict:
    assert main(["cobstacle", *args, "--out", str(tmp_path), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    with Image.open(summary["files"]["png"]) as image:
        assert len(np.unique(np.asarray(image.convert("RGB")).reshape(-1, 3), axis=0)) > 20
    assert "<html" in Path(summary["files"]["html"]).read_text(encoding="utf-8").lower()
    return summary


def test_disk_queries_match_shapely(capsys, tmp_path: Path) -> None:
    summary = run_json(capsys, tmp_path, "disk", "--polygon", "0,0 4,0 4,3 2,1 0,3", "--radius", "0.5",
                       "--query", "2,1.4 2,1.6 5,5 4.3,3.3")
    polygon = shapely.Polygon([(0, 0), (4, 0), (4, 3), (2, 1), (0, 3)])
    for query in summary["queries"]:
        distance = polygon.distance(shapely.Point(query["point"]))
        assert query["distance"] == pytest.approx(distance)
        assert query["inside"] == (distance <= 0.5)
    assert summary["boundary_pieces"] == 1


def test_polygon_square_robot_by_hand(capsys, tmp_path: Path) -> None:
    summary = run_json(capsys, tmp_path, "polygon", "--obstacle", "3,3 5,3 5,5 3,5", "--robot", "0,0 1,0 1,1 0,1")
    assert shapely.Polygon(summary["cobstacle"]).equals(shapely.box(2, 2, 5, 5))
    assert summary["vertex_count"] == 4


@pytest.mark.parametrize(
    ("obstacle", "robot"),
    [
        ("0,0 1000000,0 0,1000000", "0,0 1,0 0,1"),  # exited 3 (IndexError)
        ("0.0000013,0.0000033 0.0000061,0.0000073 0.0000069,0.0000033", "0.0000049,-0.0000046 0.0000033,0.0000044 0.0000044,0.0000047"),
    ],
    ids=["edge-of-1e6", "micrometres"],
)
def test_polygon_at_extreme_scales_is_the_hull_of_differences(capsys, obstacle: str, robot: str) -> None:
    assert main(["cobstacle", "polygon", "--obstacle", obstacle, "--robot", robot, "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    o, a = np.array(summary["obstacle"]), np.array(summary["robot"])
    hull = shapely.MultiPoint((o[:, None] - a[None]).reshape(-1, 2)).convex_hull
    size = float(np.linalg.norm(np.ptp(np.asarray(hull.exterior.coords), axis=0)))
    assert shapely.hausdorff_distance(shapely.Polygon(summary["cobstacle"]), hull) <= 1e-9 * size
    assert summary["vertex_count"] == len(hull.exterior.coords) - 1 == 6


def test_rotating_disk_is_an_extrusion(capsys, tmp_path: Path) -> None:
    summary = run_json(capsys, tmp_path, "rotating-disk", "--counts", "20", "16", "6")
    assert summary["extrusion_mismatch"] == 0 and summary["shape"] == [6, 16, 20]
    assert 0 < summary["fraction"] < 1


@pytest.mark.parametrize(("kind", "counts"), [("pr", ["40", "30"]), ("sampled", ["15", "12", "6"])])
def test_grid_kinds(capsys, tmp_path: Path, kind: str, counts: list[str]) -> None:
    summary = run_json(capsys, tmp_path, kind, "--counts", *counts)
    assert summary["shape"] == [int(c) for c in reversed(counts)]
    assert 0 < summary["fraction"] < 1


def test_pr_obstacle_covering_everything(capsys, tmp_path: Path) -> None:
    summary = run_json(capsys, tmp_path, "pr", "--counts", "6", "8", "--obstacle", "-20,-20 45,-20 45,20 -20,20")
    assert summary["fraction"] == 1.0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["disk", "--polygon", "0,0 1,0"], "at least 3 vertices"),
        (["disk", "--polygon", "0,0 2,2 2,0 0,2"], "not simple"),
        (["disk", "--polygon", "0,0 1,0 1,nan"], "finite"),
        (["disk", "--polygon", "0,0 1 1,1"], "--polygon: expected 'x,y' pairs"),
        (["disk", "--radius", "-1"], "radius"),
        (["polygon", "--robot", "0,0 2,0 1,0.2 1,2"], r"--robot: expected a strictly convex polygon"),
        (["polygon", "--obstacle", "0,0 2,2 2,0 0,2"], r"--obstacle: not simple: edges 0 and 2 intersect"),
        (["polygon", "--robot", "0,0 1,1 2,2"], r"--robot: vertices enclose zero area"),
        (["pr", "--obstacle", "0,0 1,1 2,2"], r"--obstacle\[0\]: vertices enclose zero area"),
        (["sampled", "--counts", "1", "5", "5"], r"--counts: expected integers >= 2"),
    ],
)
def test_bad_input_is_a_one_line_error(capsys, tmp_path: Path, args: list[str], message: str) -> None:
    assert main(["cobstacle", *args, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert re.search(message, err), err
