"""Planar geometry: shapes, python-fcl objects, batch collision kernels, broadphase.

This layer never imports OMPL or meshcat. The names below are imported on
first use (PEP 562): ``motionlab.geometry.errors`` and the other light modules
load without python-fcl, scipy or numba.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from motionlab.geometry.lazy import lazy_exports

_EXPORTS = {
    "CollisionWorld": "motionlab.geometry.world",
    **{name: "motionlab.geometry.shapes" for name in ("ConvexPolygon", "Disk", "OrientedBox", "Pose2", "Rectangle", "Shape")},
}

__all__ = sorted(_EXPORTS)

if TYPE_CHECKING:
    from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Pose2, Rectangle, Shape
    from motionlab.geometry.world import CollisionWorld

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
