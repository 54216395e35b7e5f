"""The benchmark's own failure, apart from bad input and bugs.

A light module (standard library only), so the command line can tell this
failure from bad input without importing the benchmark's machinery.
"""

from __future__ import annotations


class RunsLost(OSError):
    """Runs that could not finish for a reason outside the input and the code: a lost Dask scheduler or worker,
    a planning process that died (killed, out of memory).

    The records yielded before stay valid and stored; the lost runs are not recorded, so a rerun into the
    same output directory does them. The command line reports it in one line with its own exit status
    (``conventions.RUNS_LOST``).
    """
