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
from motionlab.scenarios.problems.input_file import input_text
from motionlab.scenarios.problems.toml_format import scenario_from_dict, scenario_to_dict


def scenario_to_json(scenario: Scenario) -> str:
    """Canonical JSON text of a disk-fleet scenario (sorted keys, exact floats); ``InputError`` for another robot."""
    try:
        return json.dumps(scenario_to_dict(scenario), sort_keys=True)
    except TypeError:
        raise InputError(f"scenario '{scenario.name}': only disk-fleet scenarios can be benchmarked, got a {type(scenario.robot).__name__} robot") from None


def scenario_from_json(text: str) -> Scenario:
    """Rebuild (and re-validate) a scenario written by ``scenario_to_json``.

    Raises
    ------
    InputError
        Naming ``text`` if it is not a string of JSON (or nests too deeply to parse), else naming the field
        of the scenario that is wrong (``scenario_from_dict``; ``data`` if the JSON is not an object).
    """
    try:
        data = json.loads(input_text(text, "JSON scenario"))
    except json.JSONDecodeError as error:
        raise InputError(f"text: expected a JSON scenario, got malformed JSON ({error.msg} at line {error.lineno}, column {error.colno})") from None
    except RecursionError:
        raise InputError("text: expected a JSON scenario, got arrays or objects nested too deeply to parse") from None
    return scenario_from_dict(data, default_name="scenario")
