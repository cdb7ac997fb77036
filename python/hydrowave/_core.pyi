"""The native core of ``hydrowave`` (Rust, PyO3): what the Python layer calls. Units are SI
throughout (m, s, Pa, V, N, m3/s)."""

from os import PathLike
from typing import Callable, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Progress = Optional[Callable[[float, float, str], object]]
Frame = Tuple[str, str, Sequence[Tuple[str, npt.NDArray[np.float64]]]]

class HydroWaveError(ValueError): ...
class ParameterError(HydroWaveError): ...
class ScenarioError(HydroWaveError): ...
class RecordingError(HydroWaveError): ...
class DiagnosisError(HydroWaveError): ...
class CampaignError(HydroWaveError): ...
class FmuError(HydroWaveError): ...

def variables() -> list[dict]:
    """Every parameter, input and output: name, causality, unit, start, min, max, description."""

def units(names: Sequence[str]) -> list[str]:
    """The unit of each named variable ('s' for time, '' when unknown)."""

def check_parameters(parameters: dict[str, float]) -> None:
    """Raises ParameterError for an unknown name (with did-you-mean) or a value out of range."""

def simulate(
    scenario_json: str,
    table_time: Optional[npt.NDArray[np.float64]] = None,
    table_columns: Sequence[Tuple[str, npt.NDArray[np.float64]]] = (),
    progress: Progress = None,
) -> Tuple[list[str], list[npt.NDArray[np.float64]], list[str], list[str]]:
    """Runs a scenario (a scenario file's fields as JSON) with an optional input table; returns
    (columns, one array per column, summary lines, warnings). progress(done_s, stop_s, what)."""

def recording_channels() -> list[str]:
    """The channels a recording may have."""

def check_recording(item: Union[str, PathLike, Frame]) -> int:
    """Reads and checks a recording (a CSV path, or (name, sidecar_json, columns)); its rows."""

def diagnose(recordings: Sequence[Union[str, PathLike, Frame]], out: Union[str, PathLike], progress: Progress = None) -> Tuple[str, float]:
    """Diagnoses the recordings, writes the report folder `out`; returns (headline, wall s)."""

def campaign_plan(text: str, origin: str, json: bool) -> Tuple[list[str], int]:
    """A campaign's (TOML, or JSON when `json`) results header and number of runs."""

def campaign_run(text: str, origin: str, json: bool, index: int) -> str:
    """Run `index` of the campaign: its results row as CSV text."""

def campaign_local(text: str, origin: str, json: bool, progress: Progress = None) -> Tuple[list[str], list[list[str]]]:
    """Every run of the campaign on this machine's cores: (header, rows)."""

def write_fmu(out: Union[str, PathLike], version: int = 2, start: dict[str, float] = ...) -> None:
    """Packages the FMI 2.0 or 3.0 FMU at `out` with start values by parameter name."""

def synthetic_names() -> list[str]:
    """The emulator's recordings."""

def synthesize(name: str, out: Union[str, PathLike], duration: float = 8.0, input_csv: Optional[Union[str, PathLike]] = None, round: int = 1) -> str:
    """Writes synthetic recording `name` (or it playing `input_csv`) into `out`; its CSV path."""

def testday_recordings(dir: Union[str, PathLike]) -> list[str]:
    """The test day's recordings in `dir`, in name order."""

def testday_missing(dir: Union[str, PathLike], out: Union[str, PathLike]) -> list[int]:
    """The runs whose report folder `out` lacks."""

def testday_run(dir: Union[str, PathLike], out: Union[str, PathLike], index: int) -> str:
    """Diagnoses run `index` into `out`/NAME/; its folder."""

def testday_tables(dir: Union[str, PathLike], out: Union[str, PathLike]) -> str:
    """Writes testday.csv, drift.csv and testday.md into `out`; the markdown."""
