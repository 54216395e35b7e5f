"""Imported once by the local pool's fork server: warm what every forked worker inherits.

A fresh interpreter spends about 0.4 s importing OMPL, fcl and numba and
another 0.3-0.6 s loading the cached numba kernels. Doing both once in the
fork server, before any OMPL random generator exists, leaves each forked
worker ready to seed OMPL and plan within milliseconds. ``gc.freeze`` moves
the imported objects out of the collector's reach, so a worker's garbage
collections do not write to (and copy) the pages it shares with the server.
"""

import gc

from motionlab.scenarios.benchmark.worker import warm_up

warm_up()
gc.freeze()
