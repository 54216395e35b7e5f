"""Live meshcat viewer served on the loopback interface only.

meshcat 0.3.2's own server calls ``app.listen(port)`` with no address and so
listens on every interface, and its ``Visualizer.close()`` is broken. This is a
small tornado app instead, run on its own event loop in a daemon thread:

- ``GET /`` serves meshcat's viewer page (JavaScript inlined), which connects to
- ``/ws``, a websocket that sends the viewer's recorded scene on connect and
  forwards every command recorded afterwards.

The listening socket is bound to 127.0.0.1 (or another loopback address) and
nothing else; a busy port falls back to the next free one, never past 65535.
Requests whose ``Host`` header is not the loopback address or ``localhost`` get 403, so a web
page elsewhere cannot reach the server through DNS rebinding. A connection
that sends no complete request within ``idle_timeout`` seconds is closed, and
an open websocket whose page stops answering pings for that long is dropped,
so half-open connections are not held forever. ``stop()`` (also run by the
context manager and at interpreter exit) closes the connections, the socket
and the thread; a stopped server cannot be started again. ``wait()`` ends on
Ctrl-C or SIGTERM alike, for as many servers as run at once.
"""

from __future__ import annotations

import asyncio
import atexit
import errno
import ipaddress
import logging
import signal
import socket
import threading
from collections.abc import Callable
from types import FrameType, TracebackType

import tornado.httpserver
import tornado.netutil
import tornado.web
import tornado.websocket

from motionlab.geometry.errors import InputError, LiveServerError
from motionlab.geometry.validation import positive_float

from motionlab.scenarios.viewer.recorder import live_html
from motionlab.scenarios.viewer.scene import Viewer

logger = logging.getLogger(__name__)

DEFAULT_PORT = 7000
PORT_ATTEMPTS = 50
"""Ports tried from the requested one upwards before giving up."""
IDLE_TIMEOUT_S = 10.0
"""Seconds a connection may stay silent before its request is complete, and a websocket may leave a ping unanswered."""


def loopback_host(host: str) -> str:
    """``host`` if it is a loopback IP address; otherwise ValueError (we never listen elsewhere)."""
    try:
        address = ipaddress.ip_address(host)
    except ValueError:
        raise InputError(f"live server host: expected a loopback IP address such as 127.0.0.1, got {host!r}") from None
    if not address.is_loopback:
        raise InputError(f"live server host: {host} is not a loopback address; the live viewer only listens on loopback")
    return host


MAX_PORT = 65535


def checked_port(port: object) -> int:
    """``port`` if it is a TCP port number in [1, 65535]; ``InputError`` naming the live server port otherwise."""
    if not isinstance(port, int) or isinstance(port, bool) or not 1 <= port <= MAX_PORT:
        raise InputError(f"live server port: expected an integer in [1, 65535], got {port!r}")
    return port


def bind_loopback(host: str, port: int, attempts: int = PORT_ATTEMPTS) -> tuple[list[socket.socket], int]:
    """Listening sockets on ``host`` at the first free port in [port, min(port + attempts - 1, 65535)], and that port.

    Raises
    ------
    LiveServerError
        Starting ``live server port:`` when every port there is busy (the CLI names it ``--port``), or
        ``live server host:`` when ``host`` cannot be listened on at all (e.g. ``::1`` without IPv6).
    """
    address = loopback_host(host)
    last = min(checked_port(port) + attempts - 1, MAX_PORT)  # the OS reads 65536 as 0, "any port"
    for candidate in range(port, last + 1):
        try:
            return tornado.netutil.bind_sockets(candidate, address=address), candidate
        except OSError as error:
            if error.errno != errno.EADDRINUSE:
                raise LiveServerError(f"live server host: cannot listen on {address} port {candidate}: {error.strerror}") from error
            logger.info("port %d on %s is busy", candidate, address)
    raise LiveServerError(f"live server port: every port from {port} to {last} on {address} is busy; choose a free one")


