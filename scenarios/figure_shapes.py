"""Matplotlib patches for the obstacles of a planar scenario, shared by the figure modules."""

from __future__ import annotations

from collections.abc import Sequence

from matplotlib.axes import Axes
from matplotlib.patches import Circle, Polygon

from motionlab.geometry.shapes import Disk, Shape, polygon_vertices

OBSTACLE_GREY = "0.55"
"""Fill colour of obstacles (a matplotlib grey level)."""


def draw_obstacles(ax: Axes, shapes: Sequence[Shape], names: Sequence[str] | None = None) -> None:
    """Fill each shape grey: a disk as a circle, any other shape as its polygon; label it at its centre when ``names`` are given."""
    for k, shape in enumerate(shapes):
        if isinstance(shape, Disk):
            ax.add_patch(Circle(tuple(shape.center), shape.radius, color=OBSTACLE_GREY))
            centre = shape.center
        else:
            vertices = polygon_vertices(shape)
            ax.add_patch(Polygon(vertices, closed=True, color=OBSTACLE_GREY))
            centre = vertices.mean(axis=0)
        if names is not None:
            ax.annotate(names[k], (float(centre[0]), float(centre[1])), ha="center", va="center", fontsize=7)
