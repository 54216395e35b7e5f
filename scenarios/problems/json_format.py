"""A scenario as canonical JSON text in the scenario-file data model, and back.

Runs carry their scenario as text so any worker process (local or on a Dask
cluster) can rebuild it, and so the run key hashes the problem itself. The
data model is the one ``motionlab.scenarios.problems.toml_format`` parses (workspace, robot
table, obstacle tables), written with exact float reprs, so
``scenario_from_dict`` rebuilds and re-validates it.
"""

from __future__ import annotations

import json

from motionlab.geometry.errors import InputError
from motionlab.planning.problem import Scenario
from motionlab.scenarios.problems.toml_format import scenario_from_dict, scenario_to_dict


def scenario_to_json(scenario: Scenario) -> str:
    """Canonical JSON text of a disk-fleet scenario (sorted keys, exact floats); ``InputError`` for another robot."""
    try:
        return json.dumps(scenario_to_dict(scenario), sort_keys=True)
    except TypeError:
        raise InputError(f"scenario '{scenario.name}': only disk-fleet scenarios can be benchmarked, got a {type(scenario.robot).__name__} robot") from None


def scenario_from_json(text: str) -> Scenario:
    """Rebuild (and re-validate) a scenario written by ``scenario_to_json``."""
    data = json.loads(text)
    return scenario_from_dict(data, default_name=str(data.get("name", "scenario")))
