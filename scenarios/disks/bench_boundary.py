"""The cost of the OMPL boundary, before and after motionlab's fast path, measured in one run.

``python -m motionlab.scenarios.disks.bench_boundary`` times, on a four-disk
built-in scenario:

- one state -> array conversion: OMPL's Python bindings (``state[k][i]``)
  against the compiled reader of ``state_memory``;
- one ``isValid`` and one ``checkMotion`` callback made by OMPL's C++ code:
  the first round's adapters (bindings conversion, then the C-space's
  Python ``is_valid``) on a space that looks up Python overrides, against
  the fused compiled checks on a detached space; the compiled kernel the
  fast callback runs, called straight from Python, is printed beside it;
- RRT-Connect's cost per iteration (one extension attempt: a
  nearest-neighbour query and an edge check) when its trees hold 1k, 10k
  and 50k states, with both set-ups and OMPL's own uniform sampler in each,
  on an open but infeasible problem (``penned_problem``: four small disks,
  the goal of one inside a closed pen), so the trees keep growing.

Each figure is the best of several repeats; ratios compare the two set-ups
measured in the same process. The whole run takes 8-10 minutes on the
2-core machine, most of it growing the first round's trees; each stage is
announced on stderr as it starts.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Sequence

import numpy as np

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Rectangle
from motionlab.geometry.types import Array
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.planning.cspace.protocol import FullCSpace
from motionlab.planning.ompl import ob, og, ou
from motionlab.planning.ompl.adapters import Checks
from motionlab.planning.ompl.compiled_checks import _fleet_state_valid
from motionlab.planning.ompl.spaces import OmplSpace, _bounds
from motionlab.planning.ompl.state_memory import StateMemory, read_python_state
from motionlab.planning.ompl.termination import Stopper
from motionlab.scenarios.disks.builtin import builtin_scenario
from motionlab.scenarios.flag_names import naming_flags
from motionlab.scenarios.problems.robot_kinds import cspace_for

REPEATS = 5
FIRST_SLICE_S = 0.01
"""The first RRT-Connect solve slice (s); ``rrtconnect_us_per_iteration`` doubles it per slice."""
MAX_CALLS = 1_000_000
"""Most ``--calls`` per timing: 5 repeats of a million 40 µs calls take 3 minutes, for each of 3 rows x 2 set-ups."""
TREE_SIZES = (1000, 100_000)
"""Smallest and largest ``--sizes``: below 1,000 states the first 10 ms slices overshoot the size, and the first
round's trees take most of an hour past 100,000."""


def _best_us(call: Callable[[], object], count: int) -> float:
    """Best over ``REPEATS`` of the mean time of ``count`` calls (µs)."""
    best = float("inf")
    for _ in range(REPEATS):
        start = time.perf_counter()
        for _ in range(count):
            call()
        best = min(best, (time.perf_counter() - start) / count * 1e6)
    return best


def first_round_space(cspace: FullCSpace) -> OmplSpace:
    """The compound space as the first round built it: the same C++-owned planes, under a wrapper that looks up Python overrides."""
    space = OmplSpace.__new__(OmplSpace)
    space.topology, space.dimension, space._single = cspace.topology, cspace.dimension, False
    space.space = ob.CompoundStateSpace()
    for factor in cspace.topology:
        plane = ob.SE2StateSpace().getSubspace(0)
        plane.setBounds(_bounds(factor.low, factor.high))
        space.space.addSubspace(plane, 1.0)
    return space


class _BindingsValidity(ob.StateValidityChecker):
    """The first round's ``isValid``: convert through the bindings, then the C-space's Python check."""

    def __init__(self, si: ob.SpaceInformation, cspace: FullCSpace, space: OmplSpace) -> None:
        super().__init__(si)
        self._cspace, self._space = cspace, space

    def isValid(self, state: ob.State) -> bool:  # noqa: N802
        return self._cspace.is_valid(self._space.to_array(state))


class _BindingsMotion(ob.MotionValidator):
    """The first round's ``checkMotion`` (it counted its calls too)."""

    def __init__(self, si: ob.SpaceInformation, cspace: FullCSpace, space: OmplSpace) -> None:
        super().__init__(si)
        self._cspace, self._space = cspace, space
        self.edge_checks = 0

    def checkMotion(self, a: ob.State, b: ob.State, last_valid: object = None) -> bool:  # noqa: N802
        self.edge_checks += 1
        return self._cspace.is_motion_valid(self._space.to_array(a), self._space.to_array(b))


