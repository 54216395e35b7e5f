"""Let C++ call an OMPL object built from Python without looking for Python overrides.

An OMPL class that Python can subclass is bound through a Boost.Python
wrapper. When Python constructs such an object (``ob.CompoundStateSpace()``,
``ob.GoalStates(si)``), every virtual call that C++ makes on it, such as the
hundreds of ``distance`` calls of one nearest-neighbour query, first runs
``get_override``: a Python attribute lookup on the object, made without the
GIL when it happens in OMPL's PRM solution thread. ``get_override`` looks
only when the wrapper's ``m_self`` (the owning ``PyObject*``, stored inside the
C++ object) is set. ``detach_python_overrides`` clears it, so C++ calls the
C++ implementation directly, at C++ speed and without touching Python.

Use it only on objects that are not subclassed in Python (their overrides are
exactly the C++ ones). The Python object still owns the C++ object, and calls
made from Python are unaffected.

The position of ``m_self`` depends on Boost.Python's memory layout. It is
looked for only inside objects that Python constructed (held by value, so
the search never leaves the wrapper object itself), and the first call
self-tests the trick: it builds a ``RealVectorStateSpace`` subclass
whose Python ``distance`` counts its calls, detaches it, and checks that
OMPL's C++ ``SpaceInformation.distance`` no longer reaches Python and returns
the C++ distance. If anything is off, detaching is skipped (logged once) and
planning stays correct, only slower.
"""

from __future__ import annotations

import ctypes
import functools
import logging

from motionlab.planning.ompl import ob

logger = logging.getLogger(__name__)

HOLDER_OFFSET = 40
"""Byte offset of ``instance_holder* objects`` in a Boost.Python instance."""
HELD_VALUE_OFFSET = 16
"""Byte offset of the held value in a value holder (a pointer holder keeps a pointer there)."""
SEARCH_BYTES = 1024
"""How far into the C++ object to look for ``m_self``; the wrappers measured here keep it within 400 bytes."""


@functools.cache
def _library_code() -> tuple[tuple[int, int], ...]:
    """Address ranges of the file-backed, non-writable mappings of this process (shared libraries' code and constants)."""
    ranges = []
    with open("/proc/self/maps") as maps:
        for line in maps:
            fields = line.split()
            if len(fields) >= 6 and fields[5].startswith("/") and "w" not in fields[1]:
                start, end = (int(part, 16) for part in fields[0].split("-"))
                ranges.append((start, end))
    return tuple(ranges)


def _holds_value(holder: int) -> bool:
    """Whether the holder keeps the C++ object inline: its first word is then a vtable in a library, not a heap pointer.

    Only objects that Python constructed are held by value; an object built
    by C++ and handed to Python (a subspace, say) is held through a pointer
    and has no ``m_self`` at all.
    """
    first_word = ctypes.c_void_p.from_address(holder + HELD_VALUE_OFFSET).value or 0
    return any(start <= first_word < end for start, end in _library_code())


def _self_slot(obj: object) -> int | None:
    """Address of the wrapper's ``m_self``: the first word of a Python-constructed C++ object equal to ``id(obj)``."""
    owner = id(obj)
    holder = ctypes.c_void_p.from_address(owner + HOLDER_OFFSET).value
    if not holder or not _holds_value(holder):
        return None
    base = holder + HELD_VALUE_OFFSET
    for offset in range(8, SEARCH_BYTES, 8):
        if ctypes.c_void_p.from_address(base + offset).value == owner:
            return base + offset
    return None


def _clear(obj: object) -> bool:
    slot = _self_slot(obj)
    if slot is None:
        return False
    ctypes.c_void_p.from_address(slot).value = None
    return True


class _CountingPlane(ob.RealVectorStateSpace):
    """A Python subclass whose ``distance`` override counts how often C++ reaches it."""

    def __init__(self) -> None:
        super().__init__(2)
        self.calls = 0

    def distance(self, a: ob.State, b: ob.State) -> float:
        self.calls += 1
        return -1.0


@functools.cache
def detaching_works() -> bool:
    """Whether clearing ``m_self`` stops C++ from calling Python overrides here (see the module notes)."""
    try:
        space = _CountingPlane()
        bounds = ob.RealVectorBounds(2)
        bounds.setLow(0.0)
        bounds.setHigh(1.0)
        space.setBounds(bounds)
        si = ob.SpaceInformation(space)
        a, b = ob.State(space), ob.State(space)
        a[0], a[1], b[0], b[1] = 0.0, 0.0, 0.3, 0.4
        through_python = si.distance(a(), b())
        if space.calls != 1 or through_python != -1.0 or not _clear(space):
            return False
        through_cpp = si.distance(a(), b())
        return space.calls == 1 and abs(through_cpp - 0.5) < 1e-12
    except Exception:  # noqa: BLE001 - any surprise means: do not use the trick
        logger.debug("detaching Python overrides failed its self-test", exc_info=True)
        return False


def detach_python_overrides(obj: object) -> bool:
    """Make C++ skip the Python-override lookup on ``obj``; returns whether it did.

    ``obj`` must be an OMPL object constructed from Python whose class is not
    subclassed in Python (a state space, a goal). Returns False, changing
    nothing, when the self-test fails or ``obj`` carries no wrapper.
    """
    if not detaching_works():
        return False
    return _clear(obj)
