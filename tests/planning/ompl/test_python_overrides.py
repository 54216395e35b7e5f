"""Detaching Python overrides: C++ stops calling into Python, and computes the same values.

Oracle: a Python subclass that counts the calls C++ makes to its override,
and the closed-form distance of the states.
"""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.planning.cspace.topology import RealVectorBlock
from motionlab.planning.ompl import ob
from motionlab.planning.ompl.python_overrides import detach_python_overrides, detaching_works
from motionlab.planning.ompl.spaces import OmplSpace


class CountingPlane(ob.RealVectorStateSpace):
    def __init__(self) -> None:
        super().__init__(2)
        self.calls = 0
        bounds = ob.RealVectorBounds(2)
        bounds.setLow(0.0)
        bounds.setHigh(10.0)
        self.setBounds(bounds)

    def distance(self, a: ob.State, b: ob.State) -> float:
        self.calls += 1
        return 123.0


def test_the_self_test_passes_on_this_build() -> None:
    assert detaching_works()


def test_after_detaching_cpp_calls_the_cpp_distance_not_the_python_override() -> None:
    space = CountingPlane()
    si = ob.SpaceInformation(space)
    a, b = ob.State(space), ob.State(space)
    a[0], a[1], b[0], b[1] = 1.0, 2.0, 4.0, 6.0
    assert si.distance(a(), b()) == 123.0 and space.calls == 1
    assert detach_python_overrides(space)
    assert si.distance(a(), b()) == 5.0 and space.calls == 1


def test_a_detached_compound_space_measures_exactly_as_before() -> None:
    topology = tuple(RealVectorBlock((0.0, 0.0), (1.0, 1.0), f"disk{k}") for k in range(3))
    space = OmplSpace(topology)  # detached on construction
    si = ob.SpaceInformation(space.space)
    rng = np.random.default_rng(0)
    a, b = ob.State(space.space), ob.State(space.space)
    for _ in range(20):
        qa, qb = rng.uniform(0.0, 1.0, 6), rng.uniform(0.0, 1.0, 6)
        space.write_state(qa, a())
        space.write_state(qb, b())
        expected = np.linalg.norm((qa - qb).reshape(3, 2), axis=1).sum()
        assert si.distance(a(), b()) == pytest.approx(expected, abs=1e-12)


def test_objects_without_a_python_wrapper_are_left_alone() -> None:
    plane = ob.SE2StateSpace().getSubspace(0)  # built by OMPL's C++ code
    assert not detach_python_overrides(plane)
