"""The meshcat viewer: planar scenes, animated paths, planner graphs and C-space content.

``Viewer`` builds a meshcat scene from plain data (shapes, point arrays,
meshes, per-frame transforms) and never computes planning results. Node paths
are ``/``-separated names such as ``"workspace/robots/robot0"``; in the browser a
node is ``window.viewer.scene_tree.children.meshcat.children.workspace...``.
Everything lives in the plane z = 0 unless given a height; workspace units are
the scene's metres.

The scene is recorded in memory (``motionlab.scenarios.meshcat_scene``), so building it
needs no server: ``save_html`` writes a self-contained page, and
``motionlab.scenarios.live_server.LiveServer`` serves the same scene on 127.0.0.1.

The scenario-level helpers (``add_scenario``, ``animate_disk_path``,
``add_planner_graph``, ``add_grid_cloud``, ``add_cspace_mesh``) turn a
``Scenario``, a path, a ``PlannerGraph``, a grid or a mesh into nodes.
"""

from __future__ import annotations

import io
import logging
import math
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

import meshcat
import meshcat.geometry as mg
import numpy as np
import trimesh
from numpy.typing import NDArray
from PIL import Image, ImageDraw, ImageFont

from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Rectangle, Shape
from motionlab.geometry.validation import GeometryInputError, finite_array, finite_float, positive_float
from motionlab.planning.problem import Scenario
from motionlab.planning.result import PlannerGraph
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.meshcat_scene import SceneRecorder, static_html

Array = NDArray[np.float64]

logger = logging.getLogger(__name__)

SHAPE_HEIGHT = 0.02
"""Default thickness of extruded planar shapes (workspace units)."""

_NODE_PATH = re.compile(r"^[A-Za-z0-9_.-]+(/[A-Za-z0-9_.-]+)*$")
_LABEL_PX = 64
"""Font size of the axis-label textures (pixels)."""


def _node_path(path: object) -> str:
    if not isinstance(path, str) or not _NODE_PATH.match(path):
        raise GeometryInputError(
            f"node path: expected names of letters, digits, '_', '.', '-' joined by '/', got {path!r}"
        )
    return path


def _color(value: object, field: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= int(value) <= 0xFFFFFF:
        raise GeometryInputError(f"{field}: expected a 0xRRGGBB integer, got {value!r}")
    return int(value)


def _opacity(value: object, field: str) -> float:
    number = finite_float(value, field)
    if not 0.0 < number <= 1.0:
        raise GeometryInputError(f"{field}: expected an opacity in (0, 1], got {value!r}")
    return number


def _points3(points: object, field: str, minimum: int) -> Array:
    """(k, 2) or (k, 3) finite points as (k, 3), z = 0 for planar input."""
    columns = np.shape(points)[-1] if np.ndim(points) == 2 else 3
    checked = finite_array(points, field, (None, 2 if columns == 2 else 3))
    if len(checked) < minimum:
        raise GeometryInputError(f"{field}: expected at least {minimum} points, got {len(checked)}")
    if columns == 2:
        checked = np.column_stack([checked, np.zeros(len(checked))])
    return checked


def _translation(x: float, y: float, z: float) -> Array:
    transform = np.eye(4)
    transform[:3, 3] = (x, y, z)
    return transform


def planar_transforms(poses: object) -> Array:
    """Planar poses (T, 3) ``(x, y, theta)`` (units, radians) as homogeneous transforms (T, 4, 4)."""
    p = finite_array(poses, "poses", (None, 3))
    c, s = np.cos(p[:, 2]), np.sin(p[:, 2])
    transforms = np.repeat(np.eye(4)[None], len(p), axis=0)
    transforms[:, 0, 0], transforms[:, 0, 1], transforms[:, 1, 0], transforms[:, 1, 1] = c, -s, s, c
    transforms[:, 0, 3], transforms[:, 1, 3] = p[:, 0], p[:, 1]
    return transforms


class _Placed(mg.Object):
    """A meshcat object with a fixed local transform (its geometry's intrinsic placement)."""

    def __init__(self, kind: str, geometry: mg.Geometry, material: mg.Material, local: Array) -> None:
        super().__init__(geometry, material)
        self._type = kind
        self.local = local

    def lower(self) -> dict:
        data = super().lower()
        data["object"]["matrix"] = [float(v) for v in self.local.T.flatten()]
        return data


def _shape_geometry(shape: Shape, height: float) -> tuple[mg.Geometry, Array, Array]:
    """(geometry, local transform, pose transform) of a planar shape extruded to ``height``."""
    if isinstance(shape, Disk):
        local = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])  # y axis -> z axis
        return mg.Cylinder(height, shape.radius), local, planar_transforms([[shape.pose.x, shape.pose.y, 0.0]])[0]
    if isinstance(shape, (Rectangle, OrientedBox)):
        pose = shape.pose
        box = mg.Box([2.0 * shape.half_x, 2.0 * shape.half_y, height])
        return box, np.eye(4), planar_transforms([[pose.x, pose.y, pose.theta]])[0]
    if isinstance(shape, ConvexPolygon):
        v = shape.local_vertices
        half = 0.5 * height
        prism = np.vstack([np.column_stack([v, np.full(len(v), -half)]), np.column_stack([v, np.full(len(v), half)])])
        hull = trimesh.Trimesh(vertices=prism).convex_hull
        geometry = mg.TriangularMeshGeometry(hull.vertices, hull.faces)
        pose = shape.pose
        return geometry, np.eye(4), planar_transforms([[pose.x, pose.y, pose.theta]])[0]
    raise GeometryInputError(f"shape: expected a Disk, Rectangle, OrientedBox or ConvexPolygon, got {type(shape).__name__}")


