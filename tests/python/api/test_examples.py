"""The package's examples run as a user runs them, and every public name has a docstring."""
import inspect
import runpy
from pathlib import Path

import hydrowave as hw

ROOT = Path(__file__).resolve().parents[3]


def test_tdms_example_reads_a_labview_log_and_diagnoses_it(tmp_path):
    example = runpy.run_path(str(ROOT / "examples" / "tdms_recording.py"))
    report = example["main"](tmp_path)
    assert report.verdict == "named" and report.named_effects == ["valve_dead_time"]
    rec = example["read_log"](tmp_path / "rig_log.tdms", report_sidecar(tmp_path))
    # mm and bar in the log, SI in the recording.
    assert abs(rec.columns["position"]).max() < 0.25 and rec.columns["pressure_a"].max() > 1e5


def test_faster_example_calibrates_a_real_rig_on_one_half_and_predicts_the_other(tmp_path):
    """The real fatigue rig (examples/faster): every rig value uncertain, calibrated on the first
    half; the second half, never seen, is predicted better with what was learned."""
    import hashlib

    csv = ROOT / "examples" / "faster" / "faster.csv"
    assert hashlib.sha256(csv.read_bytes()).hexdigest().startswith("fceef225f7cb83ea")
    example = runpy.run_path(str(ROOT / "examples" / "faster" / "faster.py"))
    report, table = example["main"](tmp_path)
    position = table[table.channel == "position"].iloc[0]
    assert position.learned_rms < 0.5 * position.stated_rms, position
    # A calibration is a value the data chose, never the middle of a declared range.
    ranges = example["UNCERTAIN"]
    for name, value in report.calibrated_parameters.items():
        lo, hi = ranges[name]
        assert abs(value - 0.5 * (lo + hi)) > 0.01 * (hi - lo), (name, value)
    # Every declared value is accounted for: calibrated, undetermined, or held at a bound.
    import json

    d = json.loads(report.to_json())
    accounted = [*d["calibrated_parameters"], *(u["name"] for u in d["undetermined_parameters"]),
                 *(h["name"] for h in d["declared_values_at_bound"])]
    assert sorted(accounted) == sorted(ranges), accounted


def report_sidecar(folder):
    import json

    return json.loads(next((folder / "synth").glob("*.json")).read_text())


def test_every_public_name_is_documented_and_the_stub_is_installed():
    for name in hw.__all__:
        obj = getattr(hw, name)
        if inspect.isclass(obj) or inspect.isfunction(obj):
            assert inspect.getdoc(obj), name
    for method in [hw.Rig.simulate, hw.Report.to_html, hw.Report.next_test_inputs, hw.Recording.from_frame]:
        assert inspect.getdoc(method)
    package = Path(hw.__file__).parent
    assert (package / "_core.pyi").exists() and (package / "py.typed").exists()
    assert "units" in inspect.getdoc(hw.Rig.simulate)
