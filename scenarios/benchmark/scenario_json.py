"""A scenario as canonical JSON text in the scenario-file data model, and back.

Runs carry their scenario as text so any worker process (local or on a Dask
cluster) can rebuild it, and so the run key hashes the problem itself. The
data model is the one ``scenarios.scenario_file`` parses (workspace, robot
table, obstacle tables), written with exact float reprs, so
``scenario_from_dict`` rebuilds and re-validates it.
"""

from __future__ import annotations

import json
from typing import Any

from geometry.shapes import Disk, OrientedBox, Rectangle, Shape
from planning.problem import Scenario
from robots.disk_fleet import DiskFleet
from scenarios.scenario_file import scenario_from_dict


def _obstacle(name: str, shape: Shape) -> dict[str, Any]:
    if isinstance(shape, Disk):
        return {"name": name, "circle": [shape.pose.x, shape.pose.y, shape.radius]}
    if isinstance(shape, Rectangle):
        return {"name": name, "rect": [shape.xmin, shape.ymin, shape.xmax, shape.ymax]}
    if isinstance(shape, OrientedBox):
        return {"name": name, "box": [shape.pose.x, shape.pose.y, shape.half_x, shape.half_y, shape.pose.theta]}
    return {"name": name, "polygon": shape.vertices().tolist()}


def scenario_to_json(scenario: Scenario) -> str:
    """Canonical JSON text of a disk-fleet scenario (sorted keys, exact floats)."""
    if not isinstance(scenario.robot, DiskFleet):
        raise TypeError(f"scenario '{scenario.name}': only disk-fleet scenarios can be benchmarked")
    n = scenario.robot.count
    ws = scenario.workspace
    data = {
        "name": scenario.name,
        "workspace": [ws.xmin, ws.ymin, ws.xmax, ws.ymax],
        "robot": {
            "kind": "disks",
            "radii": scenario.robot.radii.tolist(),
            "start": scenario.start.reshape(n, 2).tolist(),
            "goal": scenario.goal.reshape(n, 2).tolist(),
        },
        "obstacles": [_obstacle(name, shape) for name, shape in zip(scenario.obstacle_names, scenario.obstacles)],
    }
    return json.dumps(data, sort_keys=True)


def scenario_from_json(text: str) -> Scenario:
    """Rebuild (and re-validate) a scenario written by ``scenario_to_json``."""
    data = json.loads(text)
    return scenario_from_dict(data, default_name=str(data.get("name", "scenario")))
