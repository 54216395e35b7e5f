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

import functools
import html
import importlib.util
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
from motionlab.geometry.validation import (
    MIN_SIZE,
    above_floor,
    bounded_array,
    bounded_float,
    finite_float,
    integer,
    is_sequence,
    meaningful_length,
    numeric_array,
    positive_float,
    require_type,
    short_repr,
)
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
from motionlab.scenarios.viewer.recorder import MAX_PAGE_BYTES, SceneRecorder, static_html

logger = logging.getLogger(__name__)

SHAPE_HEIGHT = 0.02
"""Default thickness of extruded planar shapes (workspace units)."""

_NODE_PATH = re.compile(r"[A-Za-z0-9_.-]+(/[A-Za-z0-9_.-]+)*")
_LABEL_PX = 64
"""Font size of the axis-label textures (pixels)."""

MIN_FPS, MAX_FPS = 1e-3, 1e6
"""Frame rates ``animate`` accepts (frames per second): beyond them three.js's float32 key times overflow or vanish."""
RIGID_TOLERANCE = 1e-6
"""Largest deviation of an animation frame's rotation block from a rotation (entries of R^T R - I)."""
ANIMATION_KEY_BYTES = 100
"""Fewest page bytes one frame of one animated node adds (a position and a quaternion key; 128 measured).

``animate`` refuses an animation whose lower bound is already past the page limit before building it,
so a million frames is refused at once rather than after minutes of encoding."""
CAMERA_DEPTH_RANGE = 100.0
"""``set_camera`` draws from 1/100 to 100 times the eye's distance to the target (three.js near and far planes)."""
DEFAULT_VIEW = (0.0, -0.5, 1.0)
"""Until ``set_camera`` is called the eye sits at the content's centre plus this times its largest side (front, above)."""


def _node_path(path: object) -> str:
    if not isinstance(path, str) or not _NODE_PATH.fullmatch(path):  # fullmatch: '$' also matched before a final newline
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
    """(k, 2) or (k, 3) points within +-``MAX_COORDINATE`` as (k, 3), z = 0 for planar input."""
    array = numeric_array(points, field)
    if array.ndim != 2 or array.shape[1] not in (2, 3):
        raise InputError(f"{field}: expected an array of shape (N, 2) or (N, 3), got shape {array.shape}")
    checked = bounded_array(array, field, (None, array.shape[1]))
    if len(checked) < minimum:
        raise InputError(f"{field}: expected at least {minimum} points, got {len(checked)}")
    if checked.shape[1] == 2:
        checked = np.column_stack([checked, np.zeros(len(checked))])
    return checked


def _rigid_transforms(transforms: object, field: str) -> Array:
    """(T, 4, 4) rigid transforms (rotation and translation within +-``MAX_COORDINATE``), else ``InputError``.

    meshcat's animation keeps a position and a quaternion per frame, so a scale
    or shear would be dropped without a word.
    """
    checked = bounded_array(transforms, field, (None, 4, 4))
    rotation = checked[:, :3, :3]
    deviation = np.abs(np.einsum("tji,tjk->tik", rotation, rotation) - np.eye(3)).max(axis=(1, 2), initial=0.0)
    bottom = np.abs(checked[:, 3] - [0.0, 0.0, 0.0, 1.0]).max(axis=1, initial=0.0)
    bad = np.flatnonzero((deviation > RIGID_TOLERANCE) | (bottom > 0.0) | (np.linalg.det(rotation) < 0.0))
    if len(bad):
        raise InputError(
            f"{field}: expected rigid transforms (a rotation, a translation, last row 0 0 0 1), frame {int(bad[0])} is not"
            " (meshcat animates position and orientation only)"
        )
    return checked


def _translation(x: float, y: float, z: float) -> Array:
    transform = np.eye(4)
    transform[:3, 3] = (x, y, z)
    return transform


def planar_transforms(poses: ArrayLike) -> Array:
    """Planar poses (T, 3) ``(x, y, theta)`` (units, radians, each within +-``MAX_COORDINATE``) as homogeneous transforms (T, 4, 4)."""
    p = bounded_array(poses, "poses", (None, 3))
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


def _outline(shape: Shape) -> Array:
    """World (k, 2) points around a planar shape: a disk's four extreme points, a polygon's or box's corners."""
    if isinstance(shape, Disk):
        return np.array([shape.pose.x, shape.pose.y]) + shape.radius * np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
    return np.asarray(shape.vertices(), dtype=float)


