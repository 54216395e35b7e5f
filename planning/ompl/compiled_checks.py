"""State and edge checks for OMPL callbacks: compiled end to end where the C-space allows it.

A C-space with ``compiled_clearance`` (``motionlab.planning.cspace.protocol``)
hands over its numba clearance kernels, used unless the C-space's class
overrides the ``is_valid``/``is_motion_valid`` they stand for. For the built-in disk-fleet kernels
one compiled function reads the OMPL state's memory (``state_memory``),
counts the check and runs the kernel, so an ``isValid`` callback is a single
compiled call. Any other compiled kernel takes two (read, then check); a
C-space without compiled kernels gets its arrays through ``StateMemory`` and
its own ``is_valid``/``is_motion_valid``.

Such Python hooks may take milliseconds per call, and an OMPL planner
finishes its iteration after the clock runs out: RRT* rewiring dozens of
neighbours overran a 1 s budget by 0.17 s with a user's arm C-space. So once
the solve's termination condition has fired (``Stopper.expired``), a check
through Python answers "invalid" without calling the hook: conservative, and
nothing found after the budget would count. The compiled checks cost
microseconds and are not cut short.

Every check also stores the C++ addresses of the states it read in
``pointers`` (the roadmap monitor of ``first_connection`` keys on them) and
counts itself in ``counts``: ``[state checks, edge checks, sampled states]``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numba import njit

from motionlab.geometry import disk_fleet_kernels as fleet_kernels
from motionlab.geometry.types import Array, IntArray
from motionlab.planning.cspace.protocol import CompiledClearance, FullCSpace, verdict
from motionlab.planning.ompl import ob
from motionlab.planning.ompl.state_memory import StateMemory, read_state, state_pointer
from motionlab.planning.ompl.termination import Stopper

STATE_CHECKS, EDGE_CHECKS, SAMPLED_STATES = 0, 1, 2
"""Indices into the ``counts`` array."""

StateCheck = Callable[[ob.State], bool]
MotionCheck = Callable[[ob.State, ob.State], bool]


@njit(cache=True)
def _fleet_state_valid(
    python_address: int, layout: IntArray, rows: Array, counts: IntArray, pointers: IntArray,
    radii: Array, bounds: Array, circles: Array, polygons: Array,
) -> bool:
    pointers[0] = state_pointer(python_address)
    read_state(pointers[0], layout, rows, 0)
    counts[STATE_CHECKS] += 1
    return fleet_kernels.state_clearance(rows[0:1], radii, bounds, circles, polygons, 0.0)[0] >= 0.0


@njit(cache=True)
def _fleet_motion_valid(
    address_a: int, address_b: int, layout: IntArray, rows: Array, counts: IntArray, pointers: IntArray,
    radii: Array, bounds: Array, circles: Array, polygons: Array,
) -> bool:
    pointers[0] = state_pointer(address_a)
    pointers[1] = state_pointer(address_b)
    read_state(pointers[0], layout, rows, 0)
    read_state(pointers[1], layout, rows, 1)
    counts[EDGE_CHECKS] += 1
    return fleet_kernels.motion_clearance(rows[0:1], rows[1:2], radii, bounds, circles, polygons, 0.0)[0] >= 0.0


@njit(cache=True)
def _read_one(python_address: int, layout: IntArray, rows: Array, counts: IntArray, pointers: IntArray) -> None:
    pointers[0] = state_pointer(python_address)
    read_state(pointers[0], layout, rows, 0)
    counts[STATE_CHECKS] += 1


@njit(cache=True)
def _read_two(address_a: int, address_b: int, layout: IntArray, rows: Array, counts: IntArray, pointers: IntArray) -> None:
    pointers[0] = state_pointer(address_a)
    pointers[1] = state_pointer(address_b)
    read_state(pointers[0], layout, rows, 0)
    read_state(pointers[1], layout, rows, 1)
    counts[EDGE_CHECKS] += 1


class CheckBuffers:
    """The arrays one planning call's checks share: rows read from OMPL, counts, state addresses.

    Attributes
    ----------
    rows
        (2, d) configurations of the states last checked (row 1 only for edges).
    counts
        ``[state checks, edge checks, sampled states]``.
    pointers
        C++ addresses of the states last checked.
    """

    def __init__(self, dimension: int) -> None:
        self.rows = np.zeros((2, dimension))
        self.counts = np.zeros(3, dtype=np.int64)
        self.pointers = np.zeros(2, dtype=np.int64)


def _compiled(cspace: FullCSpace, method: str) -> CompiledClearance | None:
    """``cspace``'s compiled kernels, if they stand for its own (not overridden) ``method``."""
    compiled: CompiledClearance | None = getattr(cspace, "compiled_clearance", None)
    if compiled is None or getattr(type(cspace), method, None) is not getattr(compiled, method):
        return None
    return compiled


