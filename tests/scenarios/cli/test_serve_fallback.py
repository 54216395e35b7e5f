"""``motionlab plan --serve`` when no port is free: the static page is still written, and it says so."""

from __future__ import annotations

import socket
from pathlib import Path

from motionlab.scenarios.viewer.live_server import PORT_ATTEMPTS

FIRST_PORT = 47000
"""Far from the default 7000, so the live-server tests running in parallel are not disturbed."""


def test_serve_falls_back_to_the_static_page_when_every_port_is_taken(cli, tmp_path: Path) -> None:
    held = []
    try:
        for port in range(FIRST_PORT, FIRST_PORT + PORT_ATTEMPTS):
            sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            try:
                sock.bind(("127.0.0.1", port))
                sock.listen(1)
                held.append(sock)
            except OSError:  # already busy: taken either way
                sock.close()
        page = tmp_path / "scene.html"
        completed = cli("plan", "--scenario", "empty", "--seed", "1", "--view", str(page), "--serve", "--port", str(FIRST_PORT))
    finally:
        for sock in held:
            sock.close()
    assert completed.returncode == 0, completed.stderr
    assert "live viewer could not start" in completed.stdout
    assert f"open the static page instead: {page}" in completed.stdout
    html = page.read_text()
    assert "<html" in html.lower() and "meshcat" in html.lower()