def _label_texture(text: str, color: int) -> mg.ImageTexture:
    font = ImageFont.load_default(size=_LABEL_PX)
    left, top, right, bottom = font.getbbox(text)
    image = Image.new("RGBA", (right - left + 8, bottom - top + 8), (0, 0, 0, 0))
    rgb = ((color >> 16) & 255, (color >> 8) & 255, color & 255, 255)
    ImageDraw.Draw(image).text((4 - left, 4 - top), text, font=font, fill=rgb)
    buffer = io.BytesIO()
    image.save(buffer, format="PNG")
    return mg.ImageTexture(mg.PngImage(buffer.getvalue())), image.size


class _SpriteMaterial(mg.GenericMaterial):
    _type = "SpriteMaterial"


class Viewer:
    """A meshcat scene built from plain data, exported as a static page or served live.

    Parameters
    ----------
    title : str
        Page title.

    Notes
    -----
    Each ``add_*`` call creates (or replaces) one node. A planar shape's pose is
    the node's transform, which ``animate`` overrides frame by frame; the
    shape's height offset ``z`` stays with the geometry.
    """

    def __init__(self, title: str = "motionlab") -> None:
        if not isinstance(title, str):
            raise GeometryInputError(f"title: expected a string, got {title!r}")
        self.title = title
        self.recorder = SceneRecorder()
        self._vis = meshcat.Visualizer(window=self.recorder)
        self._nodes: set[str] = set()
        self.animation_frames = 0
        self._vis["/Axes"].set_property("visible", False)  # meshcat's triad marks the orbit centre, not our origin

    @property
    def nodes(self) -> frozenset[str]:
        """Paths of the nodes added so far."""
        return frozenset(self._nodes)

    def _set(self, path: str, obj: mg.Object, transform: Array | None = None) -> None:
        path = _node_path(path)
        node = self._vis[path]
        node.set_object(obj)
        node.set_transform(np.eye(4) if transform is None else transform)
        self._nodes.add(path)

    def add_shape(
        self,
        path: str,
        shape: Shape,
        color: int = 0x888888,
        opacity: float = 1.0,
        z: float = 0.0,
        height: float = SHAPE_HEIGHT,
    ) -> None:
        """Add a planar shape at its pose, extruded along z and centred at height ``z``.

        Disks become cylinders, rectangles and oriented boxes become boxes,
        convex polygons become prisms (trimesh convex hull of the extruded
        vertices). Drawn in flat (unlit) colour, as seen from above.
        """
        geometry, local, pose = _shape_geometry(shape, positive_float(height, "height"))
        local = _translation(0.0, 0.0, finite_float(z, "z")) @ local
        material = mg.MeshBasicMaterial(color=_color(color, "color"), opacity=_opacity(opacity, "opacity"))
        self._set(path, _Placed("Mesh", geometry, material, local), pose)

    def add_polyline(self, path: str, points: object, color: int = 0x000000) -> None:
        """Add a line through (k, 2) or (k, 3) points, k >= 2 (workspace units)."""
        p = _points3(points, "polyline points", 2)
        material = mg.LineBasicMaterial(color=_color(color, "color"))
        self._set(path, mg.Line(mg.PointsGeometry(p.T.astype(np.float32)), material))

    def add_segments(self, path: str, starts: object, ends: object, color: int = 0x000000) -> None:
        """Add line segments ``starts[i] -> ends[i]``, each (m, 2) or (m, 3), m >= 1."""
        a, b = _points3(starts, "segment starts", 1), _points3(ends, "segment ends", 1)
        if a.shape != b.shape:
            raise GeometryInputError(f"segments: starts {a.shape} and ends {b.shape} differ in shape")
        interleaved = np.stack([a, b], axis=1).reshape(-1, 3)
        material = mg.LineBasicMaterial(color=_color(color, "color"))
        self._set(path, mg.LineSegments(mg.PointsGeometry(interleaved.T.astype(np.float32)), material))

    def add_point_cloud(self, path: str, points: object, colors: object, point_size: float = 0.01) -> None:
        """Add points (m, 3) with RGB ``colors`` (m, 3) in [0, 1]; ``point_size`` in workspace units."""
        p = _points3(points, "point cloud points", 1)
        c = finite_array(colors, "point cloud colors", (len(p), 3))
        if c.min() < 0.0 or c.max() > 1.0:
            raise GeometryInputError("point cloud colors: expected RGB values in [0, 1]")
        geometry = mg.PointsGeometry(p.T.astype(np.float32), color=c.T.astype(np.float32))
        material = mg.PointsMaterial(size=positive_float(point_size, "point_size"))
        self._set(path, mg.Points(geometry, material))

    def add_mesh(self, path: str, mesh: trimesh.Trimesh, color: int = 0x33AA33, opacity: float = 1.0) -> None:
        """Add a triangle mesh, lit (Lambert), both sides drawn."""
        if not isinstance(mesh, trimesh.Trimesh):
            raise GeometryInputError(f"mesh: expected a trimesh.Trimesh, got {type(mesh).__name__}")
        if len(mesh.faces) == 0:
            raise GeometryInputError("mesh: has no faces (nothing to draw); was the surface empty?")
        vertices = finite_array(mesh.vertices, "mesh vertices", (None, 3))
        geometry = mg.TriangularMeshGeometry(vertices, np.asarray(mesh.faces))
        material = mg.MeshLambertMaterial(color=_color(color, "color"), opacity=_opacity(opacity, "opacity"))
        self._set(path, mg.Mesh(geometry, material))

    def add_axis_labels(
        self, path: str, names: Sequence[str], extent: Sequence[float], color: int = 0x222222
    ) -> None:
        """Add three axes from the origin of ``path`` with lengths ``extent`` and a label at each tip.

        Labels are camera-facing sprites whose height is 8 % of the longest axis.
        """
        if isinstance(names, str) or len(names) != 3 or not all(isinstance(n, str) and n for n in names):
            raise GeometryInputError(f"axis names: expected three non-empty strings, got {names!r}")
        lengths = finite_array(extent, "axis extent", (3,))
        if np.any(lengths <= 0):
            raise GeometryInputError(f"axis extent: expected three positive lengths, got {lengths.tolist()}")
        tips = np.diag(lengths)
        self.add_segments(f"{path}/lines", np.zeros((3, 3)), tips, color=color)
        size = 0.08 * float(lengths.max())
        for name, tip in zip(names, tips):
            texture, (width, height) = _label_texture(name, _color(color, "color"))
            material = _SpriteMaterial(map=texture, transparent=True)
            scale = np.diag([size * width / height, size, 1.0, 1.0])
            at = _translation(*(tip + size * np.sign(tip)))
            self._set(f"{path}/{_safe_name(name)}", _Placed("Sprite", mg.Box([1, 1, 1]), material, scale), at)

    def place_group(self, group: str, offset: Sequence[float] = (0.0, 0.0, 0.0), scale: float = 1.0) -> None:
        """Move and uniformly scale everything under ``group`` (a prefix of added node paths)."""
        group = _node_path(group)
        if not any(node == group or node.startswith(group + "/") for node in self._nodes):
            raise GeometryInputError(f"place_group: no node under {group!r}; nodes start with {self._roots()}")
        move = finite_array(offset, "offset", (3,))
        transform = _translation(*move) @ np.diag([positive_float(scale, "scale")] * 3 + [1.0])
        self._vis[group].set_transform(transform)

    def _roots(self) -> list[str]:
        return sorted({node.split("/")[0] for node in self._nodes})

    def animate(self, tracks: Mapping[str, object], fps: float = 30.0, play: bool = True) -> None:
        """Animate nodes with per-frame transforms; replaces any earlier animation.

        Parameters
        ----------
        tracks
            Node path -> (T, 4, 4) homogeneous transforms, the same T >= 1 for every node.
        fps
            Frames per second of the playback.
        play
            Start playing when the page opens (meshcat's controls play, pause and scrub).
        """
        if not tracks:
            raise GeometryInputError("animate: expected at least one node track")
        rate = positive_float(fps, "fps")
        checked: dict[str, Array] = {}
        for path, transforms in tracks.items():
            if _node_path(path) not in self._nodes:
                raise GeometryInputError(f"animate: unknown node path {path!r}; added nodes: {sorted(self._nodes)}")
            checked[path] = finite_array(transforms, f"animate[{path!r}]", (None, 4, 4))
        counts = {len(t) for t in checked.values()}
        if len(counts) != 1 or 0 in counts:
            raise GeometryInputError(f"animate: expected the same non-zero frame count for every node, got {sorted(counts)}")
        animation = meshcat.animation.Animation(default_framerate=rate)
        for path, transforms in checked.items():
            for frame, transform in enumerate(transforms):
                with animation.at_frame(self._vis, frame) as at:
                    at[path].set_transform(transform)
        self._vis.set_animation(animation, play=play, repetitions=1)
        self.animation_frames = counts.pop()

    def set_camera(self, target: Sequence[float], eye: Sequence[float]) -> None:
        """Orbit around ``target`` (x, y, z) from the camera position ``eye`` (x, y, z), workspace units.

        meshcat 0.3.2 always orbits the world origin, so the scene root is
        shifted by ``-target`` instead; node transforms are unaffected.
        """
        t = finite_array(target, "camera target", (3,))
        d = finite_array(eye, "camera eye", (3,)) - t
        if not np.any(d):
            raise GeometryInputError("camera: eye and target coincide")
        self._vis.set_transform(_translation(*(-t)))
        # meshcat's camera lives in a y-up frame: world (x, y, z) -> (x, z, -y).
        self._vis["/Cameras/default/rotated/<object>"].set_property("position", [float(d[0]), float(d[2]), float(-d[1])])

    def static_html(self) -> str:
        """The self-contained page (viewer JavaScript and scene inlined, animation included)."""
        return static_html(self.recorder.commands(), self.title)

    def save_html(self, path: str | Path) -> Path:
        """Write ``static_html()`` to ``path``; it opens offline. Returns the path written."""
        out = Path(path)
        if not out.parent.is_dir():
            raise FileNotFoundError(f"{out}: directory {out.parent} does not exist")
        out.write_text(self.static_html(), encoding="utf-8")
        return out