def _wired(cspace: FullCSpace, fast: bool) -> tuple[OmplSpace, ob.SpaceInformation, Callable[[], int], object]:
    """Space, space information, an edge-check counter and the objects to keep alive, first-round style or fast."""
    space = OmplSpace(cspace.topology) if fast else first_round_space(cspace)
    si = ob.SpaceInformation(space.space)
    if fast:
        checks = Checks(si, cspace, StateMemory.for_space(space), Stopper())
        validity, motion = checks.validity, checks.motion
        edge_checks: Callable[[], int] = lambda: checks.edge_checks  # noqa: E731
    else:
        validity, motion = _BindingsValidity(si, cspace, space), _BindingsMotion(si, cspace, space)
        edge_checks = lambda: motion.edge_checks  # noqa: E731
    si.setStateValidityChecker(validity)
    si.setMotionValidator(motion)
    si.setup()
    return space, si, edge_checks, (validity, motion)


def _sampling_us(space: OmplSpace, count: int) -> float:
    """What ``probabilityOfValidState`` costs per state besides the check: OMPL sampling with a C++ checker."""
    si = ob.SpaceInformation(space.space)
    si.setStateValidityChecker(ob.AllValidStateValidityChecker(si))
    si.setup()
    return _best_us(lambda: si.probabilityOfValidState(count), 1) / count


def callback_costs(cspace: FullCSpace, count: int) -> dict[str, tuple[float, float]]:
    """(first round, fast) µs per conversion, per isValid, per checkMotion, and the fast path's kernel alone."""
    rows: dict[str, tuple[float, float]] = {}
    q = cspace.sample_free(np.random.default_rng(0), 2)
    measured: dict[bool, tuple[float, float, float]] = {}
    alive: list[object] = []  # each round's checkers, kept until the end like its states
    for fast in (False, True):
        space, si, _, keep = _wired(cspace, fast)
        memory = StateMemory.for_space(space)
        a, b = ob.State(space.space), ob.State(space.space)
        space.write_state(q[0], a())
        space.write_state(q[1], b())
        held_a, held_b = a(), b()
        buffer = np.empty((1, space.dimension))
        convert = (lambda: read_python_state(id(held_a), memory.layout, buffer, 0)) if fast else (lambda: space.to_array(held_a))
        valid_us = _best_us(lambda: si.probabilityOfValidState(count), 1) / count - _sampling_us(space, count)
        measured[fast] = (_best_us(convert, count), valid_us, _best_us(lambda: si.checkMotion(held_a, held_b), count))
        alive.append(keep)
    for i, name in enumerate(("state -> array", "isValid callback (from C++)", "checkMotion (called through si)")):
        rows[name] = (measured[False][i], measured[True][i])
    return rows


def kernel_us(cspace: FullCSpace, count: int) -> float:
    """µs per call of the compiled kernel the fast ``isValid`` runs, called from Python on a held state."""
    space = OmplSpace(cspace.topology)
    memory = StateMemory.for_space(space)
    handle = ob.State(space.space)
    memory.write(cspace.sample_free(np.random.default_rng(1), 1)[0], handle())
    held = handle()
    rows, counts, pointers = np.zeros((2, space.dimension)), np.zeros(3, dtype=np.int64), np.zeros(2, dtype=np.int64)
    data = cspace.compiled_clearance.data  # type: ignore[attr-defined]
    return _best_us(lambda: _fleet_state_valid(id(held), memory.layout, rows, counts, pointers, *data), count)


def penned_problem() -> Scenario:
    """Four disks of radius 0.02 in the unit square; disk 0's goal lies in a closed 0.1-wide pen, so no path exists."""
    walls = {
        "pen_bottom": Rectangle(0.78, 0.78, 0.92, 0.80),
        "pen_top": Rectangle(0.78, 0.90, 0.92, 0.92),
        "pen_left": Rectangle(0.78, 0.80, 0.80, 0.90),
        "pen_right": Rectangle(0.90, 0.80, 0.92, 0.90),
    }
    start = np.array([0.1, 0.1, 0.3, 0.1, 0.1, 0.3, 0.3, 0.3])
    goal = np.array([0.85, 0.85, 0.6, 0.2, 0.2, 0.6, 0.5, 0.5])
    return Scenario("penned", Rectangle(0.0, 0.0, 1.0, 1.0), DiskFleet(np.full(4, 0.02)), tuple(walls.values()), tuple(walls), start, goal)


