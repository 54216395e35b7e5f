"""Refuse a grid that cannot fit in memory before allocating it.

Every grid builder (C-space grids, C-obstacle grids, the SE(2) lattice)
estimates its peak memory as ``cells * bytes_per_cell`` and calls
``require_grid_fits`` first, so an oversized request is one clear error
instead of a ``MemoryError`` traceback or the machine swapping.
"""

from __future__ import annotations

import psutil

from motionlab.geometry.errors import InputError


def require_grid_fits(cells: int, bytes_per_cell: int, field: str) -> None:
    """Raise unless ``cells * bytes_per_cell`` bytes fit in the RAM available now.

    Parameters
    ----------
    cells : int
        Number of grid cells (configurations).
    bytes_per_cell : int
        Measured peak memory per cell of the caller's computation, bytes.
    field : str
        The user-facing option that sets the grid size, named in the error.

    Raises
    ------
    InputError
        "<field>: a grid of N cells needs ~X GiB, more than the Y GiB available".
    """
    need = int(cells) * int(bytes_per_cell)
    available = psutil.virtual_memory().available
    if need > available:
        raise InputError(
            f"{field}: a grid of {int(cells):,} cells needs ~{need / 2**30:.1f} GiB, "
            f"more than the {available / 2**30:.1f} GiB available"
        )
