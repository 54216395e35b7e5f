"""``motionlab traffic``: JSON summary, method switches, output files and one-line errors."""

from __future__ import annotations

import json
import re

import pytest
from PIL import Image

from motionlab.scenarios.cli import main
from motionlab.scenarios.traffic.simulation import simulate_traffic


def run_json(capsys: pytest.CaptureFixture[str], *args: str) -> dict:
    assert main(["traffic", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_reports_pairs_seconds_and_agreement(capsys, tmp_path) -> None:
    summary = run_json(capsys, "--n", "120", "--steps", "15", "--seed", "3", "--out", str(tmp_path), "--no-gif")
    assert summary["n"] == 120 and summary["steps"] == 15
    assert set(summary["seconds"]) == {"grid", "fcl", "all_pairs"}  # all pairs runs by default for small N
    assert all(seconds > 0 for seconds in summary["seconds"].values())
    assert summary["agree"] is True
    run = simulate_traffic(120, 15, seed=3, methods=("grid",))
    assert summary["pairs_per_step"] == run.pairs_per_step  # the library run is checked against shapely
    assert summary["cells_checked"] == 9
    with Image.open(summary["files"]["png"]) as image:
        assert image.size[0] > 400


@pytest.mark.parametrize(
    ("switches", "methods"),
    [(["--no-all-pairs"], {"grid", "fcl"}), (["--no-fcl", "--all-pairs"], {"grid", "all_pairs"})],
)
def test_switches_choose_the_methods(capsys, tmp_path, switches, methods) -> None:
    summary = run_json(capsys, "--n", "50", "--steps", "3", "--out", str(tmp_path), "--no-gif", *switches)
    assert set(summary["seconds"]) == methods


def test_spacing_sets_the_neighbourhood_and_keeps_the_pairs(capsys, tmp_path) -> None:
    common = ["--n", "300", "--steps", "40", "--seed", "0", "--out", str(tmp_path), "--no-gif", "--no-fcl"]
    default = run_json(capsys, *common)
    fine = run_json(capsys, *common, "--d", "3")
    assert fine["pairs_per_step"] == default["pairs_per_step"] and sum(fine["pairs_per_step"]) > 0
    assert fine["agree"] and default["agree"]  # all pairs ran too (N <= 2000)
    assert fine["grid_spacing"] == 3.0 and fine["cells_checked"] == 11**2  # truck R = 6.13 m: ceil(2R / 3) = 5


@pytest.mark.parametrize("spacing", ["0.01", "1e-6"])
def test_tiny_spacings_run_and_keep_the_pairs(capsys, spacing) -> None:
    common = ["--n", "10", "--steps", "2", "--seed", "4", "--no-gif"]
    fine = run_json(capsys, *common, "--d", spacing)
    assert fine["pairs_per_step"] == run_json(capsys, *common)["pairs_per_step"] and fine["agree"]
    assert fine["cells_checked"] > 10**6


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--n", "20000", "--steps", "400", "--d", "1e5"], r"^motionlab traffic: error: --d: 400 steps of ~199,990,000 grid pairs .* --force"),
        (["--n", "10", "--steps", "2", "--d", "1e-9"], r"^motionlab traffic: error: --d: d = 1e-09 m is too fine for reference points up to"),
    ],
    ids=["coarse-cells-over-the-work-limit", "cells-beyond-2^30"],
)
def test_spacings_that_cannot_run_are_refused_naming_d(capsys, args, message) -> None:
    assert main(["traffic", *args, "--json", "--no-gif"]) == 2
    err = capsys.readouterr().err
    assert re.match(message, err) and len(err.strip().splitlines()) == 1


def test_writes_gif_and_text_summary(capsys, tmp_path) -> None:
    assert main(["traffic", "--n", "40", "--steps", "4", "--out", str(tmp_path / "run")]) == 0
    out = capsys.readouterr().out
    assert "methods agree    True" in out
    with Image.open(tmp_path / "run" / "traffic.gif") as animation:
        assert animation.n_frames == 4
    assert (tmp_path / "run" / "traffic.png").stat().st_size > 0
    assert (tmp_path / "run" / "traffic_grid.png").stat().st_size > 0
    assert "<html" in (tmp_path / "run" / "traffic.html").read_text(encoding="utf-8").lower()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--n", "10", "--steps", "2", "--d", "0"], "--d: expected a positive number"),
        (["--n", "0", "--steps", "2"], "n: expected a positive number of vehicles"),
        (["--n", "10", "--steps", "-1"], "steps: expected a positive number"),
        (["--n", "10", "--steps", "2", "--seed", "-1"], "seed: expected a non-negative integer"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(capsys, tmp_path, args, message) -> None:
    assert main(["traffic", *args, "--out", str(tmp_path), "--json"]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_out_must_be_a_directory(capsys, tmp_path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["traffic", "--n", "10", "--steps", "2", "--out", str(blocker), "--json", "--no-gif"]) == 2
    assert "not a directory" in capsys.readouterr().err