class _SigtermAsInterrupt:
    """SIGTERM raises ``KeyboardInterrupt`` while at least one server started from the main thread runs.

    The handler is process-wide, so it is installed when the first such server
    starts and the previous one restored when the last stops (Python only lets
    the main thread change handlers; a last stop elsewhere leaves it installed
    until the next one from the main thread).
    """

    def __init__(self) -> None:
        self._holders: set[object] = set()
        self._previous: signal.Handlers | Callable[[int, FrameType | None], object] | int | None = None
        self._installed = False

    def acquire(self, holder: object) -> None:
        """Install the handler for ``holder`` if called from the main thread."""
        if threading.current_thread() is not threading.main_thread():
            return
        if not self._installed:
            self._previous = signal.signal(signal.SIGTERM, _interrupt)
            self._installed = True
        self._holders.add(holder)

    def release(self, holder: object) -> None:
        """Drop ``holder``; the last one restores the previous handler (from the main thread)."""
        self._holders.discard(holder)
        if not self._holders and self._installed and threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGTERM, self._previous)
            self._installed = False


_SIGTERM = _SigtermAsInterrupt()


class _Guarded(tornado.web.RequestHandler):
    def initialize(self, server: LiveServer) -> None:
        self.server = server

    def prepare(self) -> None:
        if self.request.host not in self.server.allowed_hosts:
            raise tornado.web.HTTPError(403)


class _PageHandler(_Guarded):
    def get(self) -> None:
        self.set_header("Content-Type", "text/html; charset=utf-8")
        self.set_header("Cache-Control", "no-store")
        self.write(self.server.page)


class _SceneSocket(tornado.websocket.WebSocketHandler):
    def initialize(self, server: LiveServer) -> None:
        self.server = server

    def prepare(self) -> None:
        if self.request.host not in self.server.allowed_hosts:
            raise tornado.web.HTTPError(403)

    def open(self) -> None:
        self.server.sockets.add(self)
        for command in self.server.viewer.recorder.commands():
            self.write_message(command, binary=True)

    def on_message(self, message: str | bytes) -> None:
        logger.debug("ignored viewer message of %d bytes", len(message))

    def on_close(self) -> None:
        self.server.sockets.discard(self)


