"""The OMPL-wrapper benchmark runs: both experiments, both ways of building the OMPL objects."""

from __future__ import annotations

import subprocess
import sys


def test_every_experiment_runs_and_reports_its_edge_checks() -> None:
    # A subprocess: the benchmark seeds OMPL, which a process allows once (and its own runs spawn workers).
    command = [sys.executable, "-m", "motionlab.scenarios.disks.bench_ompl_wrappers", "--seeds", "1", "--time", "0.5", "--jobs", "2"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    for experiment in ("subspaces:", "objective:"):
        assert experiment in result.stdout
    assert result.stdout.count("edge checks per run [") == 4
