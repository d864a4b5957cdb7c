"""examples/quickstart.ipynb runs from top to bottom in a fresh kernel (its own cells assert the
loaded results against the summary), and its cells show what they promise."""

from __future__ import annotations

from pathlib import Path

import nbclient
import nbformat

NOTEBOOK = Path(__file__).resolve().parents[2] / "examples" / "quickstart.ipynb"


def test_the_quickstart_notebook_runs(tmp_path):
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")  # kept clean
    client = nbclient.NotebookClient(
        nb, timeout=900, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()  # a cell that raises fails the test (CellExecutionError)
    text = []
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            text.append(out.get("text", "") + str(out.get("data", {}).get("text/plain", "")))
    shown = "\n".join(text)
    assert "σc " in shown and " MPa, E " in shown  # the test's figures printed
    assert "smooth_joint" in shown  # the cracks by family and mode
    assert (tmp_path / "notebook-ucs" / "summary.json").exists()
    figures = [
        o for c in nb.cells for o in c.get("outputs", []) if "image/png" in o.get("data", {})
    ]
    assert len(figures) >= 3  # the specimen, the curve, the report