def _safe_name(name: str) -> str:
    """``name`` with every character a node path does not allow replaced by '_'."""
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name) or "_"


ROBOT_COLORS = (0x1F77B4, 0xFF7F0E, 0x2CA02C, 0x9467BD, 0x8C564B, 0xE377C2, 0xBCBD22, 0x17BECF)
"""Robot k is drawn in ``ROBOT_COLORS[k % 8]`` (matplotlib's tab10 without red and grey)."""

OBSTACLE_COLOR = 0x6E6E6E
OUTLINE_COLOR = 0x222222
FLOOR_COLOR = 0xF0F0F0
COLLIDING_COLOR = 0xD62728
"""Colour of planner-graph edges in collision (red, used by no robot)."""

GHOST_OPACITY = 0.3
MAX_FRAMES = 3600
"""Longest animation ``animate_disk_path`` makes (frames); slower paths are sped up."""


def robot_color(index: int) -> int:
    """The 0xRRGGBB colour of robot ``index``."""
    return ROBOT_COLORS[index % len(ROBOT_COLORS)]


def _lighten(color: int, amount: float = 0.45) -> int:
    rgb = np.array([(color >> 16) & 255, (color >> 8) & 255, color & 255], dtype=float)
    r, g, b = np.round(rgb + amount * (255.0 - rgb)).astype(int)
    return int(r) << 16 | int(g) << 8 | int(b)


