"""hydrowave.diagnose, envelope and fmu: the CLI's results through the API, typed reports, the
errors, and Ctrl-C in a diagnosis and a campaign."""
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from fmpy import read_model_description, simulate_fmu

import hydrowave as hw
from ctrl_c import interrupted_after

ROOT = Path(__file__).resolve().parents[3]
CLI = os.environ.get("HYDROWAVE_BIN", str(ROOT / "target" / "release" / "hydrowave"))

CAMPAIGN = {
    "duration": 30.0,
    "sea": {"kind": "jonswap", "hs": [0.5, 1.5], "tp": [6.0, 9.0], "scale": [5.0]},
    "settings": {"pto.damping": [5000.0, 10000.0]},
}


@pytest.fixture(scope="module")
def dead_time(tmp_path_factory):
    return hw.synthesize("valve_dead_time_m0_n0", out=tmp_path_factory.mktemp("synth"))


def test_the_api_report_is_the_cli_report(dead_time, tmp_path):
    api = hw.diagnose(dead_time, out=tmp_path / "api", progress=False)
    subprocess.run([CLI, "diagnose", str(dead_time.path), "--out", str(tmp_path / "cli")], check=True, capture_output=True)
    cli = json.loads((tmp_path / "cli" / "report.json").read_text())
    assert api.verdict == cli["verdict"] == "named"
    assert api.named_effects == cli["named_effects"] == ["valve_dead_time"]
    assert api.data["probabilities"] == cli["probabilities"]
    assert api.fitted_parameters == cli["fitted_parameters"]


def test_report_fields_are_typed(dead_time, tmp_path):
    r = hw.diagnose(dead_time, out=tmp_path, progress=False)
    assert isinstance(r.probabilities, pd.Series) and r.probabilities.sum() == pytest.approx(1.0, abs=1e-9)
    assert r.probabilities.index[0] == "valve_dead_time" and r.probabilities.iloc[0] > 0.9
    assert set(r.fitted_parameters) >= {"valve.dead_time"}
    assert isinstance(r.suspect_parameters, pd.DataFrame) and "would_be" in r.suspect_parameters
    assert r.next_test is None and r.next_test_inputs() == {}
    assert isinstance(r.discovered, list) and isinstance(r.still_missing, dict)
    assert r.headline.startswith("named") and "valve_dead_time" in repr(r)
    assert json.loads(r.to_json())["format"] == "hydrowave-diagnosis/3"
    page = r.to_html()
    assert page.startswith("<!DOCTYPE html>") and "data:image/png;base64," in page
    inline = r._repr_html_()
    assert inline.startswith("<iframe srcdoc=") and "&lt;h1&gt;" in inline and "<h1>" not in inline
    # The calibrated FMU carries the fitted dead time as its start value and runs.
    md = read_model_description(str(r.calibrated_fmu))
    start = {v.name: v.start for v in md.modelVariables}
    assert float(start["valve.dead_time"]) == pytest.approx(r.fitted_parameters["valve.dead_time"], rel=1e-9)
    res = simulate_fmu(str(r.calibrated_fmu), stop_time=0.5, output=["position"])
    assert np.isfinite(res["position"]).all()


def test_validate_replays_a_run_the_diagnosis_did_not_see(dead_time, tmp_path):
    """What the noiseless log taught (its dead time, and a viscous friction its sidecar declared
    uncertain) predicts the noisy log of a rig with the same dead time far better than the stated
    values, as `hydrowave validate` prints it."""
    r = hw.diagnose(dead_time, out=tmp_path / "d", progress=False)
    unseen = hw.synthesize("valve_dead_time_m0_n1", out=tmp_path / "unseen")
    table = r.validate(unseen)
    pos = table.set_index("channel").loc["position"]
    assert pos["recording"] == "valve_dead_time_m0_n1.csv"
    assert pos["learned_beyond_noise"] < pos["stated_beyond_noise"] / 3, table
    cli = subprocess.run([CLI, "validate", "--diagnosis", str(tmp_path / "d"), str(unseen.path)],
                         check=True, capture_output=True, text=True).stdout
    assert "valve.dead_time = " in cli and "valve_dead_time_m0_n1.csv" in cli
    (tmp_path / "d" / "calibrated.json").unlink()
    with pytest.raises(hw.DiagnosisError, match="calibrated.json.*the folder `hydrowave diagnose --out` wrote"):
        r.validate(unseen)


