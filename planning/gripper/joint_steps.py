"""Exact checks of gripper motions that turn one joint with the other two held.

A grid path is a chain of such steps, and both ends of a step being free
says nothing about the configurations in between: on a coarse grid a step
can sweep a link through a thin obstacle. ``check_joint_steps`` decides
each step in continuous space, by conservative advancement on clearance
(the idea of Mirtich 1996, "Impulse-based dynamic simulation of rigid body
systems", PhD thesis, UC Berkeley):

- turning joint ``k`` by at most ``h`` radians either way of a configuration
  moves every point of the boxes beyond the joint by at most ``R h``, where
  ``R`` is the largest distance from the joint to a corner of those boxes
  (a chord is shorter than its arc) and the other boxes do not move;
- so the step interval around a configuration whose obstacle clearance
  exceeds ``R h`` is free of obstacles; for self-collision the same holds
  for the clearance between link 1 and the gripper, which turning joint 1
  does not change at all (the whole robot turns rigidly);
- an interval that is not proven free is split in two; a configuration in
  collision proves the step blocked.

Clearances are exact box-to-box distances (``motionlab.geometry.obb.box_distance``).
Intervals still undecided when they are narrower than ``MIN_HALF_WIDTH`` or
when ``max_evaluations`` configurations have been checked count as blocked:
the answer is never "free" without a proof.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.errors import InputError
from motionlab.geometry.obb import box_corners, box_distance
from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array, integer
from motionlab.planning.gripper.grid import GripperEnv
from motionlab.robots.gripper import GRIPPER_BOXES

MIN_HALF_WIDTH = 1e-9
"""Narrowest interval half-width, radians, that is still split; narrower undecided intervals count as blocked."""

MAX_EVALUATIONS = 200_000
"""Default bound on configurations evaluated per ``check_joint_steps`` call."""

_CHUNK = 4096
"""Configurations per vectorized clearance batch (bounds temporary memory with many obstacles)."""

_MOVING_BOXES = (slice(0, 5), slice(1, 5), GRIPPER_BOXES)
"""FK boxes that turn with joint 1, 2 and 3 (``BOX_NAMES`` order)."""


class StepVerdict(IntEnum):
    """Outcome of checking one step."""

    FREE = 0
    """Proven collision-free."""
    BLOCKED = 1
    """A configuration inside the step collides."""
    UNDECIDED = 2
    """Neither proven free nor found blocked within the resolution or evaluation bounds."""


def _pivots(env: GripperEnv, q: Array) -> Array:
    """(M, 3, 2) positions of joints 1, 2 and 3 at configurations ``q`` (M, 3)."""
    robot = env.robot
    base = np.broadcast_to(robot.base, (len(q), 2))
    return np.stack([base, robot.joint2(q[:, 0]), robot.joint3(q[:, 0], q[:, 1])], axis=1)


def _clearances(env: GripperEnv, q: Array, joints: NDArray[np.int64], self_collision: bool) -> tuple[Array, Array, Array]:
    """Obstacle clearance, self clearance (inf without self-collision) and turning radius ``R`` at ``q`` (M, 3)."""
    boxes = env.robot.fk_batch(q)  # (M, 5, 5)
    if len(env.obstacles):
        obstacle = box_distance(boxes[:, :, None, :], env.obstacles).min(axis=(1, 2))
    else:
        obstacle = np.full(len(q), np.inf)
    own = np.full(len(q), np.inf)
    if self_collision:
        own = box_distance(boxes[:, 0:1, :], boxes[:, GRIPPER_BOXES, :]).min(axis=1)
    corners = box_corners(boxes)  # (M, 5, 4, 2)
    pivot = _pivots(env, q)[np.arange(len(q)), joints]  # (M, 2)
    reach = np.linalg.norm(corners - pivot[:, None, None, :], axis=-1).max(axis=-1)  # (M, 5) per box
    radius = np.empty(len(q))
    for joint, moving in enumerate(_MOVING_BOXES):
        rows = joints == joint
        radius[rows] = reach[rows, moving].max(axis=1)
    return obstacle, own, radius


def _validate_steps(env: object, starts: Array, joints: object, deltas: object) -> tuple[Array, NDArray[np.int64], Array]:
    if not isinstance(env, GripperEnv):
        raise InputError(f"env: expected a GripperEnv, got {type(env).__name__}")
    q = finite_array(starts, "starts", (None, 3))
    joint_array = np.asarray(joints)
    if joint_array.shape != (len(q),) or joint_array.dtype.kind not in "iu" or np.any((joint_array < 0) | (joint_array > 2)):
        raise InputError(f"joints: expected {len(q)} joint indices in 0..2, got {joint_array!r}")
    delta = finite_array(deltas, "deltas", (len(q),))
    return q, joint_array.astype(np.int64), delta


def check_joint_steps(
    env: GripperEnv,
    starts: Array,
    joints: NDArray[np.int64],
    deltas: Array,
    self_collision: bool = True,
    max_evaluations: int = MAX_EVALUATIONS,
) -> NDArray[np.int8]:
    """Decide, exactly, whether each motion ``starts[i] -> starts[i] + deltas[i] e_joints[i]`` is collision-free.

    Parameters
    ----------
    env
        Robot and obstacles.
    starts : ndarray (M, 3)
        Start configurations, radians.
    joints : ndarray of int (M,)
        The joint each step turns: 0, 1 or 2.
    deltas : ndarray (M,)
        Signed turn of that joint, radians.
    self_collision
        Whether link 1 against the gripper counts as a collision.
    max_evaluations
        Most configurations evaluated in all; steps still undecided then are ``UNDECIDED``.

    Returns
    -------
    ndarray of int8 (M,)
        A ``StepVerdict`` per step. The endpoints are part of the motion.
    """
    q0, joint, delta = _validate_steps(env, starts, joints, deltas)
    max_evaluations = integer(max_evaluations, "max_evaluations")
    if not isinstance(self_collision, (bool, np.bool_)):
        raise InputError(f"self_collision: expected True or False, got {self_collision!r}")
    axis = np.eye(3)
    verdicts = np.full(len(q0), StepVerdict.UNDECIDED, dtype=np.int8)
    for endpoint in (q0, q0 + delta[:, None] * axis[joint]):
        obstacle, own, _ = _clearances(env, endpoint, joint, self_collision)
        verdicts[(obstacle <= 0.0) | (own <= 0.0)] = StepVerdict.BLOCKED
    too_fine = np.zeros(len(q0), dtype=bool)  # steps with an interval too narrow to split and not proven free
    # Pending intervals (step, centre, half-width): a step is free once none is left, blocked as soon as one collides.
    step = np.flatnonzero(verdicts == StepVerdict.UNDECIDED)
    centre = q0[step] + 0.5 * delta[step, None] * axis[joint[step]]
    half = 0.5 * np.abs(delta[step])
    evaluations = 2 * len(q0)
    while len(step) and evaluations + len(step) <= max_evaluations:
        evaluations += len(step)
        obstacle, own, radius = np.empty(len(step)), np.empty(len(step)), np.empty(len(step))
        for lo in range(0, len(step), _CHUNK):
            part = slice(lo, lo + _CHUNK)
            obstacle[part], own[part], radius[part] = _clearances(env, centre[part], joint[step[part]], self_collision)
        blocked = (obstacle <= 0.0) | (own <= 0.0)
        verdicts[step[blocked]] = StepVerdict.BLOCKED
        bound = radius * half
        proven = (obstacle > bound) & (own > np.where(joint[step] == 0, 0.0, bound))
        open_ = ~blocked & ~proven
        too_fine[step[open_ & (half <= MIN_HALF_WIDTH)]] = True
        split = open_ & (half > MIN_HALF_WIDTH)
        step, centre, half = step[split], centre[split], 0.5 * half[split]
        offset = half[:, None] * axis[joint[step]]
        step, centre, half = np.concatenate([step, step]), np.concatenate([centre - offset, centre + offset]), np.concatenate([half, half])
        keep = (verdicts[step] == StepVerdict.UNDECIDED) & ~too_fine[step]
        step, centre, half = step[keep], centre[keep], half[keep]
    unfinished = np.zeros(len(q0), dtype=bool)
    unfinished[step] = True
    verdicts[(verdicts == StepVerdict.UNDECIDED) & ~too_fine & ~unfinished] = StepVerdict.FREE
    return verdicts