def _rgb01(color: int) -> Array:
    return np.array([(color >> 16) & 255, (color >> 8) & 255, color & 255], dtype=float) / 255.0


def _circle(center: Array, radius: float, z: float, count: int = 64) -> Array:
    angles = np.linspace(0.0, 2.0 * math.pi, count + 1)
    return np.column_stack([center[0] + radius * np.cos(angles), center[1] + radius * np.sin(angles), np.full(count + 1, z)])


def frame_camera(viewer: Viewer, xmin: float, ymin: float, xmax: float, ymax: float) -> None:
    """Aim the camera at the box [xmin, xmax] x [ymin, ymax] from the front and above."""
    cx, cy, size = 0.5 * (xmin + xmax), 0.5 * (ymin + ymax), max(xmax - xmin, ymax - ymin)
    viewer.set_camera((cx, cy, 0.0), (cx, cy - 0.4 * size, 0.85 * size))


def add_workspace(viewer: Viewer, scenario: Scenario) -> None:
    """Draw a scenario's floor, outline (``workspace/outline``) and obstacles (``workspace/obstacles/<name>``).

    Aims the camera at the workspace. Works for every robot kind.
    """
    if not isinstance(scenario, Scenario):
        raise GeometryInputError(f"scenario: expected a Scenario, got {type(scenario).__name__}")
    ws = scenario.workspace
    viewer.add_shape("workspace/floor", ws, color=FLOOR_COLOR, z=-SHAPE_HEIGHT, height=0.25 * SHAPE_HEIGHT)
    corners = ws.vertices()
    viewer.add_polyline("workspace/outline", np.vstack([corners, corners[:1]]), color=OUTLINE_COLOR)
    used: set[str] = set()
    for k, (name, shape) in enumerate(zip(scenario.obstacle_names, scenario.obstacles)):
        node = _safe_name(name)
        node = node if node not in used else f"{node}_{k}"
        used.add(node)
        viewer.add_shape(f"workspace/obstacles/{node}", shape, color=OBSTACLE_COLOR)
    frame_camera(viewer, ws.xmin, ws.ymin, ws.xmax, ws.ymax)


