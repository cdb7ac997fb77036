"""HydroWave from Python: the electro-hydraulic wave simulator's model, its diagnosis of rig
recordings and its capability envelope, on the same Rust core as the ``hydrowave`` CLI and the
FMU (no copy of the physics in Python).

Quick start::

    import hydrowave as hw
    rig = hw.Rig(pto_damping=2000.0)                      # or Rig({"pto.damping": 2000.0})
    df = rig.simulate(60.0, reference=hw.Jonswap(hs_m=1.5, tp_s=8.0))
    df["position"].plot()                                 # m; df.attrs["units"] has every unit

    report = hw.diagnose(hw.Recording.from_frame(frame, sidecar, units={"pressure_a": "bar"}))
    report                                               # shows inline in Jupyter

    table = hw.envelope("campaigns/small.toml")           # or a dict; client=dask Client
    runs, drift, md = hw.testday("day/", "out/day")       # a test day; client=dask Client
    hw.fmu("out/")                                        # HydroWave.fmu and HydroWave3.fmu

Every error is a ``hydrowave.HydroWaveError`` (a ``ValueError``) with the CLI's message.
"""

from ._core import (
    CampaignError,
    DiagnosisError,
    FmuError,
    HydroWaveError,
    ParameterError,
    RecordingError,
    ScenarioError,
    __version__,
)
from .envelope import envelope
from .fmu import fmu
from .recording import Recording
from .references import CommandStep, Jonswap, Regular, Series, Sine, Step
from .report import Report, diagnose
from .rig import Rig, RigWarning, parameters
from .synth import synthesize, synthetic_names
from .testday import testday

__all__ = [
    "CampaignError",
    "CommandStep",
    "DiagnosisError",
    "FmuError",
    "HydroWaveError",
    "Jonswap",
    "ParameterError",
    "Recording",
    "RecordingError",
    "Regular",
    "Report",
    "Rig",
    "RigWarning",
    "ScenarioError",
    "Series",
    "Sine",
    "Step",
    "__version__",
    "diagnose",
    "envelope",
    "fmu",
    "parameters",
    "synthesize",
    "synthetic_names",
    "testday",
]
