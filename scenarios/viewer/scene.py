"""The meshcat viewer engine: planar shapes, lines, point clouds, meshes, labels and animations.

``Viewer`` builds a meshcat scene from plain data (shapes, point arrays,
meshes, per-frame transforms) and never computes planning results: it
imports neither ``motionlab.planning`` nor ``motionlab.robots``. Node paths
are ``/``-separated names such as ``"workspace/robots/robot0"``; in the browser a
node is ``window.viewer.scene_tree.children.meshcat.children.workspace...``.
Everything lives in the plane z = 0 unless given a height; workspace units are
the scene's metres.

The scene is recorded in memory (``motionlab.scenarios.viewer.recorder``), so building it
needs no server: ``save_html`` writes a self-contained page, and
``motionlab.scenarios.viewer.live_server.LiveServer`` serves the same scene on 127.0.0.1.

The helpers below the class place whole groups of plain data: a workspace
with its obstacles (``add_workspace``), a labelled grid as a point cloud
(``add_grid_cloud``), a C-space surface with axes (``add_cspace_mesh``) and a
group beside the workspace (``place_beside_workspace``). Each domain's
``scene.py`` (``motionlab.scenarios.disks.scene`` and the others) turns its
own results into these calls.
"""

from __future__ import annotations

import html
import io
import logging
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

import meshcat
import meshcat.geometry as mg
import numpy as np
from numpy.typing import ArrayLike
import trimesh
from PIL import Image, ImageDraw, ImageFont

from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Rectangle, Shape
from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import finite_array, finite_float, integer, positive_float
from motionlab.geometry.types import Array
from motionlab.scenarios.viewer.palette import (
    BLACK,
    FLOOR_COLOR,
    OBSTACLE_COLOR,
    OUTLINE_COLOR,
    ROBOT_COLORS,
    SHAPE_COLOR,
    SURFACE_COLOR,
    rgb01,
)
from motionlab.scenarios.viewer.recorder import SceneRecorder, static_html

logger = logging.getLogger(__name__)

SHAPE_HEIGHT = 0.02
"""Default thickness of extruded planar shapes (workspace units)."""

_NODE_PATH = re.compile(r"^[A-Za-z0-9_.-]+(/[A-Za-z0-9_.-]+)*$")
_LABEL_PX = 64
"""Font size of the axis-label textures (pixels)."""


def _node_path(path: object) -> str:
    if not isinstance(path, str) or not _NODE_PATH.match(path):
        raise InputError(
            f"node path: expected names of letters, digits, '_', '.', '-' joined by '/', got {path!r}"
        )
    return path


