"""The rig: parameters by canonical name, and simulations as pandas DataFrames."""

from __future__ import annotations

import json
import warnings
from typing import Mapping, Optional

import numpy as np
import pandas as pd

from . import _core
from ._progress import bar
from .references import CommandStep, Jonswap, Regular, Series, Sine, Step

_VARIABLES = {v["name"]: v for v in _core.variables()}


class RigWarning(UserWarning):
    """What a run shows about the rig's limits: the command saturated, the reference beyond the
    stroke or faster than valve and pump deliver (the CLI's warnings)."""


def parameters() -> pd.DataFrame:
    """Every parameter of the model: unit, default (start), physical range and meaning, indexed
    by canonical name (``valve.gain``, ``pto.damping``, ...)."""
    rows = [v for v in _core.variables() if v["causality"] == "parameter"]
    return pd.DataFrame(rows).set_index("name").drop(columns="causality")


def _canonical(name: str) -> str:
    """A keyword's parameter name: ``pto_damping`` is ``pto.damping`` (the first underscore is
    the dot); a canonical name passes unchanged."""
    if name in _VARIABLES or "_" not in name:
        return name
    group, rest = name.split("_", 1)
    return f"{group}.{rest}"


def _number(name: str, value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        raise _core.ParameterError(f"parameter '{name}' = {value!r} is not a number") from None


class Rig:
    """The electro-hydraulic wave simulator with its parameters.

    ``Rig(parameters=None, **by_name)``: ``parameters`` maps canonical names to values in SI units
    (``{"supply.pressure": 1.2e7}``); keywords give the same with the first dot as an underscore
    (``Rig(pto_damping=2000.0, controller_kp=400.0)``). Anything not named keeps the model's
    default (``hydrowave.parameters()`` lists them). A wrong name raises ``ParameterError`` with
    the name it probably meant; a value outside its physical range names the range.
    """

    def __init__(self, parameters: Optional[Mapping[str, float]] = None, **by_name: float):
        if parameters is not None and not isinstance(parameters, Mapping):
            raise TypeError(f"Rig(parameters=...): a dict of canonical name to value, not {type(parameters).__name__}")
        given = [(str(k), v) for k, v in (parameters or {}).items()]
        given += [(_canonical(k), v) for k, v in by_name.items()]
        merged = {k: _number(k, v) for k, v in given}
        _core.check_parameters(merged)
        self._parameters = merged

    @property
    def parameters(self) -> dict:
        """The values given (canonical name to SI value); the rest are the model's defaults."""
        return dict(self._parameters)

    def __repr__(self) -> str:
        given = ", ".join(f"{k!r}: {v:g}" for k, v in self._parameters.items())
        return f"Rig({{{given}}})"

    def simulate(
        self,
        stop_time: float,
        reference=None,
        valve_command=None,
        pto_force=None,
        output_interval: float = 1e-3,
        tolerance: Optional[float] = None,
        progress=True,
    ) -> pd.DataFrame:
        """Runs the rig for ``stop_time`` s of model time and returns every input and output as a
        DataFrame indexed by time (s), one row per ``output_interval`` s.

        Say how the valve is driven, with exactly one of:

        - ``reference``: closed loop, the PID follows a ``Step``, ``Regular``, ``Jonswap`` or a
          ``Series`` of positions (m);
        - ``valve_command``: open loop, a constant (V), a ``CommandStep``, a ``Sine`` or a
          ``Series`` (V).

        ``pto_force`` (N, positive opposes positive motion) takes the same kinds. ``tolerance`` is
        the solver's relative tolerance (the model's default when None). ``progress`` shows a
        tqdm bar when tqdm is installed (False: none; a callable gets ``(done_s, stop_s, what)``).

        ``df.attrs["units"]`` gives each column's unit, ``df.attrs["summary"]`` the CLI's summary
        lines; the CLI's warnings about the rig's limits are issued as ``RigWarning`` and kept in
        ``df.attrs["warnings"]``. Ctrl-C (KeyboardInterrupt) stops the run.
        """
        scenario, table = _scenario(self._parameters, stop_time, reference, valve_command, pto_force)
        scenario["output_interval"] = float(output_interval)
        if tolerance is not None:
            scenario["tolerance"] = float(tolerance)
        time, columns = table
        with bar(progress, float(stop_time), "s", "simulate") as tick:
            names, data, lines, warns = _core.simulate(json.dumps(scenario), time, columns, tick)
        # One array per column, each a block of the frame as it is (not copied).
        df = pd.DataFrame(dict(zip(names, data)), copy=False).set_index("time")
        df.attrs["units"] = dict(zip(names, _core.units(names)))
        df.attrs["summary"] = lines
        df.attrs["warnings"] = warns
        for w in warns:
            warnings.warn(w, RigWarning, stacklevel=2)
        return df


def _scenario(params, stop_time, reference, valve_command, pto_force):
    """The scenario (as a scenario file's fields) and the input table of a simulate call."""
    from ._core import ScenarioError

    if (reference is None) == (valve_command is None):
        raise ScenarioError(
            "say how the valve is driven: pass reference= (closed loop: Step, Regular, Jonswap or a "
            "Series of positions) or valve_command= (open loop: volts), not both and not neither"
        )
    p = dict(params)
    inputs, series = {}, {}
    if reference is not None:
        mode = "closed_loop"
        if isinstance(reference, (Step, Regular, Jonswap)):
            p.update(reference._parameters())
        elif isinstance(reference, Series):
            p["reference.kind"] = 0
            series["position_reference"] = reference
        else:
            raise ScenarioError(
                f"reference = {reference!r}: give a Step, Regular, Jonswap or Series (a valve command goes in valve_command=)"
            )
    else:
        mode = "open_loop"
        _input("valve_command", valve_command, inputs, series)
    if pto_force is not None:
        _input("pto_force", pto_force, inputs, series)
    scenario = {"mode": mode, "stop_time": float(stop_time), "parameters": p, "inputs": inputs}
    return scenario, _table(series)


def _input(name, value, inputs, series):
    from ._core import ScenarioError

    if isinstance(value, (int, float, np.floating, np.integer)):
        inputs[name] = {"kind": "constant", "value": float(value)}
    elif isinstance(value, (Sine, CommandStep)):
        inputs[name] = value._input()
    elif isinstance(value, Series):
        series[name] = value
    else:
        raise ScenarioError(f"{name} = {value!r}: give a number, a CommandStep, a Sine or a Series")


def _table(series: dict):
    """One input table from Series with their own times: on the union of the times, a reference
    interpolated linearly and the other inputs held, as the core reads a table."""
    if not series:
        return None, []
    time = np.unique(np.concatenate([s.time for s in series.values()]))
    columns = []
    for name, s in series.items():
        if name == "position_reference":
            v = np.interp(time, s.time, s.values)
        else:
            k = np.clip(np.searchsorted(s.time, time, side="right") - 1, 0, len(s.time) - 1)
            v = s.values[k]
        columns.append((name, np.ascontiguousarray(v, dtype=float)))
    return time, columns
