"""The course notebooks: stored without outputs (nbstripout would change nothing), and each runs top to bottom.

Each notebook is executed in a fresh kernel of this interpreter with nbclient, in the
``notebooks/`` directory; any cell error fails the test. A cell is bounded by
``CELL_TIMEOUT_S`` so a hanging notebook cannot stall the suite.
"""

from __future__ import annotations

import copy
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient
from nbstripout import strip_output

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


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_runs_top_to_bottom(path: Path):
    notebook = nbformat.read(path, as_version=4)
    client = NotebookClient(
        notebook, timeout=CELL_TIMEOUT_S, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}
    )
    client.execute()  # raises CellExecutionError, naming the cell, on any error
    code = [cell for cell in notebook.cells if cell.cell_type == "code"]
    assert all(cell.execution_count for cell in code)
    assert not any(output.output_type == "error" for cell in code for output in cell.outputs)
    shown = {kind for cell in code for output in cell.outputs for kind in output.get("data", {})}
    assert {"image/png", "text/html"} <= shown, f"{path.name} shows no figure or no viewer: {shown}"
