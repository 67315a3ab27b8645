"""docs/notebook.ipynb runs from top to bottom, and rdrkit's values draw themselves in it.

Slow (a Jupyter kernel starts): ``pytest -m slow tests/docs``; ``.ci/run`` runs it. It needs
the ``docs`` extra (nbclient and ipykernel).
"""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_the_notebook_runs_and_shows_the_tree_and_the_trace(tmp_path):
    nbformat = pytest.importorskip("nbformat", reason="needs the docs extra")
    nbclient = pytest.importorskip("nbclient", reason="needs the docs extra")
    nb = nbformat.read(ROOT / "docs" / "notebook.ipynb", as_version=4)
    assert all(not cell.get("outputs") for cell in nb.cells if cell.cell_type == "code"), (
        "commit the notebook without outputs (CI runs it)"
    )
    nbclient.NotebookClient(
        nb, timeout=180, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    ).execute()
    html = [
        out["data"]["text/html"]
        for cell in nb.cells
        if cell.cell_type == "code"
        for out in cell.outputs
        if out.output_type == "execute_result" and "text/html" in out.get("data", {})
    ]
    assert len(html) == 4  # the knowledge base, the trace, the fitted tree, the taught model
    kb, trace = html[0], html[1]
    assert "my first rules" in kb and ("<svg" in kb or "<pre" in kb)
    assert "conclusion: <b>GO RIGHT</b>" in trace and "held" in trace
