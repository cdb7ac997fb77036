"""The Python examples of README.md and docs/fmu.md run as written, against the packaged FMU."""
import os
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def blocks(path):
    return re.findall(r"```python\n(.*?)```", (ROOT / path).read_text(), re.S)


@pytest.mark.parametrize("path", ["README.md", "docs/fmu.md"])
def test_python_examples_run(path, capsys):
    fmu = os.environ.get("HYDROWAVE_FMU", str(ROOT / "target/fmu/HydroWave.fmu"))
    code = blocks(path)
    assert code, f"{path} has no Python example"
    for block in code:
        block = block.replace('"target/fmu/HydroWave.fmu"', repr(fmu)).replace('"HydroWave.fmu"', repr(fmu))
        exec(compile(block, path, "exec"), {})
    out = capsys.readouterr().out
    if path == "README.md":
        assert "max tracking error" in out and "spool 0.500 mm" in out, out
