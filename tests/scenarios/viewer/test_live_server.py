"""The live server listens on loopback only, falls back to a free port, refuses foreign Host headers, stops cleanly."""

from __future__ import annotations

import ipaddress
import signal
import socket
import threading
import time
import urllib.error
import urllib.request
from collections.abc import Callable, Iterator

import psutil
import pytest

from motionlab.geometry.errors import InputError, LiveServerError
from motionlab.geometry.shapes import Disk
from motionlab.scenarios.viewer.live_server import LiveServer, loopback_host
from motionlab.scenarios.viewer.scene import Viewer


def non_loopback_ipv4() -> str | None:
    """An IPv4 address of this machine that is not loopback, or None."""
    for addresses in psutil.net_if_addrs().values():
        for address in addresses:
            if address.family == socket.AF_INET and not ipaddress.ip_address(address.address).is_loopback:
                return address.address
    return None


def refused(host: str, port: int) -> bool:
    try:
        with socket.create_connection((host, port), timeout=2.0):
            return False
    except OSError:
        return True


@pytest.fixture
def viewer() -> Viewer:
    v = Viewer(title="live test")
    v.add_shape("workspace/robots/robot0", Disk(0.1))
    return v


def test_live_server_does_not_listen_on_a_non_loopback_address(viewer: Viewer) -> None:
    address = non_loopback_ipv4()
    if address is None:
        pytest.skip("this machine has no non-loopback IPv4 address to probe")
    with socket.socket() as exposed:  # positive control: a socket on all interfaces is reachable at that address
        exposed.bind(("0.0.0.0", 0))
        exposed.listen()
        assert not refused(address, exposed.getsockname()[1])
    with LiveServer(viewer, port=7400) as server:
        assert not refused("127.0.0.1", server.port)
        assert refused(address, server.port)
        connections = [c for c in psutil.net_connections("tcp") if c.laddr and c.laddr.port == server.port and c.status == "LISTEN"]
        assert connections and all(ipaddress.ip_address(c.laddr.ip).is_loopback for c in connections)


@pytest.mark.parametrize("host", ["0.0.0.0", "::", "192.0.2.7", "localhost", "example.org"])
def test_non_loopback_hosts_are_refused(viewer: Viewer, host: str) -> None:
    with pytest.raises(ValueError, match="loopback"):
        LiveServer(viewer, host=host)


def test_loopback_host_accepts_loopback_addresses() -> None:
    assert loopback_host("127.0.0.1") == "127.0.0.1" and loopback_host("::1") == "::1"


def test_busy_port_falls_back_to_the_next_free_one(viewer: Viewer) -> None:
    with socket.socket() as blocker:
        blocker.bind(("127.0.0.1", 0))
        blocker.listen()
        busy = blocker.getsockname()[1]
        with LiveServer(viewer, port=busy) as server:
            assert server.port > busy
            with urllib.request.urlopen(server.url, timeout=5) as response:
                assert b"MeshCat.Viewer" in response.read() and response.status == 200


def test_foreign_host_header_is_forbidden(viewer: Viewer) -> None:
    with LiveServer(viewer, port=7450) as server:
        request = urllib.request.Request(server.url, headers={"Host": f"attacker.example:{server.port}"})
        with pytest.raises(urllib.error.HTTPError, match="403"):
            urllib.request.urlopen(request, timeout=5)


def test_stop_closes_the_port(viewer: Viewer) -> None:
    server = LiveServer(viewer, port=7500).start()
    port = server.port
    assert not refused("127.0.0.1", port)
    server.stop()
    server.stop()  # idempotent
    assert refused("127.0.0.1", port)


