"""A Klampt CSpace, written the course's way, planned with OMPL's planners through motionlab.

from_klampt(space) takes a klampt.plan.cspace.CSpace subclass with feasible(q), bounds in
`bound` (setBounds), and optionally visible(a, b) and sample(). Without visible, edges are
checked as Klampt checks them: states every `eps` along the straight line.
"""

import sys

import numpy as np
from klampt.plan.cspace import CSpace  # the `peers` extra: pip install 'motionlab[peers]'

from motionlab import plan
from motionlab.planning.interop.klampt import from_klampt


class TwoDiskRoom(CSpace):
    """Two disks of radius 0.1 in the unit square around a central disk of radius 0.2: q = (x0, y0, x1, y1)."""

    def __init__(self):
        super().__init__()
        self.radius = 0.1
        self.setBounds([(self.radius, 1.0 - self.radius)] * 4)  # each disk stays inside the walls
        self.eps = 0.005  # edge-check resolution

    def feasible(self, q):
        a, b = np.asarray(q[:2]), np.asarray(q[2:])
        clear_of_centre = all(np.hypot(*(c - 0.5)) >= 0.2 + self.radius for c in (a, b))
        return bool(clear_of_centre and np.hypot(*(a - b)) >= 2 * self.radius)


space = from_klampt(TwoDiskRoom())  # a motionlab C-space (low, high, is_valid, is_motion_valid, sample)
start = np.array([0.15, 0.15, 0.85, 0.85])
goal = np.array([0.85, 0.85, 0.15, 0.15])  # the disks swap corners
result = plan(space, "rrtconnect", time_limit=2.0, seed=5, start=start, goal=goal)

# Verified with the Klampt space's own rule (space.is_motion_valid); check once more, densely.
klampt_space = space.space
dense = [a + t * (b - a) for a, b in zip(result.path[:-1], result.path[1:]) for t in np.linspace(0, 1, 200)]
free = bool(dense) and all(klampt_space.feasible(list(q)) for q in dense)
print(f"solved: {result.solved}  verified: {result.verified}  length: {result.length:.3f}  "
      f"waypoints: {len(result.path)}  dense feasible: {free}")
sys.exit(0 if result.solved and free else 1)
