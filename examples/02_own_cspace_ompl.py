"""Write your own C-space (plain Python + numpy) and plan it with OMPL's planners through motionlab.

A C-space needs only low, high, is_valid, is_motion_valid and sample; plan() wraps it in an
OMPL RealVectorStateSpace with those bounds and verifies the returned path with *your*
is_motion_valid. Optional members (distance, interpolate, sample_free, explain_invalid, ...)
default as documented in motionlab.planning.cspace.protocol.
"""

import sys

import numpy as np

from motionlab import PlanOptions, plan


class PointAmongCircles:
    """A point robot in the unit square with circular obstacles; edges are checked exactly."""

    low = np.array([0.0, 0.0])
    high = np.array([1.0, 1.0])
    centres = np.array([[0.5, 0.5], [0.25, 0.75], [0.75, 0.25]])
    radii = np.array([0.2, 0.12, 0.12])

    def is_valid(self, q):
        return bool(np.all(np.linalg.norm(self.centres - q, axis=1) >= self.radii))

    def is_motion_valid(self, a, b):
        # closest point of the segment a -> b to each centre, in closed form: no tunnelling
        d = b - a
        t = np.clip(((self.centres - a) @ d) / max(float(d @ d), 1e-300), 0.0, 1.0)
        closest = a + t[:, None] * d
        return bool(np.all(np.linalg.norm(self.centres - closest, axis=1) >= self.radii))

    def sample(self, rng):
        return rng.uniform(self.low, self.high)

    def explain_invalid(self, q):  # optional: named in errors for a bad start or goal
        inside = np.flatnonzero(np.linalg.norm(self.centres - q, axis=1) < self.radii)
        return None if len(inside) == 0 else f"inside circle {int(inside[0])}"


space = PointAmongCircles()
start, goal = np.array([0.05, 0.05]), np.array([0.95, 0.95])
ok = True
# A registered name, or any OMPL geometric planner class by name (RRTstar, BITstar, KPIECE1, ...).
for i, planner in enumerate(["rrtconnect", "RRTstar", "KPIECE1"]):
    options = PlanOptions(stop_at_first_solution=True)
    result = plan(space, planner, time_limit=1.0, seed=3 if i == 0 else None, options=options, start=start, goal=goal)
    # an independent dense check of the returned path, on top of motionlab's own verification
    dense = [a + t * (b - a) for a, b in zip(result.path[:-1], result.path[1:]) for t in np.linspace(0, 1, 100)]
    free = bool(dense) and all(space.is_valid(q) for q in dense)
    print(f"{planner}: solved: {result.solved}  verified: {result.verified}  length: {result.length:.3f}  dense check: {free}")
    ok = ok and result.solved and free
sys.exit(0 if ok else 1)