def _interrupt(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt(f"signal {signal.Signals(signum).name}")


class LiveServer:
    """Serve a ``Viewer`` live at ``http://127.0.0.1:<port>/``.

    Parameters
    ----------
    viewer
        The scene to serve (a ``Viewer``, else ``InputError``); commands recorded into it later reach open pages.
    port
        First port to try; the next free one is used when it is busy.
    host
        A loopback IP address (anything else is refused).
    idle_timeout
        Seconds after which a connection that has not sent a complete request,
        or a websocket that does not answer pings, is closed.

    Examples
    --------
    >>> with LiveServer(viewer) as server:   # doctest: +SKIP
    ...     print(server.url)
    ...     server.wait()                    # until Ctrl-C
    """

    def __init__(
        self, viewer: Viewer, port: int = DEFAULT_PORT, host: str = "127.0.0.1", idle_timeout: float = IDLE_TIMEOUT_S
    ) -> None:
        if not isinstance(viewer, Viewer):  # an AttributeError on .title otherwise
            raise InputError(f"live server viewer: expected a Viewer, got {type(viewer).__name__}")
        checked_port(port)
        self.viewer = viewer
        self.idle_timeout = positive_float(idle_timeout, "live server idle_timeout")
        self.host = loopback_host(host)
        self.requested_port = port
        self.port: int | None = None
        self.page = live_html(viewer.title)
        self.sockets: set[_SceneSocket] = set()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._http: tornado.httpserver.HTTPServer | None = None
        self._thread: threading.Thread | None = None
        self._stopped = threading.Event()

    @property
    def url(self) -> str:
        """The page address (the server must be running)."""
        if self.port is None:
            raise LiveServerError("live server is not running")
        return f"http://{self.host}:{self.port}/"

    @property
    def allowed_hosts(self) -> frozenset[str]:
        """``Host`` header values the server answers."""
        return frozenset({f"{self.host}:{self.port}", f"localhost:{self.port}"})

    def start(self) -> LiveServer:
        """Bind the socket and start serving in a daemon thread; returns self.

        Started from the main thread, the server turns SIGTERM into
        ``KeyboardInterrupt`` until ``stop()``, so a service manager's stop
        request ends it the way Ctrl-C does; the last server's ``stop()`` restores the previous handler.

        Raises
        ------
        LiveServerError
            If no port is free (see ``bind_loopback``), or the server was stopped (create a new one).
        """
        if self._stopped.is_set():
            raise LiveServerError("live server: this server was stopped and cannot start again; create a new LiveServer")
        if self._thread is not None:
            return self
        sockets, self.port = bind_loopback(self.host, self.requested_port)
        ready = threading.Event()
        self._thread = threading.Thread(target=self._serve, args=(sockets, ready), name="motionlab-live-viewer", daemon=True)
        self._thread.start()
        if not ready.wait(timeout=10.0):
            raise LiveServerError("live server event loop did not start within 10 s")
        self.viewer.recorder.subscribe(self._forward)
        atexit.register(self.stop)
        _SIGTERM.acquire(self)
        logger.info("live viewer at %s", self.url)
        return self

    def _serve(self, sockets: list[socket.socket], ready: threading.Event) -> None:
        loop = asyncio.new_event_loop()
        asyncio.set_event_loop(loop)
        self._loop = loop
        app = tornado.web.Application(
            [(r"/", _PageHandler, {"server": self}), (r"/ws", _SceneSocket, {"server": self})],
            websocket_ping_interval=self.idle_timeout,
            websocket_ping_timeout=self.idle_timeout,
        )
        self._http = tornado.httpserver.HTTPServer(
            app, idle_connection_timeout=self.idle_timeout, body_timeout=self.idle_timeout
        )
        self._http.add_sockets(sockets)
        loop.call_soon(ready.set)
        loop.run_forever()
        loop.close()

    def _forward(self, command: bytes) -> None:
        if self._loop is not None:
            self._loop.call_soon_threadsafe(self._broadcast, command)

    def _broadcast(self, command: bytes) -> None:
        for client in list(self.sockets):
            client.write_message(command, binary=True)

    async def _shutdown(self) -> None:
        assert self._http is not None
        self._http.stop()
        for client in list(self.sockets):
            client.close()
        await self._http.close_all_connections()
        asyncio.get_running_loop().stop()

    def stop(self) -> None:
        """Close every connection and the listening socket, and end the thread (idempotent)."""
        if self._thread is None or self._stopped.is_set():
            return
        self._stopped.set()
        self.viewer.recorder.unsubscribe(self._forward)
        atexit.unregister(self.stop)
        _SIGTERM.release(self)
        if self._loop is not None and self._loop.is_running():
            asyncio.run_coroutine_threadsafe(self._shutdown(), self._loop)
        self._thread.join(timeout=5.0)
        logger.info("live viewer on port %s stopped", self.port)

    def wait(self) -> None:
        """Block until ``stop()`` is called (from another thread), Ctrl-C or SIGTERM.

        Raises
        ------
        KeyboardInterrupt
            On Ctrl-C, and on SIGTERM while a server started from the main
            thread runs (see ``start``), so a caller handles both the same way.
        """
        while not self._stopped.wait(timeout=0.5):
            pass

    def __enter__(self) -> LiveServer:
        return self.start()

    def __exit__(
        self, kind: type[BaseException] | None, value: BaseException | None, traceback: TracebackType | None
    ) -> None:
        self.stop()