def test_two_recordings_each_predicted_from_the_other(dead_time, tmp_path):
    """Diagnosed together, each of two logs of one rig is predicted by the model fitted on the
    other alone (leave one recording out), and better than by the stated values."""
    other = hw.synthesize("valve_dead_time_m0_n1", out=tmp_path / "other")
    r = hw.diagnose([dead_time, other], out=tmp_path / "joint", progress=False)
    loo = r.leave_one_out[r.leave_one_out.channel == "position"].set_index("recording")
    assert list(loo.index) == ["valve_dead_time_m0_n0.csv", "valve_dead_time_m0_n1.csv"], r.leave_one_out
    assert (loo.learned_rms < loo.stated_rms).all(), loo
    assert list(r.leave_one_out.columns) == ["recording", "channel", "noise", "stated_rms", "learned_rms"]
    # The named dead time, taken out of the final model, is worth it on the held-out rows.
    part = r.parts[(r.parts.part == "valve_dead_time") & (r.parts.channel == "position")]
    assert len(part) == 1 and part["without"].iloc[0] > 3 * part["with"].iloc[0], r.parts


def test_a_frame_and_its_sidecar_or_a_path(dead_time, tmp_path):
    frame = dead_time.to_frame()
    by_frame = hw.diagnose(frame, sidecar=dead_time.sidecar, out=tmp_path / "f", progress=False)
    assert by_frame.verdict == "named" and by_frame.named_effects == ["valve_dead_time"]
    with pytest.raises(hw.RecordingError, match="needs its sidecar"):
        hw.diagnose(frame, progress=False)
    with pytest.raises(hw.RecordingError, match="no recording"):
        hw.diagnose([], progress=False)
    with pytest.raises(hw.RecordingError, match="no/such.csv: no such recording"):
        hw.diagnose("no/such.csv", progress=False)
    with pytest.raises(TypeError, match="give a Recording"):
        hw.diagnose(42, progress=False)
    with pytest.raises(hw.RecordingError, match="no synthetic recording is called 'friction'"):
        hw.synthesize("friction")


def test_an_ambiguous_report_proposes_a_test_that_plays_on_the_model_and_the_rig(tmp_path):
    first = hw.synthesize("position_only_friction", out=tmp_path)
    r = hw.diagnose(first, out=tmp_path / "r1", progress=False)
    assert r.verdict == "ambiguous" and r.next_test is not None
    kw = r.next_test_inputs()
    assert kw["stop_time"] == r.next_test.index[-1] and isinstance(kw["valve_command"], hw.Series)
    played = hw.Rig(first.sidecar["parameters"]).simulate(**kw, progress=False)
    assert np.allclose(played["valve_command"].reindex(r.next_test.index, method="nearest").to_numpy(), r.next_test["valve_command"].to_numpy())
    second = hw.synthesize("position_only_friction", out=tmp_path, next_test=r)
    assert second.name == "position_only_friction_next.csv" and second.sidecar["mode"] == "open_loop"
    joint = hw.diagnose([first, second], out=tmp_path / "r2", progress=False)
    assert joint.probabilities.sum() == pytest.approx(1.0, abs=1e-9)


