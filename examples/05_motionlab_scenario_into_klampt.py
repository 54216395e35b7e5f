"""A motionlab scenario planned by Klampt: to_klampt for Klampt's own MotionPlan, klampt_solve for a PlanResult.

to_klampt(cspace, rng) returns a klampt CSpace whose feasible/visible are motionlab's compiled
exact checks. klampt_solve(cspace, start, goal, planner, time_limit, seed) runs one of Klampt's
planners (KLAMPT_PLANNERS) under motionlab's budget and verifies the path exactly.
"""

import sys

import numpy as np
from klampt.plan.cspace import MotionPlan

from motionlab import builtin_scenario
from motionlab.planning.interop.klampt import KLAMPT_PLANNERS, klampt_solve, to_klampt
from motionlab.scenarios.problems.plan import scenario_cspace

scenario = builtin_scenario("narrow_passage")
cspace = scenario_cspace(scenario)  # the C-space plan() would use: compiled exact disk checks

# 1. Klampt's own API on motionlab's checks.
space = to_klampt(cspace, np.random.default_rng(4))
MotionPlan.setOptions(type="rrt", bidirectional=1, shortcut=0, restart=0)  # Klampt's global options
motion_plan = MotionPlan(space)
try:
    motion_plan.setEndpoints(scenario.start.tolist(), scenario.goal.tolist())
    path = None
    for _ in range(2000):  # planMore in chunks until a path appears (getPath() is None until then)
        motion_plan.planMore(20)
        path = motion_plan.getPath()
        if path:
            break
finally:
    motion_plan.close()
    space.close()
path = np.asarray(path or [])
edges_ok = len(path) > 1 and all(cspace.is_motion_valid(a, b) for a, b in zip(path[:-1], path[1:]))
print(f"MotionPlan rrt: waypoints: {len(path)}  exact edge check: {edges_ok}  edge checks: {space.counts.edge_checks}")

# 2. The same, as a measured, verified PlanResult.
print("Klampt planners:", ", ".join(KLAMPT_PLANNERS))
result = klampt_solve(cspace, scenario.start, scenario.goal, "klampt:prm", time_limit=2.0, seed=4, name=scenario.name)
print(f"{result.planner}: solved: {result.solved}  verified: {result.verified}  length: {result.length:.3f}")
sys.exit(0 if edges_ok and result.solved else 1)
