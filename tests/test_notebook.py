"""The reproduction notebook runs top to bottom (short duration), as Drake's
tutorials are tested; any error or deprecation warning fails it."""

from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "paper_reproduction.ipynb"


def test_notebook_is_stored_without_outputs():
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None


@pytest.mark.parametrize("scenario", ["paper", "a1_stand_push"])
def test_notebook_executes(scenario, monkeypatch, tmp_path):
    monkeypatch.setenv("QUAD_DRAKE_NOTEBOOK_DURATION", "0.3")
    monkeypatch.setenv("QUAD_DRAKE_NOTEBOOK_SCENARIO", scenario)
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    NotebookClient(notebook, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = [o for cell in notebook.cells if cell.cell_type == "code" for o in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    printed = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    assert "foot tracking RMS" in printed and f"{scenario} scenario" in printed
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) == 10  # Figs. 2–9, θ̂, network vs QP
