"""The tutorial notebook executes from top to bottom in this environment's Python."""

import sys
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "docs" / "tutorial.ipynb"


@pytest.fixture
def kernel(tmp_path) -> str:
    """A kernel spec for the test's own interpreter (not whatever ``python3`` Jupyter finds)."""
    from ipykernel.kernelspec import install

    prefix = tmp_path / "jupyter"
    install(kernel_name="attlab-test", prefix=str(prefix))
    spec = prefix / "share" / "jupyter" / "kernels" / "attlab-test" / "kernel.json"
    assert sys.executable in spec.read_text()
    return str(prefix / "share" / "jupyter")


def test_tutorial_executes(kernel, tmp_path, monkeypatch):
    monkeypatch.setenv("JUPYTER_PATH", kernel)
    nb = nbformat.read(NOTEBOOK, as_version=4)
    NotebookClient(nb, kernel_name="attlab-test", timeout=300, resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.output_type == "error"]
    text = "".join(str(o.get("data", {}).get("text/plain", "")) + o.get("text", "") for o in outputs)
    assert "member: 20" in text and "point" in text  # the batch's and the sweep's Datasets
    assert any("image/png" in o.get("data", {}) for o in outputs)  # the figures
    assert any("__VISER_EMBED_DATA__" in o.get("data", {}).get("text/html", "") for o in outputs)  # the replay
