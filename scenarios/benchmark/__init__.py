"""The planner comparison benchmark behind ``motionlab bench``.

Modules, one job each: ``runs`` (what to run and its stable key), ``worker``
(one seeded plan in a fresh process), ``executors`` (local warm process pool
or Dask), ``store`` (results.csv / results.jsonl, resumable), ``stats``
(Wilson intervals, quartiles), ``ompl_log`` and ``arena_db`` (OMPL benchmark
log files and the Planner Arena database), ``report`` and ``plots``
(report.md and PNGs), ``scaling`` (the N-disk study) and ``sweep`` (running a
list of runs through an executor into a store).
"""