def _disk_fleet(scenario: Scenario) -> DiskFleet:
    if not isinstance(scenario.robot, DiskFleet):
        raise GeometryInputError(
            f"scenario {scenario.name!r}: this view draws disk fleets, got a {type(scenario.robot).__name__} robot"
        )
    return scenario.robot


def add_scenario(viewer: Viewer, scenario: Scenario) -> None:
    """Draw a disk-fleet scenario: ``add_workspace``, then robots and their start and goal ghosts.

    Nodes: ``workspace/robots/robot<k>`` (solid, at the start, the node
    ``animate_disk_path`` moves), ``workspace/start/robot<k>`` (translucent
    ghost) and ``workspace/goal/robot<k>`` plus ``workspace/goal/robot<k>_ring``
    (translucent ghost with an outline), robot k in ``robot_color(k)``.
    """
    add_workspace(viewer, scenario)
    fleet = _disk_fleet(scenario)
    ghost = dict(opacity=GHOST_OPACITY, z=-0.3 * SHAPE_HEIGHT, height=0.3 * SHAPE_HEIGHT)
    for k, (now, goal) in enumerate(zip(fleet.shapes(scenario.start), fleet.shapes(scenario.goal))):
        color = robot_color(k)
        viewer.add_shape(f"workspace/robots/robot{k}", now, color=color)
        viewer.add_shape(f"workspace/start/robot{k}", now, color=color, **ghost)
        viewer.add_shape(f"workspace/goal/robot{k}", goal, color=color, **ghost)
        ring = _circle(goal.center, goal.radius, 0.6 * SHAPE_HEIGHT)
        viewer.add_polyline(f"workspace/goal/robot{k}_ring", ring, color=color)


