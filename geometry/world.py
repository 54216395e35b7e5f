"""A collision world of named shapes on fcl's broadphase manager."""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import fcl

from motionlab.geometry.fcl_shapes import collision_request, to_fcl
from motionlab.geometry.shapes import Shape


class CollisionWorld:
    """Named obstacles registered in an fcl ``DynamicAABBTreeCollisionManager``.

    Parameters
    ----------
    obstacles
        Mapping from a unique name to a shape.
    """

    def __init__(self, obstacles: Mapping[str, Shape]) -> None:
        self._shapes = dict(obstacles)
        self._objects = {name: to_fcl(shape) for name, shape in self._shapes.items()}
        self._manager = fcl.DynamicAABBTreeCollisionManager()
        self._manager.registerObjects(list(self._objects.values()))
        self._manager.setup()

    @property
    def shapes(self) -> dict[str, Shape]:
        """The named shapes (a copy)."""
        return dict(self._shapes)

    @property
    def manager(self) -> fcl.DynamicAABBTreeCollisionManager:
        """The fcl broadphase manager holding every obstacle (for repeated queries)."""
        return self._manager

    def colliding_names(self, shape: Shape) -> list[str]:
        """Names of every obstacle that overlaps ``shape``, in insertion order.

        Used for error messages and labels, so it tests each obstacle by fcl's
        narrow phase directly rather than through the manager.
        """
        query = to_fcl(shape)
        return [
            name
            for name, obj in self._objects.items()
            if fcl.collide(query, obj, collision_request(), fcl.CollisionResult())
        ]

    def collides(self, shape: Shape) -> bool:
        """Whether ``shape`` overlaps any obstacle."""
        if not self._objects:
            return False
        data = fcl.CollisionData(request=collision_request())
        self._manager.collide(to_fcl(shape), data, fcl.defaultCollisionCallback)
        return bool(data.result.is_collision)

    def distance(self, shape: Shape) -> float:
        """Clearance from ``shape`` to the nearest obstacle (<= 0 when overlapping; inf if empty)."""
        if not self._objects:
            return float("inf")
        data = fcl.DistanceData(request=fcl.DistanceRequest())
        self._manager.distance(to_fcl(shape), data, fcl.defaultDistanceCallback)
        return float(data.result.min_distance)

    def names(self) -> Iterable[str]:
        """Obstacle names in insertion order."""
        return iter(self._shapes)
