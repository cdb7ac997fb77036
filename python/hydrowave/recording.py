"""Recordings as people have them: any DataFrame (a logger's CSV, a LabVIEW TDMS file read
with npTDMS, a MATLAB file read with scipy.io), its columns renamed to HydroWave's channels and
its units converted to SI, then checked by the same code that checks a recording file."""

from __future__ import annotations

import difflib
import json
from pathlib import Path
from typing import Mapping, Optional, Union

import numpy as np

from . import _core

#: The channels a recording may have (the core's list), with the SI unit HydroWave reads them in.
CHANNELS = {c: _core.units([c])[0] for c in _core.recording_channels()}

#: Units accepted for each SI unit, with the factor to it (value_SI = value * factor).
UNITS = {
    "s": {"s": 1.0, "ms": 1e-3, "us": 1e-6, "min": 60.0},
    "m": {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "um": 1e-6, "in": 0.0254},
    "V": {"V": 1.0, "mV": 1e-3},
    "Pa": {"Pa": 1.0, "kPa": 1e3, "bar": 1e5, "mbar": 1e2, "MPa": 1e6, "psi": 6894.757293168},
    "N": {"N": 1.0, "kN": 1e3},
}

Sidecar = Union[Mapping, str, Path]


def _sidecar_text(sidecar: Sidecar) -> str:
    if isinstance(sidecar, Mapping):
        return json.dumps(dict(sidecar))
    return Path(sidecar).read_text()


def factor(channel: str, unit: str) -> float:
    """The factor from ``unit`` to the SI unit of ``channel`` (``factor("pressure_a", "bar")`` is
    1e5); a unit that does not fit the channel raises ``RecordingError`` naming those that do."""
    si = CHANNELS[channel]
    table = UNITS[si]
    if unit not in table:
        raise _core.RecordingError(
            f"column '{channel}': unit '{unit}' is not one of {', '.join(table)} (a {si} channel)"
        )
    return table[unit]


class Recording:
    """One rig recording: channels in SI units (``time`` s, ``position`` m, ``valve_command`` V,
    pressures Pa, ``pto_force`` N) and its sidecar (mode, stated parameters, uncertain ranges,
    sensor noise), checked when made: time increasing, positions within the stroke, pressures in
    pascals, the mode's required columns present.

    Make one with ``Recording.from_frame`` (a DataFrame), ``Recording.read`` (a CSV with its JSON
    sidecar beside it) or directly from arrays ``Recording(columns, sidecar, name=...)``.
    """

    def __init__(self, columns: Mapping[str, np.ndarray], sidecar: Sidecar, name: str = "recording"):
        self.name = str(name)
        #: The CSV it was read from (None when it was made in memory).
        self.path: Optional[Path] = None
        self.columns = {k: np.ascontiguousarray(v, dtype=float) for k, v in columns.items()}
        self.sidecar = json.loads(_sidecar_text(sidecar))
        self.rows = _core.check_recording(self._core())

    def _core(self):
        return (self.name, json.dumps(self.sidecar), list(self.columns.items()))

    def __repr__(self) -> str:
        return f"Recording({self.name!r}, {self.rows} rows, {self.sidecar.get('mode')}, channels {', '.join(self.columns)})"

    def to_frame(self):
        """The channels as a DataFrame indexed by time (s), SI units in ``attrs["units"]``."""
        import pandas as pd

        df = pd.DataFrame(self.columns).set_index("time")
        df.attrs["units"] = {c: CHANNELS[c] for c in self.columns}
        return df

    def write(self, csv: Union[str, Path]) -> Path:
        """Writes the recording as a file the CLI reads (``NAME.csv``, SI units, with ``NAME.json``
        beside it), so that ``hydrowave diagnose NAME.csv`` sees what the notebook saw; a missing
        sample is an empty cell. Returns the CSV's path."""
        import pandas as pd

        csv = Path(csv)
        if csv.suffix != ".csv":
            raise ValueError(f"Recording.write: {csv} must end in .csv (its sidecar is written beside it as .json)")
        csv.parent.mkdir(parents=True, exist_ok=True)
        pd.DataFrame(self.columns).to_csv(csv, index=False, float_format="%.17g")
        csv.with_suffix(".json").write_text(json.dumps(self.sidecar, indent=2))
        return csv

    @classmethod
    def read(cls, csv: Union[str, Path]) -> "Recording":
        """A recording file (``NAME.csv`` with ``NAME.json`` beside it), as the CLI reads it."""
        import pandas as pd

        csv = Path(csv)
        _core.check_recording(str(csv))
        frame = pd.read_csv(csv)
        keep = [c for c in frame.columns if c in CHANNELS]
        rec = cls({c: frame[c].to_numpy(dtype=float) for c in keep}, csv.with_suffix(".json"), name=csv.name)
        rec.path = csv
        return rec

    @classmethod
    def from_frame(
        cls,
        df,
        sidecar: Sidecar,
        columns: Optional[Mapping[str, str]] = None,
        units: Optional[Mapping[str, str]] = None,
        name: str = "frame",
    ) -> "Recording":
        """A recording from a DataFrame whatever its column names and units.

        ``columns`` renames as ``DataFrame.rename`` does, from the frame's name to HydroWave's
        channel (``{"Zeit [ms]": "time", "x_mm": "position", "pA_bar": "pressure_a"}``); columns
        that are no channel are left out. Without a ``time`` column the index is the time.
        ``units`` gives a channel's unit when it is not SI (``{"time": "ms", "position": "mm",
        "pressure_a": "bar"}``): s, ms, us, min; m, mm, cm, um, in; V, mV; Pa, kPa, bar, mbar,
        MPa, psi; N, kN. ``sidecar`` is the sidecar as a dict or the path of its JSON file.
        Missing samples (NaN) are missing, as empty cells of a file are.
        """
        if not hasattr(df, "rename") or not hasattr(df, "columns"):
            raise TypeError(f"Recording.from_frame: a pandas DataFrame, not {type(df).__name__}")
        frame = df.rename(columns=dict(columns or {}))
        if "time" not in frame.columns:
            frame = frame.reset_index().rename(columns={frame.index.name or "index": "time"})
        _refuse_unknown(columns or {}, units or {})
        picked = {}
        for c in CHANNELS:
            if c in frame.columns:
                values = np.asarray(frame[c], dtype=float)
                unit = (units or {}).get(c)
                picked[c] = values * factor(c, unit) if unit else values
        return cls(picked, sidecar, name=name)


def _refuse_unknown(columns: Mapping[str, str], units: Mapping[str, str]) -> None:
    for target in list(columns.values()) + list(units):
        if target not in CHANNELS:
            near = difflib.get_close_matches(target, CHANNELS, n=1)
            hint = f" (did you mean '{near[0]}'?)" if near else ""
            raise _core.RecordingError(
                f"'{target}' is not a channel of a recording{hint}; channels: {', '.join(CHANNELS)}"
            )
