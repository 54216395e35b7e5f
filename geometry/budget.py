"""Refuse work and memory that will not fit, before starting: the one guard every command goes through.

Each computation whose size comes from user input has a cost function next
to it that estimates, from its arguments alone, its peak memory and its work
(``Cost``): runs x budget for a benchmark, vehicles x steps for traffic, cells
for every grid, edge pairs for polygons. The constants behind them were
measured on small inputs (tracemalloc and wall time) and are rounded up, so
an estimate is an upper bound for typical inputs, not a prediction.

``require_affordable`` checks the costs of one command against two limits
and raises one ``InputError`` naming the option or field that sets the size,
the estimate and the limit:

- memory: the RAM available now (``psutil``); nothing overrides it, since a
  machine that swaps or kills processes helps nobody;
- work: ``WORK_LIMIT_S`` of single-core computation; ``force=True`` (the
  CLI's ``--force``) lifts it for a user who means it.

Library functions that allocate a grid also call ``require_memory`` on their
own cost, so a caller of the library cannot exhaust memory either.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import psutil

from motionlab.geometry.errors import InputError

WORK_LIMIT_S = 3600.0
"""Largest estimated work (single-core seconds) run without ``force``: an hour of one core. Longer
runs are fine when meant (``--force``), but nobody should get one by a typo."""


@dataclass(frozen=True)
class Cost:
    """The estimated cost of one piece of a command.

    Attributes
    ----------
    field
        The user-facing option or file field whose value sets the size (``--seeds``, ``--counts``).
    what
        The size in words, e.g. ``"a 1000 x 1000 x 1000 grid"``, ``"2,000,000 runs"``.
    memory_bytes
        Estimated peak memory, bytes.
    work_s
        Estimated computation, single-core seconds.
    """

    field: str
    what: str
    memory_bytes: float
    work_s: float


def _bytes(size: float) -> str:
    for unit, scale in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20)):
        if size >= scale:
            return f"{size / scale:,.1f} {unit}"
    return f"{size / 2**10:,.1f} KiB"


_DURATION_UNITS = (("years", 365.25 * 86400, 365.25 * 86400), ("days", 86400, 2 * 86400), ("h", 3600, 3600), ("min", 60, 60))
"""(unit, seconds per unit, from how many seconds on it is used): a day reads as 24 h, two as 2 days."""


def _duration(seconds: float) -> str:
    for unit, length, threshold in _DURATION_UNITS:
        if seconds >= threshold:
            return f"{seconds / length:,.1f} {unit}"
    return f"{seconds:,.1f} s"


def available_memory() -> int:
    """Bytes of RAM available to a new allocation now (``psutil.virtual_memory().available``)."""
    return int(psutil.virtual_memory().available)


def require_memory(cost: Cost) -> None:
    """Raise unless ``cost.memory_bytes`` fits in the RAM available now.

    Raises
    ------
    InputError
        ``"<field>: <what> needs ~X of memory, more than the Y available"``.
    """
    available = available_memory()
    if cost.memory_bytes > available:
        raise InputError(
            f"{cost.what} needs ~{_bytes(cost.memory_bytes)} of memory, more than the {_bytes(available)} available",
            field=cost.field,
        )


def require_affordable(costs: Sequence[Cost], force: bool = False) -> None:
    """Refuse a command whose pieces together need more memory than is available, or more work than the limit.

    Parameters
    ----------
    costs
        The command's pieces; memory and work add up. The error names the
        piece that contributes most.
    force
        Lift the work limit (never the memory one).

    Raises
    ------
    InputError
        Naming the dominant piece's field, its estimate, the total and the limit.
    """
    if not costs:
        return
    memory = sum(c.memory_bytes for c in costs)
    available = available_memory()
    if memory > available:
        top, total = _dominant(costs, memory, lambda c: c.memory_bytes, _bytes)
        raise InputError(
            f"{top.what} needs ~{_bytes(top.memory_bytes)} of memory{total}, "
            f"more than the {_bytes(available)} available; --force does not lift this",
            field=top.field,
        )
    work = sum(c.work_s for c in costs)
    if work > WORK_LIMIT_S and not force:
        top, total = _dominant(costs, work, lambda c: c.work_s, _duration)
        raise InputError(
            f"{top.what} is ~{_duration(top.work_s)} of computation{total}, "
            f"over the limit of {_duration(WORK_LIMIT_S)} of one core; pass --force to run it anyway",
            field=top.field,
        )


def _dominant(costs: Sequence[Cost], total: float, amount: Callable[[Cost], float], text: Callable[[float], str]) -> tuple[Cost, str]:
    """The piece with the largest ``amount``, and `` (~total in all)`` when the others add to it."""
    top = max(costs, key=amount)
    return top, f" (~{text(total)} in all)" if total > 1.01 * amount(top) else ""


def cells_text(counts: Sequence[int], noun: str = "grid") -> str:
    """``"a 1,000 x 1,000 x 1,000 grid"`` for the axis counts of a grid (or of another ``noun``)."""
    return "a " + " x ".join(f"{int(n):,}" for n in counts) + f" {noun}"


def require_grid_fits(cells: int, bytes_per_cell: float, field: str, what: str | None = None) -> None:
    """``require_memory`` for a grid of ``cells`` cells of ``bytes_per_cell`` bytes each (measured peak per cell)."""
    require_memory(Cost(field, what or f"a grid of {int(cells):,} cells", float(cells) * bytes_per_cell, 0.0))
