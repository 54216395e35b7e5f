"""Reading and writing OMPL states from compiled code, without Boost.Python indexing.

Converting an OMPL state to numpy through its Python bindings (``state[k][i]``)
costs about 20 µs for a four-disk compound state: every index creates a Python
wrapper object. The memory behind it is simple, so compiled (numba) code can
read it directly in well under 1 µs:

- a Boost.Python instance holds a pointer to its ``instance_holder`` at byte 40
  (after ``PyObject_VAR_HEAD``, ``dict`` and ``weakrefs``); the holder of a
  state handed to a callback holds the C++ ``State*`` at byte 16, after its
  vtable and ``m_next``;
- OMPL states have a vtable (``State`` has a virtual destructor), so the first
  member sits at byte 8: ``CompoundState::components`` (``State**``),
  ``RealVectorStateSpace::StateType::values`` (``double*``) and
  ``SO2StateSpace::StateType::value`` (``double``);
- an ``SE2StateSpace`` state is a compound of an R^2 state and an SO(2) state.

A *layout* (an (F, 3) int64 array, one row per topology factor: component
index, kind, dimension) tells the compiled readers where each factor's
coordinates live. This depends on Boost.Python's and OMPL's memory layout, so
``StateMemory.for_space`` self-tests the fast path against the bindings, on
states made from Python and on states that OMPL passes to a callback, and
falls back to the bindings when anything disagrees.

The Python object must stay alive while its address is in use: take the
address of a state that the caller holds (a callback argument, a local
variable), never of a temporary.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

from motionlab.geometry.types import Array, IntArray
from motionlab.planning.cspace.topology import SE2Block
from motionlab.planning.ompl import ob
from motionlab.planning.ompl.spaces import OmplSpace

logger = logging.getLogger(__name__)

HOLDER_OFFSET = 40
"""Byte offset of ``instance_holder* objects`` in a Boost.Python instance."""
HELD_POINTER_OFFSET = 16
"""Byte offset of the held C++ pointer in a pointer holder."""
FIRST_MEMBER_OFFSET = 8
"""Byte offset of an OMPL state's first member, after its vtable pointer."""

VECTOR_COMPONENT, SE2_COMPONENT, VECTOR_ROOT, SE2_ROOT = 0, 1, 2, 3
"""Layout kinds: a factor that is component ``c`` of a compound state, or the whole state."""


if TYPE_CHECKING:
    # What the compiled callers see. numba's ``@intrinsic`` consumes the typing context argument, and
    # its annotations describe the decorated function's own signature, so mypy would read the typing
    # functions below as taking ``(typingctx, address)``.
    def _load_address(address: int) -> int: ...

    def _load_double(address: int) -> float: ...

    def _store_double(address: int, value: float) -> None: ...

else:

    @intrinsic
    def _load_address(typingctx, address):
        def codegen(context, builder, signature, args):
            return builder.load(builder.inttoptr(args[0], ir.IntType(64).as_pointer()))

        return types.int64(types.int64), codegen

    @intrinsic
    def _load_double(typingctx, address):
        def codegen(context, builder, signature, args):
            return builder.load(builder.inttoptr(args[0], ir.DoubleType().as_pointer()))

        return types.float64(types.int64), codegen

    @intrinsic
    def _store_double(typingctx, address, value):
        def codegen(context, builder, signature, args):
            builder.store(args[1], builder.inttoptr(args[0], ir.DoubleType().as_pointer()))
            return context.get_dummy_value()

        return types.void(types.int64, types.float64), codegen


@njit(cache=True)
def state_pointer(python_address: int) -> int:
    """The C++ ``State*`` behind the Boost.Python object at ``python_address`` (``id(state)``)."""
    holder = _load_address(python_address + HOLDER_OFFSET)
    return _load_address(holder + HELD_POINTER_OFFSET)


@njit(cache=True)
def _factor_base(state: int, component: int, kind: int) -> int:
    if kind == VECTOR_ROOT or kind == SE2_ROOT:
        return state
    components = _load_address(state + FIRST_MEMBER_OFFSET)
    return _load_address(components + 8 * component)


@njit(cache=True)
def read_state(state: int, layout: IntArray, out: Array, row: int) -> None:
    """Copy the coordinates of the C++ state at address ``state`` into ``out[row]``."""
    column = 0
    for f in range(layout.shape[0]):
        kind, dim = layout[f, 1], layout[f, 2]
        base = _factor_base(state, layout[f, 0], kind)
        if kind == VECTOR_COMPONENT or kind == VECTOR_ROOT:
            values = _load_address(base + FIRST_MEMBER_OFFSET)
            for j in range(dim):
                out[row, column + j] = _load_double(values + 8 * j)
        else:
            parts = _load_address(base + FIRST_MEMBER_OFFSET)
            values = _load_address(_load_address(parts) + FIRST_MEMBER_OFFSET)
            out[row, column] = _load_double(values)
            out[row, column + 1] = _load_double(values + 8)
            out[row, column + 2] = _load_double(_load_address(parts + 8) + FIRST_MEMBER_OFFSET)
        column += dim


@njit(cache=True)
def write_state(state: int, layout: IntArray, q: Array, row: int) -> None:
    """Write ``q[row]`` into the C++ state at address ``state``; SE(2) headings are wrapped into [-pi, pi)."""
    column = 0
    for f in range(layout.shape[0]):
        kind, dim = layout[f, 1], layout[f, 2]
        base = _factor_base(state, layout[f, 0], kind)
        if kind == VECTOR_COMPONENT or kind == VECTOR_ROOT:
            values = _load_address(base + FIRST_MEMBER_OFFSET)
            for j in range(dim):
                _store_double(values + 8 * j, q[row, column + j])
        else:
            parts = _load_address(base + FIRST_MEMBER_OFFSET)
            values = _load_address(_load_address(parts) + FIRST_MEMBER_OFFSET)
            _store_double(values, q[row, column])
            _store_double(values + 8, q[row, column + 1])
            heading = q[row, column + 2]
            wrapped = (heading + math.pi) % (2.0 * math.pi) - math.pi
            _store_double(_load_address(parts + 8) + FIRST_MEMBER_OFFSET, wrapped)
        column += dim


