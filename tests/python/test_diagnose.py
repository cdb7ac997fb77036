"""`hydrowave diagnose` end to end on recordings of the effects, of none, and of physics outside
the vocabulary (synthetic, see src/emulator/): report.json in the spec's format (version 3), the
right effect named or, outside the vocabulary, none named and the discovered terms carried, and
the corrected HydroWave.fmu reproducing the report's `final` in fmpy (correction terms, and
a time-dependent one, a saturation beyond a knee and the rate inside a play included)."""
import json
import os
import subprocess

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

# name -> the effect to be named ("other": outside the vocabulary, a term to be discovered)
CASES = {
    "valve_dead_time_m1_n0": "valve_dead_time",
    "spool_overlap_m0_n0": "spool_overlap",
    "internal_leakage_m1_n1": "internal_leakage",
    "entrained_air_m1_n0": "entrained_air",
    "supply_pressure_droop_m1_n1": "supply_pressure_droop",
    "none_open_steps": None,
    "none_closed_multisine": None,
    "outside_vertical_weight": "other",
    "outside_null_drift": "other",
    "outside_speed_damper": "other",
    "outside_rod_load_play": "other",
}


def hydrowave():
    return os.environ.get("HYDROWAVE_BIN", "target/release/hydrowave")


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    d = tmp_path_factory.mktemp("synth")
    subprocess.run([hydrowave(), "synth", "--outside", "--out", str(d), "--duration", "6"], check=True,
                   stdout=subprocess.DEVNULL)
    return d


def replay_fmu(fmu, csv):
    """Drives the corrected FMU with the recording's inputs, held between rows, as fmpy users do."""
    rec = np.genfromtxt(csv, delimiter=",", names=True)
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier="HydroWave", instanceName="replay")
    s.instantiate()
    s.setupExperiment()
    s.enterInitializationMode()
    drive = "valve_command" if "valve_command" in rec.dtype.names else "position_reference"
    s.setReal([vr[drive]], [rec[drive][0]])
    s.exitInitializationMode()
    t = rec["time"] - rec["time"][0]
    pos = []
    for k in range(len(t)):
        s.setReal([vr[drive]], [rec[drive][k]])
        pos.append(s.getReal([vr["position"]])[0])
        if k + 1 < len(t):
            s.doStep(t[k], t[k + 1] - t[k])
    s.terminate()
    s.freeInstance()
    return rec["position"], np.array(pos)


@pytest.mark.parametrize("name", list(CASES))
def test_diagnose_names_the_effect_and_the_fmu_reproduces_final(recordings, tmp_path, name):
    out = tmp_path / "out"
    csv = recordings / f"{name}.csv"
    run = subprocess.run([hydrowave(), "diagnose", str(csv), "--out", str(out)], capture_output=True, text=True)
    print(run.stdout)
    assert run.returncode == 0, run.stderr
    report = json.loads((out / "report.json").read_text())
    assert report["format"] == "hydrowave-diagnosis/3"
    truth = CASES[name]
    assert report["verdict"] in (("unexplained",) if truth == "other" else ("named", "none")), report["reason"]
    for key in ("probabilities", "alternatives", "parameter_uncertainty", "suspect_parameters", "data_quality",
                "still_missing", "discovered", "bounds_reached"):
        assert key in report, key
    assert abs(sum(report["probabilities"].values()) - 1.0) < 1e-9
    assert (out / "report.html").exists()
    for key in ("recording", "named_effects", "fitted_parameters", "baseline", "final", "windows", "criterion",
                "heldout", "candidates", "unexplained", "thresholds", "calibrated_fmu"):
        assert key in report, key
    assert len(report["candidates"]) >= 6
    assert (out / "report.md").exists() and (out / "overview.png").exists() and (out / "worst_window.png").exists()
    if truth is None:
        assert report["named_effects"] == []
    elif truth == "other":
        assert report["named_effects"] == [] and report["discovered"], report["discovered"]
        assert report["final"]["position_rms"] < 0.2 * report["baseline"]["position_rms"]
    else:
        assert report["named_effects"][0] == truth
        assert report["final"]["position_rms"] < report["baseline"]["position_rms"]
    measured, modelled = replay_fmu(str(out / report["calibrated_fmu"]), csv)
    rms = float(np.sqrt(np.mean((measured - modelled) ** 2)))
    print(f"{name}: FMU replay RMS {rms:.6e} m, report final {report['final']['position_rms']:.6e} m")
    assert abs(rms - report["final"]["position_rms"]) <= 0.01 * report["final"]["position_rms"]
