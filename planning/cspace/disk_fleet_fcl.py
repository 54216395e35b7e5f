"""A per-state python-fcl validity check for a disk fleet: the plain baseline and an oracle.

This is what a first implementation usually looks like: one Python call per
state, one fcl query per disk against the obstacle manager and one per pair
of disks. ``plan`` uses it with OMPL's discrete motion validator when
``PlanOptions(state_checker="fcl")`` is asked for, so benchmarks can compare
it with the compiled exact checks on the same problems.
"""

from __future__ import annotations

import fcl
import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.fcl_shapes import collision_request, to_fcl
from motionlab.geometry.shapes import Disk, Pose2
from motionlab.geometry.world import CollisionWorld
from motionlab.planning.cspace.disk_fleet import DiskFleetCSpace
from motionlab.planning.problem import Scenario


class FclDiskFleetCSpace(DiskFleetCSpace):
    """A disk-fleet C-space whose per-state ``is_valid`` queries python-fcl."""

    def __init__(self, scenario: Scenario) -> None:
        super().__init__(scenario)
        self._world = CollisionWorld(dict(zip(scenario.obstacle_names, scenario.obstacles)))
        self._disks = [to_fcl(Disk(float(r), Pose2())) for r in self.fleet.radii]

    def is_valid(self, q: NDArray[np.float64]) -> bool:
        """Walls by comparison, obstacles and disk pairs by fcl collision queries."""
        centers = np.asarray(q, dtype=float).reshape(self.fleet.count, 2)
        if not all(self.workspace.contains(c[None], float(r))[0] for c, r in zip(centers, self.fleet.radii)):
            return False
        for obj, (x, y) in zip(self._disks, centers):
            obj.setTranslation(np.array([x, y, 0.0]))
        for i, obj in enumerate(self._disks):
            data = fcl.CollisionData(request=collision_request())
            self._world.manager.collide(obj, data, fcl.defaultCollisionCallback)
            if data.result.is_collision:
                return False
            for other in self._disks[i + 1 :]:
                if fcl.collide(obj, other, collision_request(), fcl.CollisionResult()):
                    return False
        return True
