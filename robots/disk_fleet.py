"""A fleet of N disk robots that translate in the plane.

A configuration is an (N, 2) array of disk centres, flattened to a (2N,)
vector ``[x0, y0, x1, y1, ...]`` at the planning boundary.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import Disk, Pose2, Rectangle
from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import short_repr, finite_array, numbers_found, numeric_array


MAX_DISKS = 100
"""Most disks in a fleet. Every check costs O(N^2) disk pairs and free sampling worse, so a budget of
seconds cannot hold beyond about this; course problems use 4 to a few dozen."""


@dataclass(frozen=True, eq=False)
class DiskFleet:
    """N disk robots with their own ``radii`` (N,), in workspace units."""

    radii: NDArray[np.float64]

    def __post_init__(self) -> None:
        radii = finite_array(self.radii, "robot.radii", (None,))
        if len(radii) == 0:
            raise InputError("robot.radii: expected at least one disk")
        if len(radii) > MAX_DISKS:
            raise InputError(f"robot.radii: expected at most {MAX_DISKS} disks, got {len(radii):,}")
        bad = np.flatnonzero(radii <= 0.0)
        if len(bad):
            raise InputError(f"robot.radii[{bad[0]}]: expected a positive radius, got {radii[bad[0]]}")
        radii.setflags(write=False)
        object.__setattr__(self, "radii", radii)

    @property
    def count(self) -> int:
        """Number of disks N."""
        return len(self.radii)

    @property
    def dimension(self) -> int:
        """C-space dimension 2N."""
        return 2 * self.count

    def centers(self, q: NDArray[np.float64] | Sequence[Sequence[float]], field: str = "configuration") -> NDArray[np.float64]:
        """Validate a configuration given as (N, 2) or (2N,) and return it as (N, 2)."""
        try:
            array = numeric_array(q, field)
        except InputError:
            raise InputError(
                f"{field}: expected {self.count} points of 2 coordinates ({self.dimension} numbers), got {short_repr(q)}"
            ) from None
        if array.size != self.dimension:
            raise InputError(
                f"{field}: expected {self.count} points of 2 coordinates ({self.dimension} numbers), "
                f"got {numbers_found(q)}"
            )
        return finite_array(array.reshape(self.count, 2), field, (self.count, 2))

    def center_bounds(self, workspace: Rectangle) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Flat (2N,) low and high bounds of the disk centres that keep every disk inside ``workspace``.

        Raises
        ------
        InputError
            Naming the first disk without room to move along both axes: its
            diameter must be less than the workspace's width and height (a disk
            that exactly fits could only slide along one line, which is no plane
            for its C-space factor).
        """
        r = self.radii[:, None]
        low = (np.array([workspace.xmin, workspace.ymin]) + r).reshape(-1)
        high = (np.array([workspace.xmax, workspace.ymax]) - r).reshape(-1)
        too_big = np.flatnonzero(np.any((low >= high).reshape(-1, 2), axis=1))
        if len(too_big):
            k = int(too_big[0])
            raise InputError(
                f"robot.radii[{k}]: a disk of radius {self.radii[k]:g} has no room to move in the "
                f"{workspace.xmax - workspace.xmin:g} x {workspace.ymax - workspace.ymin:g} workspace; "
                "expected a diameter less than its width and its height"
            )
        return low, high

    def validate_configuration(self, q: object, field: str = "configuration") -> NDArray[np.float64]:
        """Validate a configuration and return it flat, (2N,)."""
        return self.centers(q, field).reshape(-1)  # type: ignore[arg-type]

    def shapes(self, q: NDArray[np.float64]) -> list[Disk]:
        """The disks placed at configuration ``q``."""
        centers = self.centers(q)
        return [Disk(float(r), Pose2(float(c[0]), float(c[1]))) for r, c in zip(self.radii, centers)]
