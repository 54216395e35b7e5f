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
page makes no requests at all. The page is bounded: a command that would take
it past ``max_page_bytes`` is refused (``InputError`` naming the limit) before
it is recorded. The live server (``motionlab.scenarios.viewer.live_server``)
sends the same commands over its websocket.
"""

from __future__ import annotations

import base64
import html
import json
from collections.abc import Callable
from functools import cache
from importlib.resources import files
from typing import Any

import umsgpack
from meshcat.servers.tree import TreeNode, find_node, walk

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import integer

VIEWER_DIST = files("meshcat") / "viewer" / "dist"
"""meshcat's built viewer: ``main.min.js`` (three.js and the viewer, ~850 kB)."""

Listener = Callable[[bytes], None]

MAX_PAGE_BYTES = 64 * 2**20
"""Default largest page (bytes, the ~850 kB viewer JavaScript included): about 500k animated frames, or 2M points."""


def encoded_bytes(command: bytes) -> int:
    """Bytes one command takes in the page: its base64 text, two quotes and a comma (the last has none)."""
    return 4 * ((len(command) + 2) // 3) + 3


def _scene_tree() -> TreeNode:
    """A meshcat scene-tree node whose ``properties`` map a property name to its packed command."""
    node = TreeNode(_scene_tree)
    node.properties = {}
    return node


class SceneRecorder:
    """Records meshcat commands in a scene tree; a drop-in ``window`` for ``meshcat.Visualizer``.

    Later commands for a path replace earlier ones the way meshcat's server
    does (a new object clears the node's properties), a property set again
    replaces its earlier value (meshcat's server keeps every one, so aiming the
    camera in a loop grew the page without bound); one animation is kept, the
    last one sent.

    Parameters
    ----------
    title
        The page title (its length counts towards the page size).
    max_page_bytes
        Largest ``static_html`` page (bytes); a command that would pass it raises ``InputError``.
    """

    def __init__(self, title: str = "", max_page_bytes: int = MAX_PAGE_BYTES) -> None:
        self._tree = _scene_tree()
        self._animation: bytes | None = None
        self._listeners: list[Listener] = []
        self.max_page_bytes = integer(max_page_bytes, "max_page_bytes")
        self._page_bytes = len(static_html([], title).encode("utf-8"))
        self.require_room(0, "the empty page")

    @property
    def page_bytes(self) -> int:
        """Size of ``static_html(self.commands(), title)`` in bytes (UTF-8), counting one comma too many."""
        return self._page_bytes

    def require_room(self, added: int, what: str) -> None:
        """``InputError`` naming the limit if ``added`` more bytes would take the page past ``max_page_bytes``."""
        if self._page_bytes + added > self.max_page_bytes:
            raise InputError(
                f"{what} would make the page at least {self._page_bytes + added} bytes, over the limit of"
                f" {self.max_page_bytes} bytes (max_page_bytes); draw fewer shapes, points or frames",
                field="page size",
            )

    def send(self, command: Any) -> None:
        """Record one meshcat command (``SetObject``, ``SetTransform``, ``SetProperty``, ``SetAnimation``).

        Raises
        ------
        InputError
            If the page would pass ``max_page_bytes``; nothing is recorded then.
        """
        data = command.lower()
        packed = umsgpack.packb(data)
        kind = data["type"]
        node = None if kind == "set_animation" else find_node(self._tree, [part for part in data["path"].split("/") if part])
        replaced = self._replaced(data, node)
        added = encoded_bytes(packed) - sum(encoded_bytes(c) for c in replaced)
        self.require_room(added, f"{kind} {data.get('path', '')}".strip())
        self._page_bytes += added
        if node is None:
            self._animation = packed
        elif kind == "set_object":
            node.object = packed
            node.properties = {}
        elif kind == "set_transform":
            node.transform = packed
        else:
            node.properties[data["property"]] = packed
        for listener in self._listeners:
            listener(packed)

    def _replaced(self, data: dict[str, Any], node: TreeNode | None) -> list[bytes]:
        """The recorded commands the command ``data`` for ``node`` (None for the animation) replaces."""
        kind = data["type"]
        if node is None:
            earlier = self._animation
        elif kind == "set_object":
            return ([] if node.object is None else [node.object]) + list(node.properties.values())
        elif kind == "set_transform":
            earlier = node.transform
        elif kind == "set_property":
            earlier = node.properties.get(data["property"])
        else:
            raise ValueError(f"meshcat command {kind!r} is not supported by the scene recorder")
        return [] if earlier is None else [earlier]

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
            packed.extend(node.properties.values())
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


@cache
def _viewer_js() -> str:
    return (VIEWER_DIST / "main.min.js").read_text(encoding="utf-8")


def static_html(commands: list[bytes], title: str) -> str:
    """A self-contained page that builds the scene from ``commands`` with no network access."""
    encoded = json.dumps([base64.b64encode(c).decode("ascii") for c in commands], separators=(",", ":"))
    start = _REPLAY.format(commands=encoded)
    return _PAGE.format(title=html.escape(title), viewer_js=_viewer_js(), start=start)


def live_html(title: str) -> str:
    """The page of the live server: the viewer, connected to the websocket ``/ws`` of its own host."""
    return _PAGE.format(title=html.escape(title), viewer_js=_viewer_js(), start=_CONNECT)
