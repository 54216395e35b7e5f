"""Your own planner in Python, on motionlab's hooks, registered by name like OMPL's.

register_planner(name, factory): factory(si) returns an OMPL planner or any object with
solve(problem) -> (k, d) path or None. `problem` (PlanningProblem) hands it the counted
is_valid / is_motion_valid, sample, distance, interpolate, is_goal, a seeded rng and done().
Its path is verified exactly and measured like any OMPL planner's.
"""

import sys

import numpy as np

from motionlab import PlanOptions, builtin_scenario, plan, register_planner
from motionlab.planning.ompl import og  # the safe handle on raw OMPL (ob, og, ou)


class TinyRRT:
    """RRT (LaValle 1998) with a goal bias, in 20 lines."""

    def __init__(self, step=0.3, goal_bias=0.2):
        self.step, self.goal_bias = step, goal_bias

    def solve(self, problem):
        nodes, parents, goal = [problem.start], [-1], problem.goals[0]
        while not problem.done():
            target = goal if problem.rng.random() < self.goal_bias else problem.sample()
            near = min(range(len(nodes)), key=lambda i: problem.distance(nodes[i], target))
            gap = problem.distance(nodes[near], target)
            new = target if gap <= self.step else problem.interpolate(nodes[near], target, self.step / gap)
            if not problem.is_motion_valid(nodes[near], new):
                continue
            nodes.append(new)
            parents.append(near)
            if problem.is_goal(new):
                path, i = [], len(nodes) - 1
                while i >= 0:
                    path, i = [nodes[i], *path], parents[i]
                return np.array(path)
        return None


register_planner("tiny_rrt", lambda si: TinyRRT(), citation="LaValle 1998")
register_planner("short_rrt", lambda si: og.RRT(si))  # an OMPL factory: takes params like built-ins

scenario = builtin_scenario("empty")  # four disks swapping corners, 8-D C-space
ok = True
for i, (name, params) in enumerate([("tiny_rrt", None), ("short_rrt", {"range": 0.2})]):
    # A check budget, not the clock, ends each run: the same result on a busy machine as on an idle one.
    result = plan(scenario, name, time_limit=30.0, seed=11 if i == 0 else None, params=params, options=PlanOptions(iterations=50_000))
    print(f"{name}: solved: {result.solved}  verified: {result.verified}  length: {result.length:.3f}  "
          f"edge checks: {result.edge_checks}  params: {result.params or '-'}")
    ok = ok and result.solved and np.allclose(result.path[[0, -1]], [scenario.start, scenario.goal])
sys.exit(0 if ok else 1)
