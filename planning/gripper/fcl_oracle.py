"""The gripper checked one configuration at a time with python-fcl.

This is the general (slow) path: the robot boxes and obstacles as fcl objects,
every robot box against every obstacle plus link 1 against palm and fingers.
It is the oracle the vectorized grid is tested against, and the baseline the
benchmark compares with.
"""

from __future__ import annotations

from collections.abc import Sequence

import fcl
import numpy as np

from motionlab.geometry.fcl_shapes import collision_request, to_fcl
from motionlab.geometry.obb import shapes_from_boxes
from motionlab.geometry.types import Array
from motionlab.geometry.validation import require_type
from motionlab.planning.gripper.grid import FREE, SELF, GripperEnv
from motionlab.robots.gripper import GRIPPER_BOXES

_SELF_PAIRS = tuple((0, b) for b in range(GRIPPER_BOXES.start, GRIPPER_BOXES.stop))
"""Link 1 against palm, left finger and right finger (indices into ``BOX_NAMES``)."""


class FclGripperChecker:
    """Per-configuration python-fcl collision checks of a gripper environment.

    Parameters
    ----------
    env : GripperEnv
        Robot and obstacles.
    self_collision : bool
        Whether link 1 against the palm and fingers is checked.
    """

    def __init__(self, env: GripperEnv, self_collision: bool = True) -> None:
        require_type(env, GripperEnv, "env", "a GripperEnv")
        self.env = env
        self.self_collision = self_collision
        self.obstacles = [to_fcl(box) for box in shapes_from_boxes(env.obstacles)]
        self.robot_boxes = [to_fcl(box) for box in env.robot.shapes(np.zeros(3))]
        self._request = collision_request()

    def _collide(self, a: fcl.CollisionObject, b: fcl.CollisionObject) -> bool:
        return bool(fcl.collide(a, b, self._request, fcl.CollisionResult()))

    def _place(self, q: Array | Sequence[float]) -> None:
        for obj, box in zip(self.robot_boxes, self.env.robot.fk(q)):
            half = 0.5 * box[4]
            obj.setTransform(fcl.Transform(np.array([np.cos(half), 0.0, 0.0, np.sin(half)]), [box[0], box[1], 0.0]))

    def _obstacle_hit(self, k: int) -> bool:
        return any(self._collide(robot_box, self.obstacles[k]) for robot_box in self.robot_boxes)

    def _self_hit(self) -> bool:
        return any(self._collide(self.robot_boxes[a], self.robot_boxes[b]) for a, b in _SELF_PAIRS)

    def obstacle_hits(self, q: Array | Sequence[float]) -> list[int]:
        """Indices of every obstacle some robot box overlaps at ``q`` (radians)."""
        self._place(q)
        return [k for k in range(len(self.obstacles)) if self._obstacle_hit(k)]

    def self_hit(self, q: Array | Sequence[float]) -> bool:
        """Whether link 1 overlaps the palm or a finger at ``q`` (radians)."""
        self._place(q)
        return self._self_hit()

    def label(self, q: Array | Sequence[float]) -> int:
        """``FREE``, ``SELF`` or the lowest obstacle index hit at ``q``, as in ``cspace_grid``."""
        hits = self.obstacle_hits(q)
        if hits:
            return hits[0]
        return SELF if self.self_collision and self._self_hit() else FREE

    def is_free(self, q: Array | Sequence[float]) -> bool:
        """Whether ``q`` (radians) is collision-free; stops at the first collision found."""
        self._place(q)
        if any(self._obstacle_hit(k) for k in range(len(self.obstacles))):
            return False
        return not (self.self_collision and self._self_hit())
