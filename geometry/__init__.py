"""Planar geometry: shapes, python-fcl objects, batch collision kernels, broadphase.

This layer never imports OMPL or meshcat.
"""

from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Pose2, Rectangle, Shape
from motionlab.geometry.world import CollisionWorld

__all__ = ["ConvexPolygon", "CollisionWorld", "Disk", "OrientedBox", "Pose2", "Rectangle", "Shape"]
