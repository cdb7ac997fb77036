//! The exceptions of the package: every one a `ValueError`, carrying the CLI's message.

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    _core,
    HydroWaveError,
    PyValueError,
    "Base of every HydroWave error: a value the model, a recording or a campaign cannot accept."
);
create_exception!(
    _core,
    ParameterError,
    HydroWaveError,
    "A parameter name the model does not have, or a value outside its physical range."
);
create_exception!(
    _core,
    ScenarioError,
    HydroWaveError,
    "A simulation that cannot be run as asked (inputs, mode, stop time)."
);
create_exception!(
    _core,
    RecordingError,
    HydroWaveError,
    "A recording or sidecar that cannot be read as one (names the column and the row)."
);
create_exception!(
    _core,
    DiagnosisError,
    HydroWaveError,
    "A diagnosis that cannot be made (the model refuses the recording's parameters)."
);
create_exception!(
    _core,
    CampaignError,
    HydroWaveError,
    "A campaign that cannot be read or run."
);
create_exception!(
    _core,
    FmuError,
    HydroWaveError,
    "An FMU that cannot be packaged (a start value refused, a file not writable)."
);

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("HydroWaveError", py.get_type::<HydroWaveError>())?;
    m.add("ParameterError", py.get_type::<ParameterError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("RecordingError", py.get_type::<RecordingError>())?;
    m.add("DiagnosisError", py.get_type::<DiagnosisError>())?;
    m.add("CampaignError", py.get_type::<CampaignError>())?;
    m.add("FmuError", py.get_type::<FmuError>())?;
    Ok(())
}
