"""The SE(2) C-space of a differential-drive robot: fcl checks, swept edges, its metric.

Conventions
-----------
- **Bounds.** The workspace rectangle bounds the reference point (the axle
  midpoint); the footprint may overhang it. Walls the footprint must not
  cross are obstacles. So a room [0, 5] x [0, 3] admits the start (0, 0, 0).
- **States** are checked by python-fcl (``motionlab.geometry.footprint_fcl``); batches
  (free-space sampling) by the vectorized SAT kernel
  (``motionlab.geometry.footprint_kernels``), which the tests hold against fcl.
- **Touching is a collision**, for states and motions alike: shapes are
  closed sets, as in the SAT kernel. fcl's collision query misses some exact
  contacts (a box's top face but not its bottom one), so a state is valid
  only when fcl's distance exceeds ``CONTACT`` times the workspace size,
  rounding noise at exact contact.
- **Edges** mean what the robot can execute: ``motionlab.robots.diff_drive.steer``,
  turn in place, drive straight, turn in place. ``is_motion_valid`` checks
  that motion swept: the drive exactly (hull of the two end footprints), the
  turns conservatively (never misses a collision, over-reaches by at most
  about ``rho_max * max_turn_step``). ``is_spin_free`` decides one turn
  in place exactly, for checking wheel commands (whose spins may merge two
  turns). OMPL's own SE(2) interpolation (a
  sideways slide) is only used by planners to place new states, never as
  an edge, so ``motion_check="discrete"`` is refused.
- **Metric.** ``path_length`` is the mean wheel travel, the SE(2) metric
  ``|drive| + (L / 2) * |rotation|``: a spin by ``a`` rad moves each wheel's
  contact point by ``L a / 2``. At a fixed wheel speed it is proportional
  to the execution time.
- **Free goal heading.** A goal ``[x, y, NaN]`` means any heading. ``plan``
  gives OMPL every collision-free heading of 72 candidates at the goal
  position as a set of goal states (``goal_configurations``), and the planner
  ends at whichever it reaches. Where a single pose is needed (error
  messages), ``goal_heading`` stands in: the free candidate
  closest to the bearing from the start to the goal.
- **Non-finite poses are invalid.** The checkers a planner calls
  (``is_valid``, ``is_motion_valid``, ``is_spin_free``, ``state_clearance``, ``path_clearance``)
  read a NaN or infinite coordinate, the heading included, as invalid
  (clearance -inf), as the disk kernels do: a free heading means something
  only for a goal, and only ``goal_configurations``, ``explain_invalid`` and
  ``resolve`` read it so. A caller with a free-heading goal resolves it first.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from motionlab.geometry.errors import InputError
from motionlab.geometry.footprint_fcl import FclFootprint
from motionlab.geometry.footprint_kernels import FootprintKernel, pair_normals, place, rotation_steps
from motionlab.planning.problem import Scenario, robot_of
from motionlab.geometry.types import Array, BoolArray
from motionlab.geometry.validation import finite_float, numeric_array
from motionlab.planning.cspace.sampling import fill_by_rejection, require_generator
from motionlab.planning.cspace.metric import topology_distance, topology_interpolate
from motionlab.planning.cspace.topology import SE2Block, Topology
from motionlab.robots.diff_drive import DiffDrive, steer, wrap_angle

logger = logging.getLogger(__name__)

CONTACT = 1e-12
"""Clearance, as a fraction of the workspace size (at least 1), at or below which a footprint touches an obstacle."""
SPIN_MIN_HALF_WIDTH = 1e-9
"""Narrowest sub-turn half-width (rad) ``is_spin_free`` still splits; a narrower undecided one counts as blocked."""

SPIN_MAX_EVALUATIONS = 100_000
"""Poses ``is_spin_free`` checks with fcl at most; a spin still undecided then counts as blocked."""

GOAL_HEADING_CANDIDATES = 72
"""Headings tried (every 5 degrees) when choosing a concrete heading for a free goal."""


def _pose(q: Array, field: str = "q") -> Array:
    """``q`` as one pose (3,) of floats; NaN and inf are kept (the checkers call them invalid).

    Raises
    ------
    InputError
        Naming ``field`` if ``q`` is not three numbers (x, y, theta).
    """
    if isinstance(q, np.ndarray) and q.dtype == np.float64 and q.shape == (3,):
        return q  # the planners' usual case, without the conversion below
    pose = numeric_array(q, field)
    if pose.shape != (3,):
        raise InputError(f"{field}: expected one pose (x, y, theta) of shape (3,), got shape {pose.shape}")
    return pose


def _rows(q: Array, field: str) -> Array:
    """``q``, one pose (3,) or a batch (M, 3), as float rows (M, 3); NaN and inf are kept.

    Raises
    ------
    InputError
        Naming ``field`` if ``q`` is not numbers of either shape.
    """
    if isinstance(q, np.ndarray) and q.dtype == np.float64 and q.ndim == 2 and q.shape[1] == 3:
        return q
    rows = numeric_array(q, field)
    if rows.shape != (3,) and (rows.ndim != 2 or rows.shape[1] != 3):
        raise InputError(f"{field}: expected poses (x, y, theta) of shape (3,) or (M, 3), got shape {rows.shape}")
    return rows.reshape(-1, 3)


def _finite(q: Array) -> bool:
    return bool(np.isfinite(q).all())


def _finite_pose(q: Array, field: str) -> Array:
    """``_pose(q, field)``, refusing a NaN or infinite coordinate (``InputError`` naming ``field``)."""
    pose = _pose(q, field)
    if not _finite(pose):
        raise InputError(f"{field}: expected finite poses, got {pose.tolist()}")
    return pose


def _finite_rows(q: Array, field: str) -> Array:
    """``_rows(q, field)``, refusing a NaN or infinite coordinate (for measures, which have no "invalid" answer).

    Raises
    ------
    InputError
        Naming ``field`` for another shape, or the first pose with a non-finite coordinate.
    """
    rows = _rows(q, field)
    bad = np.flatnonzero(~np.isfinite(rows).all(axis=1))
    if len(bad):
        raise InputError(f"{field}: expected finite poses, got {rows[bad[0]].tolist()} at row {int(bad[0])}")
    return rows


class SE2CSpace:
    """The SE(2) C-space of a ``DiffDrive`` among obstacles: fcl-backed checks and turn-drive-turn edges."""

    discrete_motion_refusal: str | None = (
        "motion_check: the differential-drive C-space needs motion_check='exact'; OMPL's discrete check "
        "follows straight SE(2) interpolation (a sideways slide), not the turn-drive-turn edges"
    )

    def __init__(self, scenario: Scenario) -> None:
        """The C-space of ``scenario``, whose robot is a ``DiffDrive``.

        Raises
        ------
        InputError
            If ``scenario`` is not a ``Scenario`` or its robot is another model.
        """
        robot = robot_of(scenario, DiffDrive)
        self.robot = robot
        self.workspace = scenario.workspace
        self.obstacle_names = scenario.obstacle_names
        self.fcl = FclFootprint(robot.footprint, scenario.obstacles, scenario.obstacle_names)
        self.kernel = FootprintKernel(robot.footprint, scenario.obstacles)
        ws = scenario.workspace
        self.contact = CONTACT * max(1.0, ws.xmax - ws.xmin, ws.ymax - ws.ymin)
        """Clearance (workspace units) at or below which the footprint touches an obstacle."""
        self.low = np.array([ws.xmin, ws.ymin, -math.pi])
        self.high = np.array([ws.xmax, ws.ymax, math.pi])
        self.topology: Topology = (SE2Block((ws.xmin, ws.ymin), (ws.xmax, ws.ymax), "pose"),)
        self.goal_heading = self._free_heading(scenario.start, scenario.goal)

    @property
    def dimension(self) -> int:
        """C-space dimension 3 (x, y, theta)."""
        return 3

    def sample(self, rng: np.random.Generator) -> Array:
        """One pose uniform in the bounds (heading in [-pi, pi)), valid or not.

        Raises
        ------
        InputError
            If ``rng`` is not a ``numpy.random.Generator``.
        """
        return require_generator(rng).uniform(self.low, self.high)

    def distance(self, a: Array, b: Array) -> float:
        """OMPL's SE(2) metric: the planar distance plus half the shortest heading difference (``metric``).

        Raises
        ------
        InputError
            If ``a`` or ``b`` is not three numbers.
        """
        return topology_distance(self.topology, _pose(a, "a"), _pose(b, "b"))

    def interpolate(self, a: Array, b: Array, t: float) -> Array:
        """OMPL's SE(2) interpolation: (x, y) on the straight line, the heading along the shorter arc.

        Planners use it to place new states; the robot's edge between two
        poses is ``steer``'s turn-drive-turn motion, which ``is_motion_valid`` checks.

        Raises
        ------
        InputError
            If ``a`` or ``b`` is not three numbers, or ``t`` is not a finite number.
        """
        return topology_interpolate(self.topology, _pose(a, "a"), _pose(b, "b"), finite_float(t, "t"))

    def are_valid(self, q: Array) -> BoolArray:
        """(M,) ``is_valid`` of (M, 3) poses (``InputError`` for another shape)."""
        return np.array([self.is_valid(row) for row in _rows(q, "q")], dtype=bool)

    def are_motions_valid(self, q0: Array, q1: Array) -> BoolArray:
        """(M,) ``is_motion_valid`` of the edges q0[i] -> q1[i], each (M, 3) (``InputError`` for other shapes or counts)."""
        starts, ends = _rows(q0, "q0"), _rows(q1, "q1")
        if starts.shape != ends.shape:
            raise InputError(f"q0, q1: expected as many start as end poses, got {len(starts)} and {len(ends)}")
        return np.array([self.is_motion_valid(a, b) for a, b in zip(starts, ends)], dtype=bool)

    def _free_heading(self, start: Array, goal: Array) -> float:
        if not math.isnan(goal[2]):
            return float(goal[2])
        bearing = math.atan2(goal[1] - start[1], goal[0] - start[0])
        candidates = wrap_angle(bearing + np.linspace(-math.pi, math.pi, GOAL_HEADING_CANDIDATES, endpoint=False))
        order = np.argsort(np.abs(wrap_angle(candidates - bearing)), kind="stable")
        for theta in candidates[order]:
            if not self._touches(np.array([goal[0], goal[1], theta])):
                return float(theta)
        return float(bearing)

    def goal_configurations(self, goal: Array) -> Array:
        """Every collision-free heading (of ``GOAL_HEADING_CANDIDATES``) at a free-heading goal.

        A goal with a fixed heading is itself. OMPL then plans to whichever of
        these goal states it reaches first (an ``ob.GoalStates`` set).
        """
        goal = _pose(goal, "goal")
        if not math.isnan(goal[2]):
            return goal.reshape(1, 3)
        thetas = wrap_angle(np.linspace(-math.pi, math.pi, GOAL_HEADING_CANDIDATES, endpoint=False))
        poses = np.column_stack([np.full_like(thetas, goal[0]), np.full_like(thetas, goal[1]), thetas])
        free = poses[[self.is_valid(pose) for pose in poses]]
        return free if len(free) else self.resolve(goal).reshape(1, 3)

    def resolve(self, q: Array) -> Array:
        """``q`` with a free (NaN) heading replaced by ``goal_heading`` (the scenario goal's stand-in heading)."""
        q = _pose(q)
        return np.array([q[0], q[1], self.goal_heading]) if math.isnan(q[2]) else q

    def _inside(self, q: Array) -> bool:
        return bool(self.workspace.contains(np.asarray(q[:2]).reshape(1, 2))[0])

    def _bound_margin(self, q: Array) -> float:
        ws = self.workspace
        return float(min(q[0] - ws.xmin, ws.xmax - q[0], q[1] - ws.ymin, ws.ymax - q[1]))

    def state_clearance(self, q: Array) -> Array:
        """(M,) clearance of poses (M, 3) (workspace units): the fcl distance of the footprint to the nearest
        obstacle (-1 on overlap), the reference point's negative margin when it is outside the workspace,
        or -inf for a pose with a NaN or infinite coordinate (``InputError`` for another shape)."""
        return np.array([self._clearance(p) for p in _rows(q, "q")])

    def _clearance(self, q: Array) -> float:
        if not _finite(q):
            return -math.inf
        return self.fcl.distance(q) if self._inside(q) else self._bound_margin(q)

    def _touches(self, q: Array) -> bool:
        """Whether the footprint at pose ``q`` overlaps or touches an obstacle (fcl distance, module notes)."""
        return self.fcl.distance(q) <= self.contact

    def is_valid(self, q: Array) -> bool:
        """Whether pose ``q`` (3,) is finite, its reference point inside the workspace and its footprint touches nothing (fcl).

        A NaN or infinite coordinate is invalid, the heading included (module notes).

        Raises
        ------
        InputError
            If ``q`` is not three numbers.
        """
        q = _pose(q)
        return _finite(q) and self._inside(q) and not self._touches(q)

    def is_motion_valid(self, q0: Array, q1: Array) -> bool:
        """Whether the swept turn-drive-turn motion from q0 to q1 stays free (module notes).

        Endpoints must be finite and inside the workspace; the drive segment then is too.

        Raises
        ------
        InputError
            If ``q0`` or ``q1`` is not three numbers.
        """
        q0, q1 = _pose(q0, "q0"), _pose(q1, "q1")
        if not (_finite(q0) and _finite(q1) and self._inside(q0) and self._inside(q1)):
            return False
        pieces = self.swept_pieces(q0, q1)
        if len(pieces) == 0:
            return not self._touches(q0)
        return not bool(self.kernel.hull_hits(pieces, pair_normals(pieces)).any())

    def is_spin_free(self, pose: Array, turn: float) -> bool:
        """Whether turning in place by ``turn`` rad from ``pose`` (3,) touches nothing, decided exactly (to fcl's distance).

        Unlike the planners' conservative turning test, the answer does not
        depend on how a turn is split: turning by at most ``h`` rad either way
        of a heading moves every footprint point by at most ``rho h`` (a chord
        is shorter than its arc; ``rho`` is ``DiffDrive.radius``, the
        footprint's farthest vertex from the reference point). So a sub-turn
        around a heading whose fcl clearance exceeds ``rho h`` plus the
        contact tolerance (module notes) is free, a pose that touches an
        obstacle blocks the turn, and anything else is split in two. A
        sub-turn still undecided below ``SPIN_MIN_HALF_WIDTH``, or after
        ``SPIN_MAX_EVALUATIONS`` poses (a few seconds of fcl queries), counts
        as blocked, with a warning: "free" is always proven, to the accuracy
        of fcl's distance (up to 5e-6 above the exact one for the tests'
        pebble). The reference point does not move, so only its own pose's
        workspace bound is checked. A non-finite pose or turn is not free.

        Raises
        ------
        InputError
            If ``pose`` is not three numbers or ``turn`` is not a number (rad).
        """
        pose = _pose(pose, "pose")
        angle = numeric_array(turn, "turn")
        if angle.shape != ():
            raise InputError(f"turn: expected one angle (rad), got shape {angle.shape}")
        turn = float(angle)
        if not (_finite(pose) and math.isfinite(turn) and self._inside(pose)):
            return False
        rho = self.robot.radius
        pending = [(0.5 * turn, 0.5 * abs(turn))]  # (centre offset, half-width), rad
        evaluations = 0
        while pending:
            if evaluations == SPIN_MAX_EVALUATIONS:
                logger.warning("a %g rad turn at pose %s is still undecided after %d fcl queries: counted as blocked",
                               turn, pose.tolist(), SPIN_MAX_EVALUATIONS)
                return False
            evaluations += 1
            centre, half = pending.pop()
            clearance = self.fcl.distance(np.array([pose[0], pose[1], pose[2] + centre]))
            if clearance <= self.contact:
                return False
            if clearance > rho * half + self.contact:
                continue
            if half < SPIN_MIN_HALF_WIDTH:
                logger.warning("a %g rad turn at pose %s grazes an obstacle more closely than a %g rad sub-turn can decide: counted as blocked",
                               turn, pose.tolist(), SPIN_MIN_HALF_WIDTH)
                return False
            pending += [(centre - 0.5 * half, 0.5 * half), (centre + 0.5 * half, 0.5 * half)]
        return True

    def path_clearance(self, path: Array) -> float:
        """Lower bound on the clearance along a path (k, 3) of turn-drive-turn edges.

        The minimum over the swept pieces (drive hulls exactly, turn hulls
        conservatively) of the fcl distance, and over the vertices of the
        workspace margin of the reference point; -inf if a vertex is not finite.
        ``InputError`` if ``path`` is not poses (k, 3).
        """
        path = _rows(path, "path")
        if len(path) == 0:
            raise InputError("path: expected at least one pose, got none")
        best = float(self.state_clearance(path).min())
        if not math.isfinite(best):
            return best
        for q0, q1 in zip(path[:-1], path[1:]):
            for points in self.swept_pieces(q0, q1):
                best = min(best, self.fcl.hull_distance(points))
        return best

    def swept_pieces(self, q0: Array, q1: Array) -> Array:
        """Point sets (P, 2k, 2) whose convex hulls cover the turn-drive-turn motion q0 -> q1.

        Rotation steps as in ``FootprintKernel.rotation_hulls`` (conservative), and
        the hull of the two end footprints of the drive (exact). Empty for q0 == q1.
        ``InputError`` if ``q0`` or ``q1`` is not three finite numbers.
        """
        q0, q1 = _finite_pose(q0, "q0"), _finite_pose(q1, "q1")
        motion = steer(q0, q1)
        kernel, pieces = self.kernel, []
        drive_start = np.array([q0[0], q0[1], motion.heading])
        drive_end = np.array([q1[0], q1[1], motion.heading])
        if motion.turn_first:
            steps = rotation_steps(motion.turn_first, kernel.max_turn_step)
            pieces.append(kernel.rotation_hulls(q0[None], np.array([motion.turn_first]), steps)[0])
        if motion.distance:
            pieces.append(place(kernel.footprint, np.vstack([drive_start, drive_end])).reshape(1, -1, 2))
        if motion.turn_last:
            steps = rotation_steps(motion.turn_last, kernel.max_turn_step)
            pieces.append(kernel.rotation_hulls(drive_end[None], np.array([motion.turn_last]), steps)[0])
        if not pieces:
            return np.zeros((0, 2 * len(kernel.footprint), 2))
        return np.concatenate(pieces, axis=0)

    def explain_invalid(self, q: Array) -> str | None:
        """Why a pose is invalid, naming the obstacles the footprint hits; None if valid.

        A free (NaN) heading reads as a free-heading goal: invalid only if no
        candidate heading at its position is free (``goal_configurations``).
        An infinite heading, or a NaN or infinite position, is invalid.

        Raises
        ------
        InputError
            If ``q`` is not three numbers.
        """
        q = _pose(q)
        ws = self.workspace
        if not _finite(q[:2]):
            return f"position ({q[0]:g}, {q[1]:g}) is not finite"
        if not self._inside(q):
            return (
                f"position ({q[0]:g}, {q[1]:g}) is outside the workspace "
                f"[{ws.xmin:g}, {ws.ymin:g}, {ws.xmax:g}, {ws.ymax:g}]"
            )
        if math.isinf(q[2]):
            return f"heading {q[2]:g} is not finite"
        if math.isnan(q[2]):
            pose = self.goal_configurations(q)[0]
            if not self._touches(pose):
                return None
            return f"at ({q[0]:g}, {q[1]:g}) the footprint collides at every heading, e.g. with {self._blame(pose)}"
        if self._touches(q):
            return f"the footprint at ({q[0]:g}, {q[1]:g}, {q[2]:g} rad) collides with {self._blame(q)}"
        return None

    def _blame(self, q: Array) -> str:
        return ", ".join(f"obstacle '{name}'" for name in self.fcl.names_within(q, self.contact))

    def sample_free(self, rng: np.random.Generator, count: int) -> Array:
        """Exactly ``count`` collision-free poses (count, 3), uniform in the bounds (kernel rejection).

        Raises
        ------
        SamplingError
            If rejection finds fewer (see ``sampling.fill_by_rejection``).
        """

        def free_among(n: int) -> Array:
            draws = rng.uniform(self.low, self.high, size=(n, 3))
            return draws[~self.kernel.pose_hits(draws).any(axis=1)]

        return fill_by_rejection(free_among, count, 3)

    def path_length(self, path: Array) -> float:
        """Mean wheel travel along a path (k, 3) of turn-drive-turn edges (workspace units; module notes).

        ``InputError`` if ``path`` is not finite poses (k, 3).
        """
        path = _finite_rows(path, "path")
        half_base = 0.5 * self.robot.wheel_base
        motions = [steer(a, b) for a, b in zip(path[:-1], path[1:])]
        return float(sum(abs(m.distance) + half_base * m.rotation for m in motions))

    def path_turning(self, path: Array) -> float:
        """Total rotation in place along a path (k, 3) (rad); ``InputError`` if ``path`` is not finite poses (k, 3)."""
        path = _finite_rows(path, "path")
        return float(sum(steer(a, b).rotation for a, b in zip(path[:-1], path[1:])))
