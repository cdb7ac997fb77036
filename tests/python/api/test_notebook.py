"""The quick-start notebook runs clean in a fresh kernel (nbclient), and it is stored without
outputs, as its generator writes it."""
import runpy
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[3]
NOTEBOOK = ROOT / "examples" / "notebooks" / "quickstart.ipynb"


def test_the_notebook_is_stored_without_outputs_as_generated():
    stored = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not c.get("outputs") and c.get("execution_count") is None for c in stored.cells if c.cell_type == "code")
    generated = runpy.run_path(str(NOTEBOOK.with_name("make_quickstart.py")))["notebook"]()
    assert [c.source for c in stored.cells] == [c.source for c in generated.cells]


def test_the_quickstart_notebook_runs_clean(tmp_path):
    nb = nbformat.read(NOTEBOOK, as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors, errors
    outputs = {k: c.outputs for k, c in enumerate(nb.cells) if c.cell_type == "code"}
    html = [o for outs in outputs.values() for o in outs if "text/html" in o.get("data", {})]
    assert any("<iframe srcdoc=" in o["data"]["text/html"] for o in html), "the report shows inline"
    pngs = [o for outs in outputs.values() for o in outs if "image/png" in o.get("data", {})]
    assert len(pngs) >= 3, "the sea, the next test and the envelope are plotted"
    text = "".join(o.get("text", "") for outs in outputs.values() for o in outs)
    assert "round 2: named" in text or "round 1: named" in text, text
