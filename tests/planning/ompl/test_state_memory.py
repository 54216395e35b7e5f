"""Compiled state access agrees with OMPL's Python bindings, and refuses itself when it would not.

Oracle: the bindings' own indexing (``OmplSpace.to_array`` / ``write_state``),
on states made from Python and on states that OMPL hands to a callback.
"""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.planning.cspace.topology import RealVectorBlock, SE2Block
from motionlab.planning.ompl import ob
from motionlab.planning.ompl.spaces import OmplSpace
from motionlab.planning.ompl.state_memory import (
    VECTOR_COMPONENT,
    StateMemory,
    _agrees_with_bindings,
    layout_of,
    read_python_state,
)

TOPOLOGIES = {
    "four planes": tuple(RealVectorBlock((0.1, 0.1), (0.9, 0.9), f"disk{k}") for k in range(4)),
    "se2": (SE2Block((0.0, 0.0), (5.0, 3.0)),),
    "r3": (RealVectorBlock((-1.0, -2.0, -3.0), (1.0, 2.0, 3.0)),),
    "one plane": (RealVectorBlock((0.0, 0.0), (1.0, 1.0)),),
    "se2 and r3": (SE2Block((0.0, 0.0), (5.0, 3.0)), RealVectorBlock((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))),
}


@pytest.mark.parametrize("name", sorted(TOPOLOGIES))
def test_fast_reads_and_writes_match_the_bindings(name: str) -> None:
    space = OmplSpace(TOPOLOGIES[name])
    memory = StateMemory.for_space(space)
    assert memory.fast
    rng = np.random.default_rng(3)
    handle = ob.State(space.space)
    state = handle()
    for _ in range(50):
        q = rng.uniform(-4.0, 4.0, space.dimension)
        space.write_state(q, state)
        np.testing.assert_array_equal(memory.to_array(state), space.to_array(state))
        memory.write(q, state)
        np.testing.assert_array_equal(space.to_array(state), memory.to_array(state))


class _Recorder(ob.StateValidityChecker):
    def __init__(self, si: ob.SpaceInformation, space: OmplSpace, memory: StateMemory) -> None:
        super().__init__(si)
        self.space, self.memory, self.pairs = space, memory, []

    def isValid(self, state: ob.State) -> bool:  # noqa: N802
        self.pairs.append((self.memory.to_array(state), self.space.to_array(state)))
        return True


@pytest.mark.parametrize("name", sorted(TOPOLOGIES))
def test_states_handed_to_a_callback_read_the_same_as_through_the_bindings(name: str) -> None:
    space = OmplSpace(TOPOLOGIES[name])
    memory = StateMemory.for_space(space)
    si = ob.SpaceInformation(space.space)
    recorder = _Recorder(si, space, memory)
    si.setStateValidityChecker(recorder)
    si.setup()
    si.probabilityOfValidState(200)
    assert len(recorder.pairs) == 200
    for fast, slow in recorder.pairs:
        np.testing.assert_array_equal(fast, slow)


def test_se2_headings_are_wrapped_on_write_like_the_bindings() -> None:
    space = OmplSpace(TOPOLOGIES["se2"])
    memory = StateMemory.for_space(space)
    handle = ob.State(space.space)
    memory.write(np.array([1.0, 2.0, 3.5 * np.pi]), handle())
    x, y, theta = space.to_array(handle())
    assert (x, y) == (1.0, 2.0) and theta == pytest.approx(-0.5 * np.pi)


def test_a_wrong_layout_fails_the_self_test_so_the_bindings_are_used() -> None:
    """The fallback: a layout that reads the wrong memory must be caught, not trusted."""
    space = OmplSpace(TOPOLOGIES["four planes"])
    layout = layout_of(space).copy()
    assert _agrees_with_bindings(space, layout)
    layout[[0, 1], 0] = layout[[1, 0], 0]  # swap which component two factors read
    assert layout[0, 1] == VECTOR_COMPONENT
    assert not _agrees_with_bindings(space, layout)
    slow = StateMemory(space, layout, fast=False)
    handle = ob.State(space.space)
    q = np.arange(8, dtype=float) / 10.0
    slow.write(q, handle())
    np.testing.assert_array_equal(slow.to_array(handle()), q)
    held = handle()  # keep the object alive while its address is read
    out = np.empty((1, 8))
    read_python_state(id(held), layout, out, 0)
    assert not np.array_equal(out[0], q)  # the wrong layout really misreads