def _path_array(scenario: Scenario, path: object) -> Array:
    d = _disk_fleet(scenario).dimension
    if np.ndim(path) == 2 and np.shape(path)[0] == 0:
        raise GeometryInputError("path: empty (0 waypoints); was the plan solved?")
    return finite_array(path, "path", (None, d))


def resample_path(path: Array, robot_count: int, frames_per_unit: float) -> Array:
    """Waypoints (k, 2N) resampled uniformly in the largest per-robot distance travelled.

    Returns (T, 2N) with T = ceil(length * frames_per_unit) + 1, at least 2
    and at most ``MAX_FRAMES``; a path that does not move gives 2 equal frames.
    """
    steps = np.linalg.norm(np.diff(path, axis=0).reshape(-1, robot_count, 2), axis=2).max(axis=1, initial=0.0)
    along = np.concatenate([[0.0], np.cumsum(steps)]) if len(path) > 1 else np.zeros(1)
    total = float(along[-1])
    count = int(min(MAX_FRAMES, max(2, math.ceil(total * frames_per_unit) + 1)))
    if total == 0.0:
        return np.repeat(path[:1], count, axis=0)
    times = np.linspace(0.0, total, count)
    return np.column_stack([np.interp(times, along, path[:, j]) for j in range(path.shape[1])])


def animate_disk_path(viewer: Viewer, scenario: Scenario, path: object, fps: float = 30.0, speed: float = 0.25) -> int:
    """Animate all robots of ``add_scenario``'s scene along ``path`` together and draw each robot's trace.

    Parameters
    ----------
    viewer
        A viewer that ``add_scenario`` drew ``scenario`` into.
    scenario
        The planned scenario.
    path : array_like (k, 2N)
        Waypoints, k >= 1, robot k's centre in columns 2k, 2k + 1 (workspace units).
    fps
        Frames per second.
    speed
        Speed of the robot that moves furthest between waypoints (workspace units per second).

    Returns
    -------
    int
        Number of animation frames.
    """
    q = _path_array(scenario, path)
    count = scenario.robot.count
    frames = resample_path(q, count, fps / positive_float(speed, "speed"))
    tracks = {}
    for k in range(count):
        if len(q) > 1:
            viewer.add_polyline(f"workspace/traces/robot{k}", q[:, 2 * k : 2 * k + 2], color=robot_color(k))
        poses = np.column_stack([frames[:, 2 * k], frames[:, 2 * k + 1], np.zeros(len(frames))])
        tracks[f"workspace/robots/robot{k}"] = planar_transforms(poses)
    viewer.animate(tracks, fps=fps)
    return len(frames)