def _shape_pose(shape: Disk | Rectangle | OrientedBox | ConvexPolygon) -> Array:
    """The 4x4 transform of a shape's pose, its position and angle within +-``MAX_COORDINATE``."""
    pose = shape.pose
    return planar_transforms(bounded_array([[pose.x, pose.y, pose.theta]], "shape pose", (1, 3)))[0]


def _shape_geometry(shape: Shape, height: float) -> tuple[mg.Geometry, Array, Array]:
    """(geometry, local transform, pose transform) of a planar shape extruded to ``height``.

    Its sizes must be meaningful lengths (``MIN_SIZE`` to ``MAX_COORDINATE``) and its pose within
    +-``MAX_COORDINATE``: beyond that float32 (what the browser draws with) turns them into inf or 0.
    """
    if isinstance(shape, Disk):
        local = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])  # y axis -> z axis
        return mg.Cylinder(height, meaningful_length(shape.radius, "disk radius")), local, _shape_pose(shape)
    if isinstance(shape, (Rectangle, OrientedBox)):
        sizes = [meaningful_length(2.0 * half, "box size") for half in (shape.half_x, shape.half_y)]
        return mg.Box([*sizes, height]), np.eye(4), _shape_pose(shape)
    if isinstance(shape, ConvexPolygon):
        v = bounded_array(shape.local_vertices, "polygon vertices", (None, 2))
        half = 0.5 * height
        prism = np.vstack([np.column_stack([v, np.full(len(v), -half)]), np.column_stack([v, np.full(len(v), half)])])
        hull = trimesh.Trimesh(vertices=prism).convex_hull
        geometry = mg.TriangularMeshGeometry(hull.vertices, hull.faces)
        return geometry, np.eye(4), _shape_pose(shape)
    raise InputError(f"shape: expected a Disk, Rectangle, OrientedBox or ConvexPolygon, got {type(shape).__name__}")


@functools.cache
def _label_font() -> ImageFont.FreeTypeFont:
    """DejaVu Sans at ``_LABEL_PX``, from matplotlib's own data (a core dependency), found without importing matplotlib.

    PIL's built-in font has no Greek letters, arrows or accents: a joint named ``θ1`` was drawn as boxes.
    """
    spec = importlib.util.find_spec("matplotlib")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("matplotlib, a dependency of motionlab, is not installed")
    return ImageFont.truetype(str(Path(spec.submodule_search_locations[0]) / "mpl-data" / "fonts" / "ttf" / "DejaVuSans.ttf"), _LABEL_PX)


