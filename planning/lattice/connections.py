"""The two motions that join the SE(2) lattice to an exact start and goal.

- **Onto the lattice.** A start heading between two lattice headings is
  first turned in place to the nearer of them (or, if that turn is blocked,
  to the other one). Any turn in place from the start to a farther lattice
  heading passes through one of those two, so trying both is enough.
- **Off the lattice.** The lattice ends at the cell nearest the goal
  position; from there one turn-drive-turn motion
  (``motionlab.robots.diff_drive.steer``) reaches the exact goal position
  (and the goal heading, when the goal fixes one).

Both motions are checked swept (``SE2CSpace.is_motion_valid``: the drive
exactly, the turns conservatively), whatever the lattice's own edge check,
because they are not lattice edges and their length is arbitrary.
"""

from __future__ import annotations

import math

import numpy as np

from motionlab.geometry.types import Array
from motionlab.planning.cspace.diff_drive import SE2CSpace
from motionlab.robots.diff_drive import wrap_angle

GOAL_TOLERANCE = 1e-6
"""A path is solved when it ends within this distance of the goal position (workspace units)."""

ON_LATTICE = 1e-9
"""A start heading within this many lattice steps of a lattice heading is on the lattice (dimensionless)."""


def lattice_heading_candidates(heading: float, headings: int) -> list[int]:
    """Lattice heading indices to turn to from ``heading`` (rad), nearer first.

    One index when ``heading`` is (within ``ON_LATTICE``) a lattice heading
    ``2 pi k / headings``, else the two adjacent ones.
    """
    position = float(heading) * headings / (2.0 * math.pi)
    nearest = round(position)
    if abs(position - nearest) <= ON_LATTICE:
        return [nearest % headings]
    low = math.floor(position)
    ordered = (low, low + 1) if position - low <= 0.5 else (low + 1, low)
    return [k % headings for k in ordered]


def turn_onto_lattice(cspace: SE2CSpace, start: Array, headings: int) -> int | None:
    """The lattice heading index the start can turn to in place, swept-checked; None if every turn is blocked.

    Parameters
    ----------
    cspace
        The robot's C-space.
    start
        Start pose (x, y, theta), valid.
    headings
        Number of lattice headings.
    """
    for k in lattice_heading_candidates(float(start[2]), headings):
        target = np.array([start[0], start[1], 2.0 * math.pi * k / headings])
        if abs(float(wrap_angle(target[2] - start[2]))) <= 1e-12 or cspace.is_motion_valid(start, target):
            return k
    return None


def connect_to_goal(cspace: SE2CSpace, pose: Array, goal: Array) -> Array | None:
    """The exact goal pose reached from ``pose`` by one swept-checked steer motion, or None if it is blocked.

    Parameters
    ----------
    cspace
        The robot's C-space.
    pose
        Where the lattice path ends (x, y, theta).
    goal
        Goal (x, y, theta); a NaN heading is free, and the robot then keeps
        the heading it drives with (no final turn).

    Returns
    -------
    ndarray or None
        (3,) the pose at the goal position, or None when the motion collides
        or leaves the workspace.
    """
    pose = np.asarray(pose, dtype=float)
    goal = np.asarray(goal, dtype=float)
    if math.isnan(goal[2]):
        offset = goal[:2] - pose[:2]
        if math.hypot(*offset) <= GOAL_TOLERANCE:
            return pose.copy()
        bearing = math.atan2(offset[1], offset[0])
        backward = bearing + math.pi
        # Face the goal or face away from it and back up, whichever turns less; no final turn.
        heading = bearing if abs(float(wrap_angle(bearing - pose[2]))) <= abs(float(wrap_angle(backward - pose[2]))) else backward
        target = np.array([goal[0], goal[1], float(wrap_angle(heading))])
    else:
        target = goal.copy()
    return target if cspace.is_motion_valid(pose, target) else None