def _graph_arrays(scenario: Scenario, graph: PlannerGraph) -> tuple[Array, NDArray[np.int64]]:
    if not isinstance(graph, PlannerGraph):
        raise GeometryInputError(f"graph: expected a PlannerGraph, got {type(graph).__name__}")
    vertices = finite_array(graph.vertices, "graph.vertices", (None, _disk_fleet(scenario).dimension))
    edges = np.asarray(graph.edges)
    if edges.size == 0:
        return vertices, np.zeros((0, 2), dtype=np.int64)
    if edges.ndim != 2 or edges.shape[1] != 2 or not np.issubdtype(edges.dtype, np.integer):
        raise GeometryInputError(f"graph.edges: expected (E, 2) integer vertex indices, got {edges.dtype} {edges.shape}")
    if edges.min() < 0 or edges.max() >= len(vertices):
        raise GeometryInputError(f"graph.edges: vertex indices must lie in [0, {len(vertices)}), got [{edges.min()}, {edges.max()}]")
    return vertices, edges.astype(np.int64)


def add_planner_graph(
    viewer: Viewer,
    scenario: Scenario,
    graph: PlannerGraph,
    group: str = "workspace/graph",
) -> None:
    """Draw a roadmap or tree projected into the workspace, one layer per robot.

    For robot k, each edge becomes the segment its centre sweeps, under
    ``<group>/robot<k>/free`` (robot colour, lightened) and
    ``<group>/robot<k>/colliding`` (``COLLIDING_COLOR``); the vertices become
    points under ``<group>/robot<k>/vertices``. An edge stored in both
    directions is drawn once.

    Colliding edges are those in ``graph.colliding`` (computed by planning,
    see ``planning.checked_planner_graph``); the viewer only draws them.
    """
    vertices, edges = _graph_arrays(scenario, graph)
    mask = np.asarray(graph.colliding)
    if mask.dtype != bool or mask.shape != (len(edges),):
        raise GeometryInputError(f"graph.colliding: expected a bool mask of shape ({len(edges)},), got {mask.dtype} {mask.shape}")
    if len(vertices) == 0:
        logger.info("planner graph is empty; nothing drawn")
        return
    _, first = np.unique(np.sort(edges, axis=1), axis=0, return_index=True)
    drawn, drawn_mask = edges[np.sort(first)], mask[np.sort(first)]
    z = 0.55 * SHAPE_HEIGHT
    for k in range(scenario.robot.count):
        xy = vertices[:, 2 * k : 2 * k + 2]
        points = np.column_stack([xy, np.full(len(xy), z)])
        color = robot_color(k)
        viewer.add_point_cloud(f"{group}/robot{k}/vertices", points, np.tile(_rgb01(color), (len(points), 1)), point_size=0.008)
        for name, keep, edge_color in (("free", ~drawn_mask, _lighten(color)), ("colliding", drawn_mask, COLLIDING_COLOR)):
            if np.any(keep):
                viewer.add_segments(f"{group}/robot{k}/{name}", points[drawn[keep, 0]], points[drawn[keep, 1]], color=edge_color)


