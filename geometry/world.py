"""A collision world of named shapes on fcl's broadphase manager."""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import fcl

from motionlab.geometry.errors import InputError
from motionlab.geometry.fcl_shapes import collision_request, to_fcl
from motionlab.geometry.shapes import Shape, require_shape
from motionlab.geometry.validation import described


class CollisionWorld:
    """Named obstacles registered in an fcl ``DynamicAABBTreeCollisionManager``.

    Parameters
    ----------
    obstacles
        Mapping from a unique name (a string) to a shape.

    Raises
    ------
    InputError
        Naming ``obstacles`` if it is not a mapping or a name is not a string, or
        ``obstacles[name]`` for a value that is not a ``Shape``. Every query below
        takes a ``Shape`` too, and raises naming ``shape`` for anything else.
    """

    def __init__(self, obstacles: Mapping[str, Shape]) -> None:
        if not isinstance(obstacles, Mapping):
            raise InputError(f"obstacles: expected a mapping of names to shapes, got {described(obstacles)}")
        for name, shape in obstacles.items():
            if not isinstance(name, str):
                raise InputError(f"obstacles: expected names that are strings, got {described(name)}")
            require_shape(shape, f"obstacles[{name!r}]")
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
        query = _query(shape)
        return [
            name
            for name, obj in self._objects.items()
            if fcl.collide(query, obj, collision_request(), fcl.CollisionResult())
        ]

    def collides(self, shape: Shape) -> bool:
        """Whether ``shape`` overlaps any obstacle."""
        query = _query(shape)
        if not self._objects:
            return False
        data = fcl.CollisionData(request=collision_request())
        self._manager.collide(query, data, fcl.defaultCollisionCallback)
        return bool(data.result.is_collision)

    def distance(self, shape: Shape) -> float:
        """Clearance from ``shape`` to the nearest obstacle (<= 0 when overlapping; inf if empty)."""
        query = _query(shape)
        if not self._objects:
            return float("inf")
        data = fcl.DistanceData(request=fcl.DistanceRequest())
        self._manager.distance(query, data, fcl.defaultDistanceCallback)
        return float(data.result.min_distance)

    def names(self) -> Iterable[str]:
        """Obstacle names in insertion order."""
        return iter(self._shapes)


def _query(shape: Shape) -> fcl.CollisionObject:
    """The fcl object of a query ``shape``; ``InputError`` naming ``shape`` if it is not a ``Shape``."""
    return to_fcl(require_shape(shape, "shape"))
