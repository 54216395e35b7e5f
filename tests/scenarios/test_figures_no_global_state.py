"""Importing the figure modules leaves matplotlib's global state alone: no backend switch, no pyplot."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

MODULES = (
    "motionlab.scenarios.benchmark.plots",
    "motionlab.scenarios.bug.figures",
    "motionlab.scenarios.cobstacle.figures",
    "motionlab.scenarios.ddrive.figures",
    "motionlab.scenarios.disks.figures",
    "motionlab.scenarios.gripper.figures",
    "motionlab.scenarios.traffic.figures",
)

PROBE = f"""
import sys
import matplotlib
for name in {MODULES!r}:
    __import__(name)
print(matplotlib.get_backend(), "matplotlib.pyplot" in sys.modules)
"""


def test_imports_keep_the_users_backend_and_skip_pyplot() -> None:
    env = {**os.environ, "MPLBACKEND": "svg"}  # the user's choice, which matplotlib.use("Agg") would override
    root = Path(__file__).resolve().parents[2]
    completed = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, env=env, cwd=root, check=True)
    assert completed.stdout.split() == ["svg", "False"]

