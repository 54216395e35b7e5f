"""A 3-link planar gripper: two box links and a palm with two fingers, three revolute joints.

Joint 1 sits at the base ``(base_x, base_y)``. Link 1 is a box from joint 1 to
joint 2 (``length_12`` long), link 2 a box from joint 2 to joint 3
(``length_23`` long). Link 3 is the gripper: a palm box centred on joint 3,
across the link-3 axis, and two fingers that stick out forward from the palm's
ends. Every box has smaller half-width ``HALF_WIDTH`` = 0.1.

Angles are relative: ``q[0]`` from the world x axis, ``q[1]`` from link 1,
``q[2]`` from link 2, all in radians. Boxes are rows
``(cx, cy, half_x, half_y, angle)`` as in ``motionlab.geometry.obb``, in the order
``BOX_NAMES``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from motionlab.geometry.obb import place_boxes, shapes_from_boxes
from motionlab.geometry.shapes import OrientedBox
from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array, finite_float, meaningful_length

HALF_WIDTH = 0.1
"""Smaller half-width of every robot box (workspace units)."""

PALM_HALF_LENGTH = 0.5
"""Palm half-extent across the link-3 axis (its half-extent along the axis is ``HALF_WIDTH``)."""

PALM_WIDTH = 2.0 * PALM_HALF_LENGTH
"""The gripper's own scale (workspace units): link lengths and environment box extents are at least
``MIN_RELATIVE_SIZE`` of it (``motionlab.geometry.validation.meaningful_length``)."""

FINGER_HALF_LENGTH = 0.3
"""Finger half-extent along the link-3 axis (its half-extent across is ``HALF_WIDTH``)."""

BOX_NAMES = ("link1", "link2", "palm", "finger_left", "finger_right")
"""Robot boxes in the order FK returns them."""

GRIPPER_BOXES = slice(2, 5)
"""The boxes of link 3 (palm and fingers) in the FK output."""

_FINGER_X = HALF_WIDTH + FINGER_HALF_LENGTH
_FINGER_Y = PALM_HALF_LENGTH - HALF_WIDTH
GRIPPER_LOCAL = np.array(
    [
        [0.0, 0.0, HALF_WIDTH, PALM_HALF_LENGTH, 0.0],
        [_FINGER_X, _FINGER_Y, FINGER_HALF_LENGTH, HALF_WIDTH, 0.0],
        [_FINGER_X, -_FINGER_Y, FINGER_HALF_LENGTH, HALF_WIDTH, 0.0],
    ]
)
"""Palm, left finger, right finger in the link-3 frame (origin at joint 3, x along the link)."""

GRIPPER_LOCAL.setflags(write=False)


def _link_local(length: float) -> Array:
    return np.array([[0.5 * length, 0.0, 0.5 * length, HALF_WIDTH, 0.0]])


@dataclass(frozen=True)
class Gripper:
    """The gripper's base position and link lengths, in workspace units."""

    base_x: float
    base_y: float
    length_12: float
    length_23: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "base_x", finite_float(self.base_x, "gripper.base_x"))
        object.__setattr__(self, "base_y", finite_float(self.base_y, "gripper.base_y"))
        for name in ("length_12", "length_23"):
            object.__setattr__(self, name, meaningful_length(getattr(self, name), f"gripper.{name}", PALM_WIDTH, "the palm's width"))

    @property
    def base(self) -> Array:
        """Joint-1 position, (2,)."""
        return np.array([self.base_x, self.base_y])

    @property
    def link1_local(self) -> Array:
        """Link 1 in the joint-1 frame, (1, 5)."""
        return _link_local(self.length_12)

    @property
    def link2_local(self) -> Array:
        """Link 2 in the joint-2 frame, (1, 5)."""
        return _link_local(self.length_23)

    @property
    def gripper_radius(self) -> float:
        """Largest distance from joint 3 to any point of the palm or fingers."""
        corners = np.abs(GRIPPER_LOCAL[:, :2]) + GRIPPER_LOCAL[:, 2:4]
        return float(np.max(np.hypot(corners[:, 0], corners[:, 1])))

    @property
    def reach(self) -> float:
        """Largest distance from the base to any robot point (bounding radius)."""
        return self.length_12 + self.length_23 + self.gripper_radius

    def joint2(self, q1: ArrayLike) -> Array:
        """Joint-2 positions for link-1 angles ``q1`` (...), radians -> (..., 2)."""
        q1 = np.asarray(q1, dtype=float)
        return self.base + self.length_12 * np.stack([np.cos(q1), np.sin(q1)], axis=-1)

    def joint3(self, q1: ArrayLike, q2: ArrayLike) -> Array:
        """Joint-3 positions for angles ``q1``, ``q2`` (broadcasting) -> (..., 2)."""
        heading = np.asarray(q1, dtype=float) + np.asarray(q2, dtype=float)
        return self.joint2(q1) + self.length_23 * np.stack([np.cos(heading), np.sin(heading)], axis=-1)

    def link1_boxes(self, q1: Array) -> Array:
        """Link-1 boxes for angles ``q1`` (...) -> (..., 5)."""
        q1 = np.asarray(q1, dtype=float)
        return place_boxes(self.link1_local, np.broadcast_to(self.base, (*q1.shape, 2)), q1)[..., 0, :]

    def link2_boxes(self, q1: Array, q2: Array) -> Array:
        """Link-2 boxes for angles ``q1``, ``q2`` (broadcasting) -> (..., 5)."""
        heading = np.asarray(q1, dtype=float) + np.asarray(q2, dtype=float)
        return place_boxes(self.link2_local, self.joint2(q1), heading)[..., 0, :]

    def fk_batch(self, q: Array | Sequence[Sequence[float]], field: str = "configurations") -> Array:
        """Every box pose for many configurations.

        Parameters
        ----------
        q : array_like (M, 3)
            Joint angles in radians.

        Returns
        -------
        ndarray (M, 5, 5)
            Per configuration, the boxes ``BOX_NAMES`` as rows ``(cx, cy, half_x, half_y, angle)``.
        """
        q = finite_array(q, field, (None, 3))
        out = np.empty((len(q), len(BOX_NAMES), 5))
        out[:, 0] = self.link1_boxes(q[:, 0])
        out[:, 1] = self.link2_boxes(q[:, 0], q[:, 1])
        heading3 = q[:, 0] + q[:, 1] + q[:, 2]
        out[:, GRIPPER_BOXES] = place_boxes(GRIPPER_LOCAL, self.joint3(q[:, 0], q[:, 1]), heading3)
        return out

    def fk(self, q: Array | Sequence[float]) -> Array:
        """Every box pose for one configuration ``q`` (3,) in radians -> (5, 5)."""
        array = finite_array(q, "configuration", (3,))
        return self.fk_batch(array[None, :])[0]

    def shapes(self, q: Array | Sequence[float]) -> list[OrientedBox]:
        """The robot boxes at ``q`` as ``OrientedBox`` shapes, in ``BOX_NAMES`` order."""
        return shapes_from_boxes(self.fk(q))

    def gripper_in_link1_frame(self, q2: Array, q3: Array) -> Array:
        """Palm and finger boxes in the link-1 frame; they depend on ``q2`` and ``q3`` only.

        Returns
        -------
        ndarray (..., 3, 5)
            Boxes in the frame with origin at joint 1 and x along link 1.
        """
        q2 = np.asarray(q2, dtype=float)
        heading2 = np.stack([np.cos(q2), np.sin(q2)], axis=-1)
        joint3 = np.array([self.length_12, 0.0]) + self.length_23 * heading2
        return place_boxes(GRIPPER_LOCAL, joint3, q2 + np.asarray(q3, dtype=float))