def _color(value: object, field: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= int(value) <= 0xFFFFFF:
        raise InputError(f"{field}: expected a 0xRRGGBB integer, got {value!r}")
    return int(value)


def _opacity(value: object, field: str) -> float:
    number = finite_float(value, field)
    if not 0.0 < number <= 1.0:
        raise InputError(f"{field}: expected an opacity in (0, 1], got {value!r}")
    return number


def _points3(points: ArrayLike, field: str, minimum: int) -> Array:
    """(k, 2) or (k, 3) finite points as (k, 3), z = 0 for planar input."""
    columns = np.shape(points)[-1] if np.ndim(points) == 2 else 3
    checked = finite_array(points, field, (None, 2 if columns == 2 else 3))
    if len(checked) < minimum:
        raise InputError(f"{field}: expected at least {minimum} points, got {len(checked)}")
    if columns == 2:
        checked = np.column_stack([checked, np.zeros(len(checked))])
    return checked


def _translation(x: float, y: float, z: float) -> Array:
    transform = np.eye(4)
    transform[:3, 3] = (x, y, z)
    return transform


def planar_transforms(poses: ArrayLike) -> Array:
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
    raise InputError(f"shape: expected a Disk, Rectangle, OrientedBox or ConvexPolygon, got {type(shape).__name__}")


def _label_texture(text: str, color: int) -> mg.ImageTexture:
    font = ImageFont.load_default(size=_LABEL_PX)
    left, top, right, bottom = font.getbbox(text)
    image = Image.new("RGBA", (int(right - left) + 8, int(bottom - top) + 8), (0, 0, 0, 0))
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
            raise InputError(f"title: expected a string, got {title!r}")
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
        color: int = SHAPE_COLOR,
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

    def add_polyline(self, path: str, points: ArrayLike, color: int = BLACK) -> None:
        """Add a line through (k, 2) or (k, 3) points, k >= 2 (workspace units)."""
        p = _points3(points, "polyline points", 2)
        material = mg.LineBasicMaterial(color=_color(color, "color"))
        self._set(path, mg.Line(mg.PointsGeometry(p.T.astype(np.float32)), material))

    def add_segments(self, path: str, starts: ArrayLike, ends: ArrayLike, color: int = BLACK) -> None:
        """Add line segments ``starts[i] -> ends[i]``, each (m, 2) or (m, 3), m >= 1."""
        a, b = _points3(starts, "segment starts", 1), _points3(ends, "segment ends", 1)
        if a.shape != b.shape:
            raise InputError(f"segments: starts {a.shape} and ends {b.shape} differ in shape")
        interleaved = np.stack([a, b], axis=1).reshape(-1, 3)
        material = mg.LineBasicMaterial(color=_color(color, "color"))
        self._set(path, mg.LineSegments(mg.PointsGeometry(interleaved.T.astype(np.float32)), material))

    def add_point_cloud(self, path: str, points: ArrayLike, colors: ArrayLike, point_size: float = 0.01) -> None:
        """Add points (m, 3) with RGB ``colors`` (m, 3) in [0, 1]; ``point_size`` in workspace units."""
        p = _points3(points, "point cloud points", 1)
        c = finite_array(colors, "point cloud colors", (len(p), 3))
        if c.min() < 0.0 or c.max() > 1.0:
            raise InputError("point cloud colors: expected RGB values in [0, 1]")
        geometry = mg.PointsGeometry(p.T.astype(np.float32), color=c.T.astype(np.float32))
        material = mg.PointsMaterial(size=positive_float(point_size, "point_size"))
        self._set(path, mg.Points(geometry, material))

    def add_mesh(self, path: str, mesh: trimesh.Trimesh, color: int = SURFACE_COLOR, opacity: float = 1.0) -> None:
        """Add a triangle mesh, lit (Lambert), both sides drawn."""
        if not isinstance(mesh, trimesh.Trimesh):
            raise InputError(f"mesh: expected a trimesh.Trimesh, got {type(mesh).__name__}")
        if len(mesh.faces) == 0:
            raise InputError("mesh: has no faces (nothing to draw); was the surface empty?")
        vertices = finite_array(mesh.vertices, "mesh vertices", (None, 3))
        geometry = mg.TriangularMeshGeometry(vertices, np.asarray(mesh.faces))
        material = mg.MeshLambertMaterial(color=_color(color, "color"), opacity=_opacity(opacity, "opacity"))
        self._set(path, mg.Mesh(geometry, material))

    def add_axis_labels(
        self, path: str, names: Sequence[str], extent: ArrayLike, color: int = OUTLINE_COLOR
    ) -> None:
        """Add three axes from the origin of ``path`` with lengths ``extent`` and a label at each tip.

        Labels are camera-facing sprites whose height is 8 % of the longest axis.
        """
        if isinstance(names, str) or len(names) != 3 or not all(isinstance(n, str) and n for n in names):
            raise InputError(f"axis names: expected three non-empty strings, got {names!r}")
        lengths = finite_array(extent, "axis extent", (3,))
        if np.any(lengths <= 0):
            raise InputError(f"axis extent: expected three positive lengths, got {lengths.tolist()}")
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
            raise InputError(f"place_group: no node under {group!r}; nodes start with {self._roots()}")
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
            raise InputError("animate: expected at least one node track")
        rate = positive_float(fps, "fps")
        checked: dict[str, Array] = {}
        for path, transforms in tracks.items():
            if _node_path(path) not in self._nodes:
                raise InputError(f"animate: unknown node path {path!r}; added nodes: {sorted(self._nodes)}")
            checked[path] = finite_array(transforms, f"animate[{path!r}]", (None, 4, 4))
        counts = {len(t) for t in checked.values()}
        if len(counts) != 1 or 0 in counts:
            raise InputError(f"animate: expected the same non-zero frame count for every node, got {sorted(counts)}")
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
            raise InputError("camera: eye and target coincide")
        self._vis.set_transform(_translation(*(-t)))
        # meshcat's camera lives in a y-up frame: world (x, y, z) -> (x, z, -y).
        self._vis["/Cameras/default/rotated/<object>"].set_property("position", [float(d[0]), float(d[2]), float(-d[1])])

    def static_html(self) -> str:
        """The self-contained page (viewer JavaScript and scene inlined, animation included)."""
        return static_html(self.recorder.commands(), self.title)

    def _repr_html_(self) -> str:
        """The page in an ``<iframe srcdoc>``, so a Jupyter notebook shows the live, scrubbable scene inline."""
        return notebook_iframe(self.static_html(), self.title)

    def save_html(self, path: str | Path) -> Path:
        """Write ``static_html()`` to ``path``; it opens offline. Returns the path written.

        Raises
        ------
        FileNotFoundError
            If ``path``'s directory does not exist.
        InputError
            Naming ``path`` if something other than a regular file is there (symlinks followed): a
            directory raised ``IsADirectoryError``, and writing a FIFO blocked until someone read it.
        """
        out = Path(path)
        if not out.parent.is_dir():
            raise FileNotFoundError(f"{out}: directory {out.parent} does not exist")
        if out.exists() and not out.is_file():
            raise InputError(f"{out} is not a regular file (a directory, FIFO, socket or device); expected a regular file there, or nothing", field="path")
        out.write_text(self.static_html(), encoding="utf-8")
        return out


NOTEBOOK_HEIGHT = 520
"""Height of the viewer's iframe in a notebook (CSS pixels)."""


def notebook_iframe(page: str, title: str, height: int = NOTEBOOK_HEIGHT) -> str:
    """An ``<iframe>`` whose ``srcdoc`` is the self-contained ``page`` (HTML-escaped), ``height`` pixels high."""
    return (
        f'<iframe srcdoc="{html.escape(page, quote=True)}" title="{html.escape(title, quote=True)}" '
        f'style="width: 100%; height: {integer(height, "height", 1)}px; border: 1px solid #ccc"></iframe>'
    )


def _safe_name(name: str) -> str:
    """``name`` with every character a node path does not allow replaced by '_'."""
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name) or "_"


