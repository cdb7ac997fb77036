"""HydroWave3.fmu (FMI 3.0) in fmpy, through co-simulation and model exchange: it validates clean
beside HydroWave.fmu, meets the reference trajectories as the 2.0 package does (co-simulation
within 2e-6 m and 0.1 bar, fmpy's CVODE at rtol 1e-8 within 1e-8 m and 100 Pa), and its
co-simulation gives the 2.0 co-simulation's numbers bit for bit (one core behind both)."""
import os
import pathlib

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT, fmu_path, load_reference
from test_model_exchange import worst


@pytest.fixture(scope="module")
def fmu3():
    p = pathlib.Path(os.environ.get("HYDROWAVE_FMU3", ROOT / "target" / "fmu" / "HydroWave3.fmu"))
    if not p.exists():
        pytest.fail(f"{p} does not exist: scripts/test packages it (hydrowave fmu)")
    return str(p)


def run(fmu, name, fmi_type, **kw):
    meta, data = load_reference(name)
    inp = None
    if "valve_command" in data.dtype.names:
        inp = np.array(list(zip(data["time"], data["valve_command"])),
                       dtype=[("time", float), ("valve_command", float)])
    r = simulate_fmu(fmu, fmi_type=fmi_type, start_values=meta["parameters"], stop_time=meta["stop_time"],
                     input=inp, output_interval=1e-3, output=["position", "pressure_a", "pressure_b", "command"],
                     **kw)
    return r, data, meta["stop_time"]


def test_both_packages_validate_clean_and_describe_the_same_variables(fmu3):
    for f in (str(fmu_path()), fmu3):
        assert validate_fmu(f) == [], f
    md2, md3 = read_model_description(str(fmu_path())), read_model_description(fmu3)
    assert md3.fmiVersion == "3.0" and md3.instantiationToken == md2.guid
    v2 = {v.name: (v.valueReference, v.unit, v.start) for v in md2.modelVariables}
    v3 = {v.name: (v.valueReference, v.unit, v.start) for v in md3.modelVariables if v.name != "time"}
    assert v2.keys() == v3.keys()
    for name in v2:
        vr2, unit2, start2 = v2[name]
        vr3, unit3, start3 = v3[name]
        assert vr2 == vr3 and unit2 == unit3, name
        assert (start2 is None) == (start3 is None) and (start2 is None or float(start2) == float(start3)), name
    assert [d.variable.name for d in md3.derivatives] == [d.variable.name for d in md2.derivatives]


@pytest.mark.parametrize("name", ["F1", "F2", "F3"])
def test_fmi3_co_simulation_meets_the_reference(fmu3, name):
    r, data, stop = run(fmu3, name, "CoSimulation")
    w = worst(r, data, stop)
    print(f"{name} FMI 3.0 CS: {w}")
    assert w["position"] < 2e-6 and w["pressure_a"] < 1e4 and w["pressure_b"] < 1e4, w


@pytest.mark.parametrize("name", ["F1", "F2", "F3"])
def test_fmi3_model_exchange_with_cvode_meets_the_reference(fmu3, name):
    r, data, stop = run(fmu3, name, "ModelExchange", solver="CVode", relative_tolerance=1e-8)
    w = worst(r, data, stop)
    print(f"{name} FMI 3.0 ME CVODE rtol 1e-8: {w}")
    assert w["position"] < 1e-8 and w["pressure_a"] < 100 and w["pressure_b"] < 100, w


def test_fmi3_co_simulation_is_the_fmi2_co_simulation_bit_for_bit(fmu3):
    sv = {"reference.kind": 3, "wave.height": 1.5}
    out = ["position", "pressure_a", "command", "tracking_error"]
    a = simulate_fmu(str(fmu_path()), stop_time=5.0, output_interval=1e-3, start_values=sv, output=out)
    b = simulate_fmu(fmu3, stop_time=5.0, output_interval=1e-3, start_values=sv, output=out)
    for c in out:
        assert np.array_equal(a[c], b[c]), c
