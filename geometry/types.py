"""Type aliases shared by every layer: arrays and the progress callback."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
"""A float64 array: points, configurations, poses, grids (units as each function says)."""

IntArray = NDArray[np.int64]
"""An int64 array: indices, counts, labels."""

BoolArray = NDArray[np.bool_]
"""A bool array: masks and occupancy grids."""

ProgressCallback = Callable[[int, int], None]
"""Called as ``progress(done, total)`` after each unit of long work (a grid slice, a step, a frame).

Library functions take one as an optional ``progress`` argument and never draw anything
themselves; the CLI passes one that draws a bar on stderr.
"""
