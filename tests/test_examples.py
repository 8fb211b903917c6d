"""The notebooks of ``examples/`` run top to bottom (nbclient), with short settings."""

from __future__ import annotations

from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
# each notebook's "parameters" cell, shortened
SHORT = {
    "slip-gait-study.ipynb": ("T_END = 2.0\nANGLES = [0.30, 0.35]\nHEIGHTS = [0.9, 0.9169]"),
    "monopod-controller.ipynb": "T_END = 3.0\nREPORT = 'report'",
    "thumper-hzd.ipynb": "STRIDES = 3\nFRACTION = 0.25",
}


def test_every_notebook_is_tested():
    assert {p.name for p in EXAMPLES.glob("*.ipynb")} == set(SHORT)


@pytest.mark.parametrize("name", sorted(SHORT))
def test_notebook_runs(name, tmp_path):
    nb = nbformat.read(EXAMPLES / name, as_version=4)
    (cell,) = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
    cell.source = SHORT[name]
    NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": tmp_path}}
    ).execute()
    errors = [
        o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"
    ]
    assert errors == []
