"""What the rig is asked to do: a position reference for the PID (closed loop) or a valve
command (open loop). Each object turns into the model's own parameters (``reference.kind``,
``wave.*``) or inputs, so that a run from Python is the run the CLI and the FMU make.

Seas are given at **full scale** (metres and seconds of the real sea) and Froude-scaled to the rig
by ``scale`` (lengths / scale, times / sqrt(scale)), as the model's ``wave.*`` parameters are.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np


@dataclass(frozen=True)
class Step:
    """A position step of the reference: ``size_m`` (m) at ``time_s`` (s of model time).

    The rod starts where ``initial.position`` puts it (a rig parameter, m from mid-stroke).
    """

    size_m: float = 0.37
    time_s: float = 0.1

    def _parameters(self) -> dict:
        return {"reference.kind": 1, "reference.step_size": self.size_m, "reference.step_time": self.time_s}


@dataclass(frozen=True)
class Regular:
    """A regular wave: height ``height_m`` (m, crest to trough) and period ``period_s`` (s), full
    scale, at Froude ``scale``; a cosine ramp of ``ramp_s`` s (model scale) starts it."""

    height_m: float = 0.8
    period_s: float = 8.0
    scale: float = 5.0
    ramp_s: Optional[float] = None

    def _parameters(self) -> dict:
        p = {"reference.kind": 2, "wave.height": self.height_m, "wave.period": self.period_s, "wave.scale": self.scale}
        if self.ramp_s is not None:
            p["wave.ramp_time"] = self.ramp_s
        return p


@dataclass(frozen=True)
class Jonswap:
    """An irregular JONSWAP sea: significant height ``hs_m`` (m), peak period ``tp_s`` (s), full
    scale; peak enhancement ``gamma`` (1 = Pierson-Moskowitz); ``components`` cosines with random
    phases from ``seed`` (the same seed, the same sea); Froude ``scale``; ``ramp_s`` s of ramp."""

    hs_m: float = 1.5
    tp_s: float = 8.0
    gamma: float = 3.3
    scale: float = 5.0
    components: int = 200
    seed: int = 1
    ramp_s: Optional[float] = None

    def _parameters(self) -> dict:
        p = {
            "reference.kind": 3,
            "wave.height": self.hs_m,
            "wave.period": self.tp_s,
            "wave.gamma": self.gamma,
            "wave.scale": self.scale,
            "wave.components": self.components,
            "wave.seed": self.seed,
        }
        if self.ramp_s is not None:
            p["wave.ramp_time"] = self.ramp_s
        return p


class Series:
    """A signal given as samples: a position reference (m) or a valve command (V) or a PTO force
    (N), from any array with its ``time`` (s), or from a pandas Series (its index is the time
    unless ``time`` is given) or a DataFrame column (``Series(df, column="x", time="t")``).

    Between samples a position reference is interpolated linearly (the PID sees a smooth
    reference), a valve command and a force are held, as a DAQ holds its outputs.
    """

    def __init__(self, values, time=None, column: Optional[str] = None):
        import pandas as pd

        if isinstance(values, pd.DataFrame):
            if column is None:
                raise TypeError("Series(frame, column=...): say which column of the DataFrame")
            frame = values
            values = frame[column]
            if isinstance(time, str):
                time = frame[time]
        if isinstance(values, pd.Series) and time is None:
            time = values.index.to_numpy(dtype=float)
        if time is None:
            raise TypeError("Series(values, time=...): the sample times (s) are needed for an array")
        self.time = np.asarray(time, dtype=float)
        self.values = np.asarray(values, dtype=float)
        from ._core import ScenarioError

        if self.time.shape != self.values.shape or self.time.ndim != 1:
            raise ScenarioError(
                f"Series: time has shape {self.time.shape} and values {self.values.shape}; "
                "both must be one-dimensional and as long"
            )
        bad = np.flatnonzero(~(np.diff(self.time) > 0))
        if len(bad):
            k = int(bad[0]) + 1
            raise ScenarioError(f"Series: time[{k}] = {self.time[k]} s does not increase (time[{k - 1}] = {self.time[k - 1]} s)")
        if not np.isfinite(self.values).all():
            k = int(np.flatnonzero(~np.isfinite(self.values))[0])
            raise ScenarioError(f"Series: value {k} (at {self.time[k]} s) is not a finite number")

    def __repr__(self) -> str:
        return f"Series({len(self.time)} samples, {self.time[0]:g} to {self.time[-1]:g} s)" if len(self.time) else "Series(empty)"


@dataclass(frozen=True)
class Sine:
    """A sine input ``offset + amplitude * sin(2 pi t / period_s)`` (a valve command in V, a
    force in N); as a reference, use ``Regular``."""

    amplitude: float
    period_s: float
    offset: float = 0.0

    def _input(self) -> dict:
        return {"kind": "sine", "amplitude": self.amplitude, "period": self.period_s, "offset": self.offset}


@dataclass(frozen=True)
class CommandStep:
    """An input step from ``before`` to ``after`` at ``time_s`` s (a valve command in V, a force
    in N): the paper's valve step test is ``CommandStep(0.01, 0.0, 5.0)``."""

    time_s: float
    before: float
    after: float

    def _input(self) -> dict:
        return {"kind": "step", "time": self.time_s, "before": self.before, "after": self.after}
