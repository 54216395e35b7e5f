"""A meshcat scene kept in memory: the commands that build it, and the page that replays them.

meshcat 0.3.2 keeps a scene only inside its ZMQ/websocket server, which listens
on every network interface, and its ``static_html()`` asks that server for the
page. ``SceneRecorder`` stands in for meshcat's ``ViewerWindow`` instead: a
``meshcat.Visualizer(window=SceneRecorder())`` records every command in
meshcat's own scene tree without any server. ``static_html`` turns the commands
into the same self-contained page as meshcat's server (viewer JavaScript
inlined), with two differences: the animation is replayed after the objects it
moves (meshcat's server replays it first, before its targets exist), and the
commands are decoded in place rather than fetched from ``data:`` URLs, so the
page makes no requests at all. The live server (``motionlab.scenarios.viewer.live_server``)
sends the same commands over its websocket.
"""

from __future__ import annotations

import base64
import html
import json
from collections.abc import Callable
from importlib.resources import files
from typing import Any

import umsgpack
from meshcat.servers.tree import SceneTree, find_node, walk

VIEWER_DIST = files("meshcat") / "viewer" / "dist"
"""meshcat's built viewer: ``main.min.js`` (three.js and the viewer, ~850 kB)."""

Listener = Callable[[bytes], None]


class SceneRecorder:
    """Records meshcat commands in a scene tree; a drop-in ``window`` for ``meshcat.Visualizer``.

    Later commands for a path replace earlier ones the way meshcat's server
    does (a new object clears the node's properties); one animation is kept,
    the last one sent.
    """

    def __init__(self) -> None:
        self._tree = SceneTree()
        self._animation: bytes | None = None
        self._listeners: list[Listener] = []

    def send(self, command: Any) -> None:
        """Record one meshcat command (``SetObject``, ``SetTransform``, ``SetProperty``, ``SetAnimation``)."""
        data = command.lower()
        packed = umsgpack.packb(data)
        kind = data["type"]
        if kind == "set_animation":
            self._animation = packed
        else:
            node = find_node(self._tree, [part for part in data["path"].split("/") if part])
            if kind == "set_object":
                node.object = packed
                node.properties = []
            elif kind == "set_transform":
                node.transform = packed
            elif kind == "set_property":
                node.properties.append(packed)
            else:
                raise ValueError(f"meshcat command {kind!r} is not supported by the scene recorder")
        for listener in self._listeners:
            listener(packed)

    def subscribe(self, listener: Listener) -> None:
        """Call ``listener(packed_command)`` for every command recorded from now on."""
        self._listeners.append(listener)

    def unsubscribe(self, listener: Listener) -> None:
        """Stop calling ``listener``."""
        self._listeners.remove(listener)

    def commands(self) -> list[bytes]:
        """Every command that rebuilds the scene, msgpack-encoded, parents first, the animation last."""
        packed: list[bytes] = []
        for node in walk(self._tree):
            if node.object is not None:
                packed.append(node.object)
            packed.extend(node.properties)
            if node.transform is not None:
                packed.append(node.transform)
        if self._animation is not None:
            packed.append(self._animation)
        return packed


_PAGE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title><link rel="icon" href="data:,">
<style>body {{ margin: 0; }} #meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>{viewer_js}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
{start}
</script>
</body>
</html>
"""

_REPLAY = """(function () {{
  var commands = {commands};
  for (var k = 0; k < commands.length; k++) {{
    var text = atob(commands[k]);
    var bytes = new Uint8Array(text.length);
    for (var i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
    viewer.handle_command_bytearray(bytes);
  }}
}})();"""

_CONNECT = 'viewer.connect("ws://" + window.location.host + "/ws");'


def _viewer_js() -> str:
    return (VIEWER_DIST / "main.min.js").read_text(encoding="utf-8")


def static_html(commands: list[bytes], title: str) -> str:
    """A self-contained page that builds the scene from ``commands`` with no network access."""
    encoded = json.dumps([base64.b64encode(c).decode("ascii") for c in commands])
    start = _REPLAY.format(commands=encoded)
    return _PAGE.format(title=html.escape(title), viewer_js=_viewer_js(), start=start)


def live_html(title: str) -> str:
    """The page of the live server: the viewer, connected to the websocket ``/ws`` of its own host."""
    return _PAGE.format(title=html.escape(title), viewer_js=_viewer_js(), start=_CONNECT)
