"""Plan a built-in scenario: four disks swap corners through a narrow passage.

Run:  python examples/01_plan_builtin_scenario.py
Exit status 0 when the path is solved (which in motionlab means verified exactly).
"""

import sys

import numpy as np

from motionlab import PLANNERS, builtin_scenario, plan

scenario = builtin_scenario("narrow_passage")  # a Scenario: workspace, four disks, obstacles, start, goal
print("registered planners:", ", ".join(sorted(PLANNERS)))

# plan(problem, planner, time_limit [s], seed, shortcut, options, params).
# The first seeded plan of a process seeds OMPL; a second seeded plan here would raise SeedError
# (see examples/07_reproducible_seeds.py for seeded loops).
result = plan(scenario, "rrtconnect", time_limit=2.0, seed=7, shortcut=True, params={"range": 0.3})

# PlanResult: `solved` means the path passed motionlab's exact continuous edge checks.
print(f"planner: {result.planner}  scenario: {result.scenario}  seed: {result.seed}")
print(f"solved: {result.solved}  verified: {result.verified}  exact: {result.exact}")
print(f"path: {result.path.shape[0]} waypoints of dimension {result.path.shape[1]}")
print(f"length: {result.length:.3f} (before shortcut {result.raw_length:.3f})  clearance: {result.min_clearance:.4f}")
print(f"time to first solution: {result.time_to_first_solution_s:.3f} s  checks: {result.state_checks} states, {result.edge_checks} edges")

# Exit non-zero unless the verified path runs from the scenario's start to its goal.
ok = result.solved and np.allclose(result.path[0], scenario.start) and np.allclose(result.path[-1], scenario.goal)
sys.exit(0 if ok else 1)
