"""What a new user does: `pip install .` into a fresh virtual environment (build isolation:
pip fetches maturin itself), then the quick-start notebook runs clean in that environment's
kernel. The versions of what the notebook needs come from requirements.txt (as constraints)."""
import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def run(args, **kw):
    p = subprocess.run(args, capture_output=True, text=True, **kw)
    assert p.returncode == 0, f"{' '.join(map(str, args))}\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}"
    return p.stdout


def test_pip_install_in_a_fresh_venv_then_the_notebook(tmp_path):
    venv = tmp_path / "venv"
    run([sys.executable, "-m", "venv", str(venv)])
    py = venv / "bin" / "python"
    pip = [str(py), "-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-c", str(ROOT / "requirements.txt")]
    run([*pip, str(ROOT)])
    run([*pip, "matplotlib", "ipykernel", "nbclient", "nbformat"])
    script = textwrap.dedent(
        f"""
        import nbformat, hydrowave
        from nbclient import NotebookClient
        nb = nbformat.read({str(ROOT / "examples/notebooks/quickstart.ipynb")!r}, as_version=4)
        NotebookClient(nb, timeout=600, kernel_name="python3", resources={{"metadata": {{"path": {str(tmp_path)!r}}}}}).execute()
        errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
        assert not errors, errors
        print("ran", len(nb.cells), "cells with hydrowave from", hydrowave.__file__)
        """
    )
    out = run([str(py), "-c", script], cwd=tmp_path)
    assert "ran" in out and str(venv) in out, out