def _label_texture(text: str, color: int) -> mg.ImageTexture:
    font = _label_font()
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
    max_page_bytes : int
        Largest page ``static_html`` may make (bytes, viewer JavaScript included); an ``add_*`` or
        ``animate`` call that would pass it raises ``InputError`` naming the limit, before anything is written.

    Notes
    -----
    Each ``add_*`` call creates (or replaces) one node. A planar shape's pose is
    the node's transform, which ``animate`` overrides frame by frame; the
    shape's height offset ``z`` stays with the geometry. Coordinates, sizes
    and translations must lie within +-``MAX_COORDINATE`` (1e6 workspace units):
    the browser draws in float32. Until ``set_camera`` is called, the camera
    is aimed at the bounding box of everything added so far (at the poses
    given, and every animated position; ``place_group`` moves are not followed),
    so a scene far from the origin or of any size is in view.
    """

    def __init__(self, title: str = "motionlab", max_page_bytes: int = MAX_PAGE_BYTES) -> None:
        if not isinstance(title, str):
            raise InputError(f"title: expected a string, got {title!r}")
        self.title = title
        self.recorder = SceneRecorder(title, max_page_bytes)
        self._vis = meshcat.Visualizer(window=self.recorder)
        self._nodes: set[str] = set()
        self._extents: dict[str, Array] = {}  # node -> (2, 3) world bounding box, for the default camera
        self._reaches: dict[str, float] = {}  # node -> farthest distance of its geometry from its origin
        self._content: Array | None = None  # (2, 3) box around every node's box
        self._camera_aimed = False
        self.animation_frames = 0
        self._vis["/Axes"].set_property("visible", False)  # meshcat's triad marks the orbit centre, not our origin

    @property
    def nodes(self) -> frozenset[str]:
        """Paths of the nodes added so far."""
        return frozenset(self._nodes)

    def _set(self, path: str, obj: mg.Object, transform: Array | None = None, points: Array | None = None) -> None:
        """Create (or replace) the node ``path``; ``points`` (k, 3) are where it is in the world, for the default camera."""
        path = _node_path(path)
        node = self._vis[path]
        node.set_object(obj)
        node.set_transform(np.eye(4) if transform is None else transform)
        self._nodes.add(path)
        if points is not None:
            self._track(path, np.zeros(3) if transform is None else transform[:3, 3], points)

    def _track(self, path: str, origin: Array, points: Array) -> None:
        """Remember where node ``path`` (origin (3,), geometry ``points`` (k, 3)) is, and grow the scene's box by it."""
        extent = np.array([points.min(axis=0), points.max(axis=0)])
        self._reaches[path] = float(np.linalg.norm(points - origin, axis=1).max())
        self._extents[path] = extent
        if self._content is not None:
            extent = np.array([np.minimum(self._content[0], extent[0]), np.maximum(self._content[1], extent[1])])
        self._frame_content(extent)

    def _frame_content(self, content: Array) -> None:
        """Keep ``content`` (2, 3) as the scene's box and aim the camera at it until ``set_camera`` is called."""
        unchanged = self._content is not None and np.array_equal(content, self._content)
        self._content = content
        if not self._camera_aimed and not unchanged:
            low, high = content
            size = max(float(np.max(high - low)), MIN_SIZE)
            target = 0.5 * (low + high)
            self._aim(target, target + size * np.array(DEFAULT_VIEW))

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
        thickness = meaningful_length(height, "height")
        geometry, local, pose = _shape_geometry(shape, thickness)
        centre = bounded_float(z, "z")
        local = _translation(0.0, 0.0, centre) @ local
        material = mg.MeshBasicMaterial(color=_color(color, "color"), opacity=_opacity(opacity, "opacity"))
        outline = _outline(shape)
        points = np.vstack([np.column_stack([outline, np.full(len(outline), centre + dz)]) for dz in (-0.5 * thickness, 0.5 * thickness)])
        self._set(path, _Placed("Mesh", geometry, material, local), pose, points)

    def add_polyline(self, path: str, points: ArrayLike, color: int = BLACK) -> None:
        """Add a line through (k, 2) or (k, 3) points, k >= 2 (workspace units)."""
        p = _points3(points, "polyline points", 2)
        material = mg.LineBasicMaterial(color=_color(color, "color"))
        self._set(path, mg.Line(mg.PointsGeometry(p.T.astype(np.float32)), material), points=p)

    def add_segments(self, path: str, starts: ArrayLike, ends: ArrayLike, color: int = BLACK) -> None:
        """Add line segments ``starts[i] -> ends[i]``, each (m, 2) or (m, 3), m >= 1."""
        a, b = _points3(starts, "segment starts", 1), _points3(ends, "segment ends", 1)
        if a.shape != b.shape:
            raise InputError(f"segments: starts {a.shape} and ends {b.shape} differ in shape")
        interleaved = np.stack([a, b], axis=1).reshape(-1, 3)
        material = mg.LineBasicMaterial(color=_color(color, "color"))
        self._set(path, mg.LineSegments(mg.PointsGeometry(interleaved.T.astype(np.float32)), material), points=interleaved)

    def add_point_cloud(self, path: str, points: ArrayLike, colors: ArrayLike, point_size: float = 0.01) -> None:
        """Add points (m, 3) with RGB ``colors`` (m, 3) in [0, 1]; ``point_size`` in workspace units."""
        p = _points3(points, "point cloud points", 1)
        c = bounded_array(colors, "point cloud colors", (len(p), 3))
        if c.min() < 0.0 or c.max() > 1.0:
            raise InputError("point cloud colors: expected RGB values in [0, 1]")
        geometry = mg.PointsGeometry(p.T.astype(np.float32), color=c.T.astype(np.float32))
        material = mg.PointsMaterial(size=meaningful_length(point_size, "point_size"))
        self._set(path, mg.Points(geometry, material), points=p)

    def add_mesh(self, path: str, mesh: trimesh.Trimesh, color: int = SURFACE_COLOR, opacity: float = 1.0) -> None:
        """Add a triangle mesh, lit (Lambert), both sides drawn."""
        if not isinstance(mesh, trimesh.Trimesh):
            raise InputError(f"mesh: expected a trimesh.Trimesh, got {type(mesh).__name__}")
        if len(mesh.faces) == 0:
            raise InputError("mesh: has no faces (nothing to draw); was the surface empty?")
        vertices = bounded_array(mesh.vertices, "mesh vertices", (None, 3))
        geometry = mg.TriangularMeshGeometry(vertices, _mesh_faces(mesh.faces, len(vertices)))
        material = mg.MeshLambertMaterial(color=_color(color, "color"), opacity=_opacity(opacity, "opacity"))
        self._set(path, mg.Mesh(geometry, material), points=vertices)

    def add_axis_labels(
        self, path: str, names: Sequence[str], extent: ArrayLike, color: int = OUTLINE_COLOR
    ) -> None:
        """Add three axes from the origin of ``path`` with lengths ``extent`` and a label at each tip.

        Labels are camera-facing sprites whose height is 8 % of the longest axis.
        """
        if isinstance(names, str) or len(names) != 3 or not all(isinstance(n, str) and n for n in names):
            raise InputError(f"axis names: expected three non-empty strings, got {names!r}")
        lengths = np.array([meaningful_length(length, "axis extent") for length in bounded_array(extent, "axis extent", (3,))])
        tips = np.diag(lengths)
        self.add_segments(f"{path}/lines", np.zeros((3, 3)), tips, color=color)
        size = 0.08 * float(lengths.max())
        for name, node, tip in zip(names, unique_node_names(names), tips):
            texture, (width, height) = _label_texture(name, _color(color, "color"))
            material = _SpriteMaterial(map=texture, transparent=True)
            scale = np.diag([size * width / height, size, 1.0, 1.0])
            at = _translation(*(tip + size * np.sign(tip)))
            self._set(f"{path}/{node}", _Placed("Sprite", mg.Box([1, 1, 1]), material, scale), at)

    def place_group(self, group: str, offset: Sequence[float] = (0.0, 0.0, 0.0), scale: float = 1.0) -> None:
        """Move and uniformly scale everything under ``group`` (a prefix of added node paths)."""
        group = _node_path(group)
        if not any(node == group or node.startswith(group + "/") for node in self._nodes):
            raise InputError(f"place_group: no node under {group!r}; nodes start with {self._roots()}")
        move = bounded_array(offset, "offset", (3,))
        transform = _translation(*move) @ np.diag([meaningful_length(scale, "scale", quantity="a scale")] * 3 + [1.0])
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
        if not isinstance(tracks, Mapping) or not tracks:
            raise InputError(f"animate: expected a mapping of node path -> (T, 4, 4) transforms with at least one node, got {type(tracks).__name__}")
        if not isinstance(play, (bool, np.bool_)):
            raise InputError(f"play: expected True or False, got {play!r}")
        rate = positive_float(fps, "fps")
        if not MIN_FPS <= rate <= MAX_FPS:
            raise InputError(f"fps: expected a frame rate in [{MIN_FPS:g}, {MAX_FPS:g}] frames per second, got {rate:g}")
        checked: dict[str, Array] = {}
        for path, transforms in tracks.items():
            if _node_path(path) not in self._nodes:
                raise InputError(f"animate: unknown node path {path!r}; added nodes: {sorted(self._nodes)}")
            checked[path] = _rigid_transforms(transforms, f"animate[{path!r}]")
        counts = {len(t) for t in checked.values()}
        if len(counts) != 1 or 0 in counts:
            raise InputError(f"animate: expected the same non-zero frame count for every node, got {sorted(counts)}")
        frames = counts.pop()
        self.recorder.require_room(frames * len(checked) * ANIMATION_KEY_BYTES, f"an animation of {frames} frames of {len(checked)} nodes")
        animation = meshcat.animation.Animation(default_framerate=rate)
        for path, transforms in checked.items():
            for frame, transform in enumerate(transforms):
                with animation.at_frame(self._vis, frame) as at:
                    at[path].set_transform(transform)
        self._vis.set_animation(animation, play=bool(play), repetitions=1)
        self.animation_frames = frames
        for path, transforms in checked.items():
            if path in self._reaches:  # an animated node is wherever its frames put it, turned any way
                positions, reach = transforms[:, :3, 3], self._reaches[path]
                self._extents[path] = np.array([positions.min(axis=0) - reach, positions.max(axis=0) + reach])
        boxes = np.array(list(self._extents.values()))
        self._frame_content(np.array([boxes[:, 0].min(axis=0), boxes[:, 1].max(axis=0)]))

    def set_camera(self, target: Sequence[float], eye: Sequence[float]) -> None:
        """Orbit around ``target`` (x, y, z) from the camera position ``eye`` (x, y, z), workspace units.

        meshcat 0.3.2 always orbits the world origin, so the scene root is
        shifted by ``-target`` instead; node transforms are unaffected. The
        camera draws what lies between 1/``CAMERA_DEPTH_RANGE`` and
        ``CAMERA_DEPTH_RANGE`` times the eye's distance (meshcat's fixed 0.01 to
        100 units left a scene 200 units wide, or 0.001 wide, blank).
        """
        self._aim(bounded_array(target, "camera target", (3,)), bounded_array(eye, "camera eye", (3,)))
        self._camera_aimed = True

    def _aim(self, target: Array, eye: Array) -> None:
        """``set_camera``'s commands for a checked ``target`` and ``eye`` (3,)."""
        d = eye - target
        distance = above_floor(float(np.linalg.norm(d)), "camera", quantity="an eye-to-target distance")
        self._vis.set_transform(_translation(*(-target)))
        camera = self._vis["/Cameras/default/rotated/<object>"]
        # meshcat's camera lives in a y-up frame: world (x, y, z) -> (x, z, -y).
        camera.set_property("position", [float(d[0]), float(d[2]), float(-d[1])])
        camera.set_property("near", distance / CAMERA_DEPTH_RANGE)
        camera.set_property("far", distance * CAMERA_DEPTH_RANGE)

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
        if not isinstance(path, (str, Path)):
            raise InputError(f"expected a file path (str or Path), got {type(path).__name__}", field="path")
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
    """An ``<iframe>`` whose ``srcdoc`` is the self-contained ``page`` (HTML-escaped), ``height`` pixels high.

    Raises ``InputError`` naming ``page`` or ``title`` if it is not a string, or ``height`` if it is not an integer >= 1.
    """
    for field, text in (("page", page), ("title", title)):
        require_type(text, str, field, "a string")
    return (
        f'<iframe srcdoc="{html.escape(page, quote=True)}" title="{html.escape(title, quote=True)}" '
        f'style="width: 100%; height: {integer(height, "height", 1)}px; border: 1px solid #ccc"></iframe>'
    )


