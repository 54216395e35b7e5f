"""The course notebooks: stored without outputs (nbstripout would change nothing), and each runs top to bottom.

Each notebook is executed in a fresh kernel of this interpreter with nbclient, in the
``notebooks/`` directory; any cell error fails the test. A cell is bounded by
``CELL_TIMEOUT_S`` so a hanging notebook cannot stall the suite. Some labs are also run
with an input changed the way a student changes it (``STUDENT_CHANGES``), and their text
is checked against what they run.
"""

from __future__ import annotations

import copy
import re
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient
from nbstripout import strip_output

from motionlab.scenarios.traffic.simulation import HighwayOptions

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))
CELL_TIMEOUT_S = 240
LABS = (
    "01_gripper_cspace",
    "02_ddrive_cobstacles",
    "03_ddrive_grid_search",
    "04_four_disk_planning",
    "05_primitives_traffic",
    "06_bug_algorithms",
    "07_cobstacles",
)


def test_one_notebook_per_lab():
    assert [path.stem for path in NOTEBOOKS] == list(LABS)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_stored_without_outputs(path: Path):
    notebook = nbformat.read(path, as_version=4)
    nbformat.validate(notebook)
    stripped = strip_output(copy.deepcopy(notebook), keep_output=False, keep_count=False, keep_id=True)
    assert stripped == notebook, f"{path.name} has outputs or execution counts: run nbstripout on it"
    assert all(cell.source.strip() for cell in notebook.cells)


def _execute_and_check(notebook: nbformat.NotebookNode, path: Path) -> list[nbformat.NotebookNode]:
    """Run ``notebook`` (read from ``path``) in a fresh kernel; check every code cell ran, none failed, and a
    figure and a viewer were shown. Returns the code cells with their outputs."""
    client = NotebookClient(
        notebook, timeout=CELL_TIMEOUT_S, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}
    )
    client.execute()  # raises CellExecutionError, naming the cell, on any error
    code = [cell for cell in notebook.cells if cell.cell_type == "code"]
    assert all(cell.execution_count for cell in code)
    assert not any(output.output_type == "error" for cell in code for output in cell.outputs)
    shown = {kind for cell in code for output in cell.outputs for kind in output.get("data", {})}
    assert {"image/png", "text/html"} <= shown, f"{path.name} shows no figure or no viewer: {shown}"
    return code


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_runs_top_to_bottom(path: Path):
    _execute_and_check(nbformat.read(path, as_version=4), path)


STUDENT_CHANGES = {
    # The second query asks for configurations on opposite sides of the posts: not connected, so there is no
    # path to start the viewer's robot on (the cell took the path's first cell and failed).
    "01_gripper_cspace": (
        "together = connect_configurations(env, grid, (0.0, 1.0, 0.5), (0.0, -1.0, 0.5))",
        "together = connect_configurations(env, grid, (0.0, 1.0, 0.5), (math.pi, 1.0, 0.5))",
        "q2 = 1 to q2 = -1: False",
    ),
    # An obstacle the bar never reaches: the C-obstacle is empty (the viewer refused an empty cloud).
    "07_cobstacles": (
        'pr_obstacles = [examples.parse_polygon(p, "obstacle") for p in examples.PR_OBSTACLES]',
        'pr_obstacles = [examples.parse_polygon("30,30 34,30 34,33", "obstacle")]',
        "0.0 % of the (x, theta) grid collides",  # closed form: the bar (10 long, joint on y = 0) stays below y = 10
    ),
}


@pytest.mark.parametrize("lab", sorted(STUDENT_CHANGES))
def test_runs_with_a_students_changed_input(lab: str):
    """A lab still runs top to bottom when a student changes an input the way its text invites."""
    path = NOTEBOOKS[LABS.index(lab)]
    notebook = nbformat.read(path, as_version=4)
    old, new, printed = STUDENT_CHANGES[lab]
    changed = [cell for cell in notebook.cells if old in cell.source]
    assert len(changed) == 1, f"{lab}: the cell to change is gone"
    changed[0].source = changed[0].source.replace(old, new)
    code = _execute_and_check(notebook, path)
    assert printed in "".join(output.get("text", "") for cell in code for output in cell.outputs)


def test_the_traffic_lab_describes_the_highway_it_simulates():
    notebook = nbformat.read(NOTEBOOKS[LABS.index("05_primitives_traffic")], as_version=4)
    text = "\n".join(cell.source for cell in notebook.cells if cell.cell_type == "markdown")
    code = "\n".join(cell.source for cell in notebook.cells if cell.cell_type == "code")
    assert "simulate_traffic(" in code and "options=" not in code  # the lab runs the default highway
    assert [int(n) for n in re.findall(r"(\d+)-lane highway", text)] == [HighwayOptions().lanes]
