"""Array type aliases shared by every layer."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
"""A float64 array: points, configurations, poses, grids (units as each function says)."""

IntArray = NDArray[np.int64]
"""An int64 array: indices, counts, labels."""

BoolArray = NDArray[np.bool_]
"""A bool array: masks and occupancy grids."""
