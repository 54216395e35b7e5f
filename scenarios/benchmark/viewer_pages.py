"""Viewer pages: the best (shortest successful) path of each scenario as a static meshcat HTML page."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from motionlab.scenarios.problems.json_format import scenario_from_json
from motionlab.scenarios.benchmark.file_names import file_stem
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.disks.scene import add_scenario, animate_disk_path
from motionlab.scenarios.viewer.scene import Viewer


def best_records(records: Sequence[RunRecord]) -> dict[str, RunRecord]:
    """Scenario name -> its shortest exact successful run (scenarios without one are left out)."""
    best: dict[str, RunRecord] = {}
    for record in records:
        if record.solved and record.exact and (record.scenario not in best or record.length < best[record.scenario].length):
            best[record.scenario] = record
    return best


def page_name(scenario: str) -> str:
    """The file name of ``scenario``'s best-path page: ``best_<scenario>.html`` (``file_stem``)."""
    return f"best_{file_stem(scenario)}.html"


def write_best_paths(records: Sequence[RunRecord], directory: Path) -> dict[str, Path]:
    """Write ``best_<scenario>.html`` per scenario with a solution; returns scenario -> page.

    Each record carries the exact problem instance of its run (``scenario_json``).
    """
    pages = {}
    for scenario_name, record in best_records(records).items():
        scenario = scenario_from_json(record.scenario_json)
        viewer = Viewer(title=f"{scenario_name}: {record.config}, seed {record.seed}, length {record.length:.3f}")
        add_scenario(viewer, scenario)
        animate_disk_path(viewer, scenario, np.array(record.path))
        pages[scenario_name] = viewer.save_html(directory / page_name(scenario_name))
    return pages
