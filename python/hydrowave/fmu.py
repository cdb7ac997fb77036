"""FMU packaging: the same archives as ``hydrowave fmu``, from the library inside this package."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Optional, Union

from . import _core


def fmu(path: Union[str, Path], start: Optional[Mapping[str, float]] = None, version: Union[int, str] = "both") -> list:
    """Packages the HydroWave FMU and returns the paths written.

    ``path``: a folder (``HydroWave.fmu`` for FMI 2.0 and ``HydroWave3.fmu`` for FMI 3.0 go in it)
    or a file name ending in ``.fmu`` (one version). ``start``: start values by canonical
    parameter name written into the model description (a calibrated rig), checked against the
    parameter ranges. ``version``: 2, 3 or ``"both"``. Both archives hold co-simulation and model
    exchange.
    """
    path = Path(path)
    start = {str(k): float(v) for k, v in (start or {}).items()}
    versions = [2, 3] if version == "both" else [int(version)]
    if path.suffix == ".fmu":
        if len(versions) != 1:
            raise _core.FmuError(f"{path}: one file holds one FMI version; pass version=2 or version=3, or a folder for both")
        targets = [(path, versions[0])]
    else:
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise _core.FmuError(f"{path}: cannot make the folder: {e.strerror}") from None
        targets = [(path / ("HydroWave.fmu" if v == 2 else "HydroWave3.fmu"), v) for v in versions]
    for target, v in targets:
        _core.write_fmu(target, v, start)
    return [t for t, _ in targets]