@njit(cache=True)
def read_python_state(python_address: int, layout: IntArray, out: Array, row: int) -> None:
    """``read_state`` for the Boost.Python object at ``python_address``."""
    read_state(state_pointer(python_address), layout, out, row)


@njit(cache=True)
def write_python_state(python_address: int, layout: IntArray, q: Array, row: int) -> None:
    """``write_state`` for the Boost.Python object at ``python_address``."""
    write_state(state_pointer(python_address), layout, q, row)


def layout_of(space: OmplSpace) -> IntArray:
    """The (F, 3) layout of ``space``'s states: component index, kind, dimension per factor."""
    single = len(space.topology) == 1
    rows = []
    for component, factor in enumerate(space.topology):
        is_se2 = isinstance(factor, SE2Block)
        kind = (SE2_ROOT if is_se2 else VECTOR_ROOT) if single else (SE2_COMPONENT if is_se2 else VECTOR_COMPONENT)
        rows.append((component, kind, factor.dimension))
    return np.array(rows, dtype=np.int64)


@dataclass(frozen=True)
class StateMemory:
    """Fast state <-> array conversion for one ``OmplSpace``, or the bindings where the fast path failed its self-test.

    Attributes
    ----------
    space
        The OMPL space whose states are converted.
    layout
        Its (F, 3) layout (see the module notes).
    fast
        Whether the compiled readers passed the self-test; when False every
        conversion goes through ``space.to_array``/``space.write_state``.
    """

    space: OmplSpace
    layout: IntArray
    fast: bool

    @classmethod
    def for_space(cls, space: OmplSpace) -> StateMemory:
        """Conversion for ``space``, self-tested against the bindings (see the module notes)."""
        layout = layout_of(space)
        fast = _agrees_with_bindings(space, layout)
        if not fast:
            logger.warning("fast OMPL state access disagrees with the bindings for %s; using the slower bindings", space.topology)
        return cls(space, layout, fast)

    def to_array(self, state: ob.State) -> Array:
        """The (d,) coordinates of ``state`` (a state OMPL passed in, or a ``State()`` handle the caller holds)."""
        if not self.fast:
            return self.space.to_array(state)
        out = np.empty((1, self.space.dimension))
        read_python_state(id(state), self.layout, out, 0)
        return out[0]

    def write(self, q: Array, state: ob.State) -> None:
        """Write the (d,) configuration ``q`` into ``state`` (headings wrapped as ``OmplSpace.write_state`` does)."""
        if not self.fast:
            self.space.write_state(q, state)
            return
        write_python_state(id(state), self.layout, np.ascontiguousarray(q, dtype=float).reshape(1, -1), 0)


SELF_TEST_STATES = 64
"""States compared per self-test, half made from Python and half handed to a callback by OMPL."""


class _CallbackProbe(ob.StateValidityChecker):
    """Compares the fast reader with the bindings on every state OMPL hands it."""

    def __init__(self, si: ob.SpaceInformation, space: OmplSpace, layout: IntArray) -> None:
        super().__init__(si)
        self._space, self._layout = space, layout
        self._buffer = np.empty((1, space.dimension))
        self.mismatches = 0
        self.calls = 0

    def isValid(self, state: ob.State) -> bool:  # noqa: N802 (OMPL's name)
        self.calls += 1
        read_python_state(id(state), self._layout, self._buffer, 0)
        if not np.array_equal(self._buffer[0], self._space.to_array(state)):
            self.mismatches += 1
        return True


def _agrees_with_bindings(space: OmplSpace, layout: IntArray) -> bool:
    """Whether the compiled reader and writer match the bindings on random states (see the module notes)."""
    rng = np.random.default_rng(0)
    low, high = _sampling_box(space)
    handle = ob.State(space.space)
    state = handle()
    out = np.empty((1, space.dimension))
    for _ in range(SELF_TEST_STATES // 2):
        q = rng.uniform(low, high).reshape(1, -1)
        space.write_state(q[0], state)
        read_python_state(id(state), layout, out, 0)
        if not np.array_equal(out[0], space.to_array(state)):
            return False
        write_python_state(id(state), layout, q, 0)
        if not np.allclose(space.to_array(state), _wrapped(space, q[0]), rtol=0.0, atol=1e-12):
            return False
    si = ob.SpaceInformation(space.space)
    probe = _CallbackProbe(si, space, layout)
    si.setStateValidityChecker(probe)
    si.setup()
    si.probabilityOfValidState(SELF_TEST_STATES // 2)  # OMPL samples states and hands each to probe.isValid
    return probe.calls > 0 and probe.mismatches == 0


def _sampling_box(space: OmplSpace) -> tuple[Array, Array]:
    low, high = [], []
    for factor in space.topology:
        low += list(factor.low)
        high += list(factor.high)
        if isinstance(factor, SE2Block):
            low.append(-math.pi)
            high.append(math.pi)
    return np.array(low), np.array(high)


def _wrapped(space: OmplSpace, q: Array) -> Array:
    expected = np.array(q, dtype=float)
    column = 0
    for factor in space.topology:
        if isinstance(factor, SE2Block):
            expected[column + 2] = (expected[column + 2] + math.pi) % (2.0 * math.pi) - math.pi
        column += factor.dimension
    return expected