def _safe_name(name: str) -> str:
    """``name`` with every character a node path does not allow replaced by '_'."""
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name) or "_"


def unique_node_names(names: Sequence[str]) -> list[str]:
    """One distinct node name per entry of ``names``: unsafe characters become '_', a repeat gets ``_<index>``.

    ``("θ", "φ")`` would otherwise both be ``_``, and the second node would replace the first.
    Raises ``InputError`` naming ``names`` if it is not a sequence (a string is not one), or ``names[k]`` for an
    entry that is not a string.
    """
    if not is_sequence(names):
        raise InputError(f"names: expected a sequence of strings, got {short_repr(names)}")
    used: set[str] = set()
    nodes = []
    for k, name in enumerate(names):
        require_type(name, str, f"names[{k}]", "a string")
        node = _safe_name(name)
        while node in used:  # ("a_2", "a", "a"): the third is "a_2_2"
            node = f"{node}_{k}"
        used.add(node)
        nodes.append(node)
    return nodes


def _mesh_faces(faces: object, vertex_count: int) -> Array:
    """(m, 3) vertex indices in [0, ``vertex_count``), else ``InputError`` (the browser drew garbage for one out of range)."""
    array = np.asarray(faces)
    if array.ndim != 2 or array.shape[1] != 3 or not np.issubdtype(array.dtype, np.integer):
        raise InputError(f"mesh faces: expected an (m, 3) array of vertex indices, got {array.dtype} of shape {array.shape}")
    if array.min() < 0 or array.max() >= vertex_count:
        raise InputError(f"mesh faces: expected vertex indices in [0, {vertex_count}), got {int(array.min())} to {int(array.max())}")
    return array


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
    for node, shape in zip(unique_node_names(names), obstacles):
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
    lo, hi = bounded_array(low, "grid low", (3,)), bounded_array(high, "grid high", (3,))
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
    size = bounded_array(extent, "extent", (3,))
    if np.any(size <= 0):
        raise InputError(f"extent: expected three positive lengths, got {size.tolist()}")
    height = workspace.ymax - workspace.ymin
    scale = height / float(size.max())
    x0 = workspace.xmax + 0.25 * height
    viewer.place_group(group, offset=(x0, workspace.ymin, 0.0), scale=scale)
    frame_camera(viewer, workspace.xmin, workspace.ymin, x0 + scale * float(size[0]), workspace.ymax)
