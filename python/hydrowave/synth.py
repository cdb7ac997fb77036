"""Synthetic recordings from the rig emulator: a rig with a hidden effect (friction, dead time,
air, ... or physics outside the vocabulary), sampled with sensor noise as a DAQ would, with a
sidecar that states what a lab would know and never the answer."""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Optional, Union

from . import _core
from .recording import Recording


def synthetic_names() -> list:
    """The names of the synthetic recordings (``coulomb_friction_m0_n0``, ``pair_air_leakage``,
    ``position_only_friction``, ``outside_valve_hysteresis``, ...)."""
    return list(_core.synthetic_names())


def synthesize(name: str, out: Union[str, Path, None] = None, duration: float = 8.0, next_test=None, round: int = 1) -> Recording:
    """Writes synthetic recording ``name`` (``duration`` s) as ``NAME.csv`` + ``NAME.json`` in
    ``out`` (a new temporary folder when None) and returns it as a ``Recording``.

    ``next_test``: a ``Report`` with a next test (or the path of a next_test.csv) to play on the
    same hidden rig instead (``NAME_next``): the recording a lab would make after the report.
    """
    out = Path(out) if out is not None else Path(tempfile.mkdtemp(prefix="hydrowave-synth-"))
    csv: Optional[Path] = None
    if next_test is not None:
        csv = Path(next_test) if isinstance(next_test, (str, Path)) else next_test.folder / "next_test.csv"
        if not csv.exists():
            raise _core.RecordingError(f"{csv}: no next test to play (the report did not need one)")
    path = _core.synthesize(name, out, float(duration), csv, int(round))
    return Recording.read(path)