def test_ctrl_c_stops_a_diagnosis_and_writes_nothing(tmp_path):
    rec = hw.synthesize("triple_droop_overlap_dead_time", out=tmp_path, duration=30.0)
    heard = []
    with pytest.raises(KeyboardInterrupt), interrupted_after(0.5):
        hw.diagnose(rec, out=tmp_path / "out", progress=lambda d, t, w: heard.append(d))
    assert not (tmp_path / "out").exists()
    assert not heard or heard[-1] < 100.0


def test_envelope_from_a_dict_is_the_cli_campaign(tmp_path):
    table = hw.envelope(CAMPAIGN, progress=False)
    assert len(table) == 8 and table.index.name == "run" and (table["status"] == "ok").all()
    (tmp_path / "c.toml").write_text(
        'duration = 30.0\n[sea]\nkind = "jonswap"\nhs = [0.5, 1.5]\ntp = [6.0, 9.0]\nscale = [5.0]\n[settings]\n"pto.damping" = [5000.0, 10000.0]\n'
    )
    subprocess.run([CLI, "envelope", str(tmp_path / "c.toml"), "--out", str(tmp_path / "cli")], check=True, capture_output=True)
    cli = pd.read_csv(tmp_path / "cli" / "results.csv").set_index("run")
    pd.testing.assert_frame_equal(table, cli, check_exact=True)
    from_toml = hw.envelope(tmp_path / "c.toml", progress=False)
    pd.testing.assert_frame_equal(from_toml, cli, check_exact=True)


@pytest.mark.parametrize(
    "campaign, words",
    [
        ({**CAMPAIGN, "settings": {"pto.dampng": [1.0]}}, ["unknown parameter 'pto.dampng'", "did you mean 'pto.damping'"]),
        ({**CAMPAIGN, "duration": -1.0}, ["duration = -1 s must be positive"]),
        ({**CAMPAIGN, "seas": {}}, ["unknown field `seas`"]),
        ("no/such/campaign.toml", ["no/such/campaign.toml"]),
    ],
)
def test_bad_campaigns_raise_campaign_error(campaign, words):
    with pytest.raises(hw.CampaignError) as e:
        hw.envelope(campaign, progress=False)
    for w in words:
        assert w in str(e.value), str(e.value)


def test_ctrl_c_stops_a_campaign():
    big = {**CAMPAIGN, "duration": 600.0, "sea": {**CAMPAIGN["sea"], "hs": [0.5, 1.0, 1.5, 2.0]}}
    with pytest.raises(KeyboardInterrupt), interrupted_after(0.5):
        hw.envelope(big, progress=False)


def test_envelope_on_a_dask_cluster_is_the_local_table():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            on_cluster = hw.envelope(CAMPAIGN, client=client, progress=False)
    pd.testing.assert_frame_equal(on_cluster, hw.envelope(CAMPAIGN, progress=False), check_exact=True)


def test_fmu_packages_both_versions_with_start_values(tmp_path):
    paths = hw.fmu(tmp_path, start={"pto.damping": 2500.0})
    assert [p.name for p in paths] == ["HydroWave.fmu", "HydroWave3.fmu"]
    for p in paths:
        md = read_model_description(str(p))
        start = {v.name: v.start for v in md.modelVariables}
        assert float(start["pto.damping"]) == 2500.0
    one = hw.fmu(tmp_path / "only3.fmu", version=3)
    assert read_model_description(str(one[0])).fmiVersion == "3.0"
    with pytest.raises(hw.FmuError, match="one file holds one FMI version"):
        hw.fmu(tmp_path / "x.fmu")
    with pytest.raises(hw.FmuError, match="pto.damping"):
        hw.fmu(tmp_path / "bad", start={"pto.damping": -5.0})
    (tmp_path / "a_file").write_text("")
    with pytest.raises(hw.FmuError, match="cannot make the folder"):
        hw.fmu(tmp_path / "a_file" / "sub")
    with pytest.raises(hw.FmuError, match="HydroWave packages 2 and 3"):
        hw.fmu(tmp_path / "y.fmu", version=4)
