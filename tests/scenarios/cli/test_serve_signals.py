"""``motionlab plan --serve`` stops the same way on SIGTERM as on Ctrl-C (SIGINT): one message, exit status 0."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest

from tests.conftest import REPO_ROOT

FIRST_PORT = 47300
"""Away from the default 7000 and from the other live-server tests."""


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_the_live_viewer_stops_cleanly_on_the_signal(signum: signal.Signals) -> None:
    command = [sys.executable, "-m", "motionlab.scenarios.cli", "plan", "--scenario", "empty", "--seed", "1",
               "--serve", "--port", str(FIRST_PORT + 10 * (signum == signal.SIGTERM))]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=REPO_ROOT)
    try:
        lines = []
        for line in process.stdout:  # type: ignore[union-attr]
            lines.append(line)
            if line.startswith("live viewer:"):
                break
        assert lines and lines[-1].startswith("live viewer: http://127.0.0.1:"), "".join(lines)
        os.kill(process.pid, signum)
        rest, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == 0, err
    assert rest.strip() == "live viewer stopped"
    assert "Traceback" not in err
