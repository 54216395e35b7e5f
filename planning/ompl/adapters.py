"""Thin adapters at the OMPL boundary. They delegate to a ``CSpace`` and hold no geometry.

Each converts OMPL states with the ``OmplSpace`` built from the C-space's topology.

Exceptions raised inside a callback are caught here, because letting them
cross into OMPL's C++ frames would abort the process or be reported as an
invalid state. The first one is kept in a ``CallbackErrorTrap``, the planner's
termination condition fires, and ``plan`` re-raises it in the caller.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from motionlab.planning.ompl import ob
from motionlab.planning.cspace.protocol import CSpace
from motionlab.planning.ompl.spaces import OmplSpace


@dataclass
class CheckCounters:
    """How many configurations and edges were checked during one planning call."""

    state_checks: int = 0
    edge_checks: int = 0
    sampled_states: int = 0


@dataclass
class CallbackErrorTrap:
    """Holds the first exception raised inside an OMPL callback."""

    error: BaseException | None = field(default=None)

    def record(self, error: BaseException) -> None:
        if self.error is None:
            self.error = error

    @property
    def tripped(self) -> bool:
        return self.error is not None

    def reraise(self) -> None:
        """Raise the recorded exception, if any, in the caller's frame."""
        if self.error is not None:
            raise self.error


class CSpaceValidityChecker(ob.StateValidityChecker):
    """``isValid`` delegates to ``CSpace.is_valid``."""

    def __init__(self, si: ob.SpaceInformation, cspace: CSpace, space: OmplSpace, counters: CheckCounters, trap: CallbackErrorTrap) -> None:
        super().__init__(si)
        self._cspace, self._space, self._counters, self._trap = cspace, space, counters, trap

    def isValid(self, state: ob.State) -> bool:  # noqa: N802 (OMPL's name)
        if self._trap.tripped:
            return False
        try:
            self._counters.state_checks += 1
            return self._cspace.is_valid(self._space.to_array(state))
        except BaseException as error:  # noqa: BLE001 - must not cross into C++
            self._trap.record(error)
            return False


class ExactMotionValidator(ob.MotionValidator):
    """``checkMotion`` delegates to ``CSpace.is_motion_valid``: one exact check per edge."""

    def __init__(self, si: ob.SpaceInformation, cspace: CSpace, space: OmplSpace, counters: CheckCounters, trap: CallbackErrorTrap) -> None:
        super().__init__(si)
        self._cspace, self._space, self._counters, self._trap = cspace, space, counters, trap

    def checkMotion(self, s1: ob.State, s2: ob.State, last_valid: object = None) -> bool:  # noqa: N802
        if self._trap.tripped:
            return False
        try:
            self._counters.edge_checks += 1
            valid = self._cspace.is_motion_valid(self._space.to_array(s1), self._space.to_array(s2))
            if not valid and last_valid is not None:
                # Conservative answer for OMPL's (state, fraction) out-parameter: s1 is valid.
                if last_valid.first is not None:
                    self._space.write_state(self._space.to_array(s1), last_valid.first)
                last_valid.second = 0.0
            return valid
        except BaseException as error:  # noqa: BLE001 - must not cross into C++
            self._trap.record(error)
            return False


class FreeSpaceSampler(ob.StateSampler):
    """Draws collision-free states in batches from ``CSpace.sample_free``; randomness from a seeded Generator.

    OMPL's default sampler draws uniformly in the bounds. In a cluttered C-space
    most such draws collide, which starves planners that add unchecked samples
    to their roadmap (LazyPRM*). This sampler hands out free states from a
    batch buffer. If the free space is so small that a whole batch comes back
    empty a few times in a row, it hands out a uniform draw instead, which the
    planner then checks as usual.
    """

    def __init__(
        self,
        state_space: ob.StateSpace,
        cspace: CSpace,
        space: OmplSpace,
        rng: np.random.Generator,
        counters: CheckCounters,
        trap: CallbackErrorTrap,
        batch: int = 256,
    ) -> None:
        super().__init__(state_space)
        self._cspace, self._space, self._rng, self._counters, self._trap = cspace, space, rng, counters, trap
        self._batch = batch
        self._buffer: list[np.ndarray] = []

    def _next_free(self) -> np.ndarray:
        for _ in range(4):
            if self._buffer:
                break
            self._counters.sampled_states += self._batch
            self._buffer.extend(self._cspace.sample_free(self._rng, self._batch))
        if self._buffer:
            return self._buffer.pop()
        return self._rng.uniform(self._cspace.low, self._cspace.high)

    def _guarded(self, state: ob.State, draw: Callable[[], np.ndarray]) -> None:
        if self._trap.tripped:
            return
        try:
            self._space.write_state(draw(), state)
        except BaseException as error:  # noqa: BLE001 - must not cross into C++
            self._trap.record(error)

    def sampleUniform(self, state: ob.State) -> None:  # noqa: N802
        self._guarded(state, self._next_free)

    def sampleUniformNear(self, state: ob.State, near: ob.State, distance: float) -> None:  # noqa: N802
        def draw() -> np.ndarray:
            centre = self._space.to_array(near)
            return np.clip(centre + self._rng.uniform(-distance, distance, size=centre.shape), self._cspace.low, self._cspace.high)

        self._guarded(state, draw)

    def sampleGaussian(self, state: ob.State, mean: ob.State, std_dev: float) -> None:  # noqa: N802
        def draw() -> np.ndarray:
            centre = self._space.to_array(mean)
            return np.clip(centre + self._rng.normal(0.0, std_dev, size=centre.shape), self._cspace.low, self._cspace.high)

        self._guarded(state, draw)