def frame_camera(viewer: Viewer, xmin: float, ymin: float, xmax: float, ymax: float) -> None:
    """Aim the camera at the box [xmin, xmax] x [ymin, ymax] from the front and above."""
    cx, cy, size = 0.5 * (xmin + xmax), 0.5 * (ymin + ymax), max(xmax - xmin, ymax - ymin)
    viewer.set_camera((cx, cy, 0.0), (cx, cy - 0.4 * size, 0.85 * size))


def add_workspace(viewer: Viewer, workspace: Rectangle, obstacles: Sequence[Shape], names: Sequence[str]) -> None:
    """Draw a floor, the outline (``workspace/outline``) and the obstacles (``workspace/obstacles/<name>``).

    ``names`` holds one name per obstacle; a name that is not a valid node
    name has its other characters replaced by ``_``, and a repeated one gets
    its index appended. Aims the camera at the workspace.
    """
    if not isinstance(workspace, Rectangle):
        raise InputError(f"workspace: expected a Rectangle, got {type(workspace).__name__}")
    if len(names) != len(obstacles):
        raise InputError(f"obstacle names: expected one per obstacle, got {len(names)} for {len(obstacles)}")
    viewer.add_shape("workspace/floor", workspace, color=FLOOR_COLOR, z=-SHAPE_HEIGHT, height=0.25 * SHAPE_HEIGHT)
    corners = workspace.vertices()
    viewer.add_polyline("workspace/outline", np.vstack([corners, corners[:1]]), color=OUTLINE_COLOR)
    used: set[str] = set()
    for k, (name, shape) in enumerate(zip(names, obstacles)):
        node = _safe_name(name)
        node = node if node not in used else f"{node}_{k}"
        used.add(node)
        viewer.add_shape(f"workspace/obstacles/{node}", shape, color=OBSTACLE_COLOR)
    frame_camera(viewer, workspace.xmin, workspace.ymin, workspace.xmax, workspace.ymax)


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
        raise InputError(f"grid: expected a non-empty 3-D array, got shape {cells.shape}")
    if cells.dtype == bool:
        labels = np.where(cells, 1, free_label)
    elif np.issubdtype(cells.dtype, np.integer):
        labels = cells
    else:
        raise InputError(f"grid: expected bool or integer labels, got {cells.dtype}")
    lo, hi = finite_array(low, "grid low", (3,)), finite_array(high, "grid high", (3,))
    if np.any(hi <= lo):
        raise InputError(f"grid: expected low < high on every axis, got {lo.tolist()} and {hi.tolist()}")
    index = np.argwhere(labels != free_label)
    if len(index) == 0:
        raise InputError("grid: no cell to draw (every cell is free)")
    step = (hi - lo) / np.array(cells.shape)
    points = lo + index * step
    present = np.unique(labels[tuple(index.T)])
    palette = dict(colors or {})
    for j, label in enumerate(present):
        palette.setdefault(int(label), ROBOT_COLORS[j % len(ROBOT_COLORS)])
    table = {label: rgb01(_color(c, f"colors[{label}]")) for label, c in palette.items()}
    rgb = np.array([table[int(label)] for label in present])[np.searchsorted(present, labels[tuple(index.T)])]
    size = 0.8 * float(step.min()) if point_size is None else point_size
    viewer.add_point_cloud(path, points, rgb, point_size=size)


def add_cspace_mesh(
    viewer: Viewer,
    path: str,
    mesh: trimesh.Trimesh,
    joint_names: Sequence[str],
    color: int = SURFACE_COLOR,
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
        raise InputError(f"extent: expected three positive lengths, got {size.tolist()}")
    height = workspace.ymax - workspace.ymin
    scale = height / float(size.max())
    x0 = workspace.xmax + 0.25 * height
    viewer.place_group(group, offset=(x0, workspace.ymin, 0.0), scale=scale)
    frame_camera(viewer, workspace.xmin, workspace.ymin, x0 + scale * float(size[0]), workspace.ymax)