def rrtconnect_us_per_iteration(cspace: FullCSpace, start: Array, goal: Array, fast: bool, sizes: Sequence[int], slice_s: float = 0.25) -> dict[int, float]:
    """µs of RRT-Connect solve time per extension attempt (edge check), around each tree size in ``sizes``.

    The trees grow in solve slices of ``FIRST_SLICE_S`` at first, doubling up to ``slice_s``, and the tree size is read
    after each; each figure spans the slices just before and after the size is reached. (With 0.25 s slices
    from the start, the fast set-up's first slice grew past 1,000 states, so that figure was measured over later
    slices, at a few thousand states, or read 0 when there were none.)
    """
    space, si, edge_checks, keep = _wired(cspace, fast)
    pdef = ob.ProblemDefinition(si)
    s, g = ob.State(space.space), ob.State(space.space)
    space.write_state(start, s())
    space.write_state(goal, g())
    pdef.setStartAndGoalStates(s, g)
    planner = og.RRTConnect(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    spent, points, slice_now = 0.0, [(0.0, 0, 0)], FIRST_SLICE_S
    target = 1.2 * max(sizes)
    reported = 0
    while points[-1][1] < target:
        if points[-1][1] >= reported + 10000:
            reported = int(points[-1][1]) // 10000 * 10000
            _stage(f"  {reported:,} of {target:,.0f} states")
        t0 = time.perf_counter()
        planner.solve(ob.timedPlannerTerminationCondition(slice_now))
        spent += time.perf_counter() - t0
        slice_now = min(slice_s, 2.0 * slice_now)
        data = ob.PlannerData(si)
        planner.getPlannerData(data)
        points.append((spent, data.numVertices(), edge_checks()))
    times, states, checks = np.array(points).T
    result = {}
    for size in sizes:
        k = int(np.searchsorted(states, size))
        lo, hi = max(0, k - 1), min(len(states) - 1, k + 1)  # states[0] is 0 < size, so lo < k <= hi
        result[size] = (times[hi] - times[lo]) / max(1.0, checks[hi] - checks[lo]) * 1e6
    del keep
    return result


def _checked_cspace(args: argparse.Namespace) -> FullCSpace:
    """The C-space of ``--scenario``, once ``--calls`` and ``--sizes`` are in range (``InputError`` naming the flag)."""
    if not 1 <= args.calls <= MAX_CALLS:
        raise InputError(f"--calls: expected 1 to {MAX_CALLS:,} calls per timing, got {args.calls:,}")
    low, high = TREE_SIZES
    if outside := [size for size in args.sizes if not low <= size <= high]:
        raise InputError(f"--sizes: expected tree sizes from {low:,} to {high:,} states, got {', '.join(f'{size:,}' for size in outside)}")
    return cspace_for(builtin_scenario(args.scenario))


def _stage(what: str) -> None:
    print(what, file=sys.stderr, flush=True)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="big_circle", help="four-disk built-in scenario for the callbacks (default big_circle)")
    parser.add_argument("--calls", type=int, default=20000, help="calls per timing (default 20000)")
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 50000], help="RRT-Connect tree sizes")
    args = parser.parse_args(argv)
    try:
        cspace = _checked_cspace(args)
    except InputError as error:
        parser.error(naming_flags(str(error), {"scenario": "--scenario"}))
    ou.setLogLevel(ou.LOG_ERROR)
    _stage("timing conversions and callbacks")
    rows = callback_costs(cspace, args.calls)
    penned = penned_problem()
    penned_space = cspace_for(penned)
    _stage("growing RRT-Connect trees, first round's set-up")
    before = rrtconnect_us_per_iteration(penned_space, penned.start, penned.goal, False, args.sizes)
    _stage("growing RRT-Connect trees, motionlab's set-up")
    after = rrtconnect_us_per_iteration(penned_space, penned.start, penned.goal, True, args.sizes)
    for size in args.sizes:
        rows[f"RRT-Connect iteration, trees of {size:,} states"] = (before[size], after[size])
    print("| measurement | first round (µs) | motionlab (µs) | first round / motionlab |")
    print("|---|---:|---:|---:|")
    for name, (slow, fast) in rows.items():
        print(f"| {name} | {slow:.2f} | {fast:.2f} | {slow / fast:.1f}x |")
    kernel = kernel_us(cspace, args.calls)
    callback = rows["isValid callback (from C++)"][1]
    print(f"\ncompiled kernel the fast isValid runs, called from Python: {kernel:.2f} µs; the whole callback costs {callback / kernel:.2f}x that")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