def state_check(cspace: FullCSpace, memory: StateMemory, buffers: CheckBuffers, stopper: Stopper) -> StateCheck:
    """A function ``check(state) -> bool`` for ``isValid``: compiled where ``cspace`` and ``memory`` allow.

    Through Python, it answers False once ``stopper`` has expired (module notes).
    """
    compiled = _compiled(cspace, "is_valid")
    layout, rows, counts, pointers = memory.layout, buffers.rows, buffers.counts, buffers.pointers
    if memory.fast and compiled is not None and compiled.state is fleet_kernels.state_clearance:
        radii, bounds, circles, polygons = compiled.data

        def fused(state: ob.State) -> bool:
            return _fleet_state_valid(id(state), layout, rows, counts, pointers, radii, bounds, circles, polygons)

        return fused
    if memory.fast and compiled is not None:
        kernel, data = compiled.state, compiled.data

        def two_calls(state: ob.State) -> bool:
            _read_one(id(state), layout, rows, counts, pointers)
            return bool(kernel(rows[0:1], *data, 0.0)[0] >= 0.0)

        return two_calls

    def through_python(state: ob.State) -> bool:
        if stopper.expired:
            return False
        counts[STATE_CHECKS] += 1
        rows[0] = memory.to_array(state)
        pointers[0] = state_pointer(id(state)) if memory.fast else 0
        return verdict(cspace.is_valid(rows[0]), "is_valid")

    return through_python


def motion_check(cspace: FullCSpace, memory: StateMemory, buffers: CheckBuffers, stopper: Stopper) -> MotionCheck:
    """A function ``check(a, b) -> bool`` for ``checkMotion``: compiled where ``cspace`` and ``memory`` allow.

    Through Python, it answers False once ``stopper`` has expired (module notes).
    """
    compiled = _compiled(cspace, "is_motion_valid")
    layout, rows, counts, pointers = memory.layout, buffers.rows, buffers.counts, buffers.pointers
    if memory.fast and compiled is not None and compiled.motion is fleet_kernels.motion_clearance:
        radii, bounds, circles, polygons = compiled.data

        def fused(a: ob.State, b: ob.State) -> bool:
            return _fleet_motion_valid(id(a), id(b), layout, rows, counts, pointers, radii, bounds, circles, polygons)

        return fused
    if memory.fast and compiled is not None:
        kernel, data = compiled.motion, compiled.data

        def two_calls(a: ob.State, b: ob.State) -> bool:
            _read_two(id(a), id(b), layout, rows, counts, pointers)
            return bool(kernel(rows[0:1], rows[1:2], *data, 0.0)[0] >= 0.0)

        return two_calls

    def through_python(a: ob.State, b: ob.State) -> bool:
        if stopper.expired:
            return False
        counts[EDGE_CHECKS] += 1
        rows[0], rows[1] = memory.to_array(a), memory.to_array(b)
        if memory.fast:
            pointers[0], pointers[1] = state_pointer(id(a)), state_pointer(id(b))
        return verdict(cspace.is_motion_valid(rows[0], rows[1]), "is_motion_valid")

    return through_python