def add_grid_cloud(
    viewer: Viewer,
    path: str,
    grid: object,
    low: Sequence[float],
    high: Sequence[float],
    colors: Mapping[int, int] | None = None,
    free_label: int = -1,
    point_size: float | None = None,
) -> None:
    """Draw a 3-D grid as a point cloud, one colour per label.

    Parameters
    ----------
    grid : ndarray (n1, n2, n3) of bool or int
        Bool: True cells are drawn (label 1). Int: every cell whose label is
        not ``free_label`` is drawn, e.g. the obstacle index of a C-obstacle grid.
    low, high : (3,)
        Cell (i, j, k) sits at ``low + (high - low) * (i, j, k) / (n1, n2, n3)``.
    colors
        Label -> 0xRRGGBB; labels not given take ``ROBOT_COLORS`` in label order.
    point_size
        Workspace units; default 0.8 of the smallest cell.
    """
    cells = np.asarray(grid)
    if cells.ndim != 3 or cells.size == 0:
        raise GeometryInputError(f"grid: expected a non-empty 3-D array, got shape {cells.shape}")
    if cells.dtype == bool:
        labels = np.where(cells, 1, free_label)
    elif np.issubdtype(cells.dtype, np.integer):
        labels = cells
    else:
        raise GeometryInputError(f"grid: expected bool or integer labels, got {cells.dtype}")
    lo, hi = finite_array(low, "grid low", (3,)), finite_array(high, "grid high", (3,))
    if np.any(hi <= lo):
        raise GeometryInputError(f"grid: expected low < high on every axis, got {lo.tolist()} and {hi.tolist()}")
    index = np.argwhere(labels != free_label)
    if len(index) == 0:
        raise GeometryInputError("grid: no cell to draw (every cell is free)")
    step = (hi - lo) / np.array(cells.shape)
    points = lo + index * step
    present = np.unique(labels[tuple(index.T)])
    palette = dict(colors or {})
    for j, label in enumerate(present):
        palette.setdefault(int(label), ROBOT_COLORS[j % len(ROBOT_COLORS)])
    table = {label: _rgb01(_color(c, f"colors[{label}]")) for label, c in palette.items()}
    rgb = np.array([table[int(label)] for label in present])[np.searchsorted(present, labels[tuple(index.T)])]
    size = 0.8 * float(step.min()) if point_size is None else point_size
    viewer.add_point_cloud(path, points, rgb, point_size=size)


def add_cspace_mesh(
    viewer: Viewer,
    path: str,
    mesh: trimesh.Trimesh,
    joint_names: Sequence[str],
    color: int = 0x33AA33,
    opacity: float = 0.6,
) -> None:
    """Draw a C-space surface (e.g. marching cubes) at ``<path>/surface`` with axes ``<path>/axes``.

    The axes start at the C-space origin and reach the mesh's largest
    coordinate on each axis; they are labelled with ``joint_names``.
    """
    viewer.add_mesh(f"{path}/surface", mesh, color=color, opacity=opacity)
    reach = np.max(np.abs(np.asarray(mesh.bounds)), axis=0)
    viewer.add_axis_labels(f"{path}/axes", joint_names, extent=np.where(reach > 0, reach, 1.0))


def place_beside_workspace(viewer: Viewer, group: str, workspace: Rectangle, extent: Sequence[float]) -> None:
    """Scale ``group`` (content spanning ``extent`` (3,) from its origin) to the workspace height, to its right.

    The camera is re-aimed at both.
    """
    size = finite_array(extent, "extent", (3,))
    if np.any(size <= 0):
        raise GeometryInputError(f"extent: expected three positive lengths, got {size.tolist()}")
    height = workspace.ymax - workspace.ymin
    scale = height / float(size.max())
    x0 = workspace.xmax + 0.25 * height
    viewer.place_group(group, offset=(x0, workspace.ymin, 0.0), scale=scale)
    frame_camera(viewer, workspace.xmin, workspace.ymin, x0 + scale * float(size[0]), workspace.ymax)


def plan_scene(scenario: Scenario, path: object, graph: PlannerGraph | None = None, title: str | None = None) -> Viewer:
    """The scene of one plan: the scenario, the planner graph when given, and the path animated when not empty."""
    viewer = Viewer(title=title or f"motionlab: {scenario.name}")
    add_scenario(viewer, scenario)
    if graph is not None:
        add_planner_graph(viewer, scenario, graph)
    if np.size(path):
        animate_disk_path(viewer, scenario, path)
    return viewer