@pytest.mark.parametrize("sent", [b"", b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n"], ids=["nothing", "half a request"])
def test_a_silent_connection_is_closed_after_the_idle_timeout(viewer: Viewer, sent: bytes) -> None:
    with LiveServer(viewer, port=7550, idle_timeout=0.5) as server:
        with socket.create_connection(("127.0.0.1", server.port), timeout=60.0) as silent:
            silent.sendall(sent)
            assert silent.recv(1024) == b""  # the server hung up; without the timeout this blocks for 60 s and fails
        with urllib.request.urlopen(server.url, timeout=5) as response:  # the server itself still answers
            assert response.status == 200


@pytest.mark.parametrize("idle_timeout", [0.0, -1.0, float("nan"), "10"])
def test_bad_idle_timeouts_are_refused(viewer: Viewer, idle_timeout: object) -> None:
    with pytest.raises(ValueError, match="idle_timeout"):
        LiveServer(viewer, idle_timeout=idle_timeout)  # type: ignore[arg-type]


@pytest.mark.parametrize("given", [3, None, "scene"])
def test_what_is_not_a_viewer_is_refused_by_name(given: object) -> None:
    """An AttributeError (``'int' object has no attribute 'title'``) before."""
    with pytest.raises(InputError, match=rf"^live server viewer: expected a Viewer, got {type(given).__name__}$"):
        LiveServer(given)  # type: ignore[arg-type]


def listening(port: int) -> list[str]:
    """Addresses any process on this machine listens on at ``port`` (psutil)."""
    return [c.laddr.ip for c in psutil.net_connections("inet") if c.status == psutil.CONN_LISTEN and c.laddr.port == port]


@pytest.mark.parametrize("host", ["127.0.0.1", "::1"])
def test_nothing_listens_on_a_wildcard_address(viewer: Viewer, host: str) -> None:
    """Needs no second interface, unlike the reachability probe above: meshcat's own server would show 0.0.0.0 or ::."""
    try:
        server = LiveServer(viewer, port=7650, host=host).start()
    except LiveServerError as error:  # a machine without IPv6
        pytest.skip(str(error))
    with server:
        assert listening(server.port) == [host]


def our_threads() -> set[str]:
    return {thread.name for thread in threading.enumerate()}


def settled(holds: Callable[[], bool], polls: int = 50) -> bool:
    """Whether ``holds()`` comes true within ``polls`` tries 0.1 s apart."""
    for _ in range(polls):
        if holds():
            return True
        time.sleep(0.1)
    return False


def test_stop_leaves_no_thread_and_no_socket_behind(viewer: Viewer) -> None:
    process = psutil.Process()
    threads, count = our_threads(), process.num_threads()
    children = set(process.children(recursive=True))  # an earlier test's fork server may be running
    server = LiveServer(viewer, port=7700).start()
    with urllib.request.urlopen(server.url, timeout=5) as response:
        assert response.status == 200
    assert "motionlab-live-viewer" in our_threads() and process.num_threads() > count
    server.stop()
    assert our_threads() <= threads  # an earlier test's thread may end meanwhile, none may be left by this one
    assert settled(lambda: process.num_threads() <= count)  # the OS thread ends a moment after Python's join returns
    assert [c for c in process.net_connections("inet") if c.laddr.port == server.port] == []
    assert set(process.children(recursive=True)) <= children
    with pytest.raises(LiveServerError, match="was stopped and cannot start again"):  # it answered with a dead URL before
        server.start()


def page_of(server: LiveServer) -> bytes:
    with urllib.request.urlopen(server.url, timeout=5) as response:
        return response.read()


def test_two_servers_at_once_serve_and_stop_independently(viewer: Viewer) -> None:
    """SIGTERM was left raising KeyboardInterrupt after both stopped, and was the default while the second ran."""
    original = signal.getsignal(signal.SIGTERM)
    first = LiveServer(viewer, port=7750).start()
    second = LiveServer(Viewer(title="second"), port=7750).start()
    assert first.port != second.port
    assert b"<title>live test</title>" in page_of(first) and b"<title>second</title>" in page_of(second)
    first.stop()
    assert refused("127.0.0.1", first.port) and b"<title>second</title>" in page_of(second)
    assert signal.getsignal(signal.SIGTERM) is not original  # the second server still turns SIGTERM into Ctrl-C
    second.stop()
    assert signal.getsignal(signal.SIGTERM) is original


@pytest.fixture
def last_port_taken() -> Iterator[int]:
    """Port 65535 on loopback, held by a listening socket for the test."""
    with socket.socket() as blocker:
        try:
            blocker.bind(("127.0.0.1", 65535))
        except OSError:
            pytest.skip("port 65535 is taken by another process")
        blocker.listen()
        yield 65535


def test_ports_run_out_at_65535_not_on_a_random_port(viewer: Viewer, last_port_taken: int) -> None:
    """65536 reached the OS as port 0, so the server listened on a random port and printed :65536 as its URL."""
    before = {c.laddr.port for c in psutil.Process().net_connections("inet") if c.status == psutil.CONN_LISTEN}
    with pytest.raises(LiveServerError, match=r"^live server port: every port from 65535 to 65535 on 127.0.0.1 is busy"):
        LiveServer(viewer, port=last_port_taken).start()
    after = {c.laddr.port for c in psutil.Process().net_connections("inet") if c.status == psutil.CONN_LISTEN}
    assert after == before


def test_plan_serve_names_the_port_flag_when_no_port_is_free(cli, tmp_path, last_port_taken: int) -> None:
    page = tmp_path / "scene.html"
    completed = cli("plan", "--scenario", "empty", "--seed", "1", "--view", str(page), "--serve", "--port", str(last_port_taken))
    assert completed.returncode == 0, completed.stderr
    assert "live viewer could not start (--port: every port from 65535 to 65535 on 127.0.0.1 is busy; choose a free one)" in completed.stdout
    assert page.stat().st_size > 0
