"""hydrowave.Recording: any column names, bar and mm converted, and the CLI's unit checks."""
import json

import numpy as np
import pandas as pd
import pytest

import hydrowave as hw

SIDECAR = {"format": "hydrowave-recording/1", "mode": "open_loop", "parameters": {"pto.damping": 2000.0}}


def si_frame(n=200):
    t = np.arange(n) * 2e-3
    return pd.DataFrame(
        {
            "time": t,
            "position": 0.01 * np.sin(t),
            "valve_command": np.sin(5 * t),
            "pressure_a": 5e6 + 1e5 * np.cos(t),
        }
    )


def test_a_logger_frame_with_its_own_names_and_units_is_the_si_recording():
    si = si_frame()
    logger = pd.DataFrame(
        {
            "Zeit [ms]": si["time"] * 1e3,
            "x [mm]": si["position"] * 1e3,
            "U_cmd": si["valve_command"],
            "pA [bar]": si["pressure_a"] / 1e5,
            "operator notes": "none",
        }
    )
    r = hw.Recording.from_frame(
        logger,
        SIDECAR,
        columns={"Zeit [ms]": "time", "x [mm]": "position", "U_cmd": "valve_command", "pA [bar]": "pressure_a"},
        units={"time": "ms", "position": "mm", "pressure_a": "bar"},
        name="logger",
    )
    expected = hw.Recording({c: si[c].to_numpy() for c in si.columns}, SIDECAR)
    assert r.rows == expected.rows == 200
    for c in si.columns:
        assert np.allclose(r.columns[c], expected.columns[c], rtol=1e-12, atol=1e-15), c
    assert "operator notes" not in r.columns
    frame = r.to_frame()
    assert frame.index.name == "time" and frame.attrs["units"]["pressure_a"] == "Pa"


def test_time_as_the_index_and_every_unit_factor():
    si = si_frame().set_index("time")
    r = hw.Recording.from_frame(si, SIDECAR)
    assert np.array_equal(r.columns["time"], si.index.to_numpy())
    assert hw.recording.factor("pressure_a", "psi") == pytest.approx(6894.757, rel=1e-6)
    assert hw.recording.factor("position", "cm") == 1e-2
    assert hw.recording.factor("time", "min") == 60.0


@pytest.mark.parametrize(
    "change, words",
    [
        (lambda f: f.assign(pressure_a=f["pressure_a"] / 1e5), ["column 'pressure_a'", "in bar", "pascals"]),
        (lambda f: f.assign(position=f["position"] * 1e3), ["'position'"]),
        (lambda f: f.drop(columns="valve_command"), ["required column 'valve_command' is missing"]),
        (lambda f: f.assign(time=f["time"][::-1].to_numpy()), ["'time'", "does not increase"]),
        (lambda f: f.iloc[:5], ["5 data rows; a recording needs at least 10"]),
    ],
)
def test_the_cli_checks_apply_to_frames(change, words):
    with pytest.raises(hw.RecordingError) as e:
        hw.Recording.from_frame(change(si_frame()), SIDECAR, name="rig log")
    assert isinstance(e.value, ValueError)
    for w in words:
        assert w in str(e.value), str(e.value)
    assert "rig log" in str(e.value)


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"units": {"pressure_a": "atm"}}, ["unit 'atm' is not one of Pa, kPa, bar", "a Pa channel"]),
        ({"units": {"position": "bar"}}, ["unit 'bar' is not one of m, mm"]),
        ({"units": {"presure_a": "bar"}}, ["'presure_a' is not a channel", "did you mean 'pressure_a'"]),
        ({"columns": {"x": "positon"}}, ["did you mean 'position'"]),
    ],
)
def test_wrong_units_and_channel_names_are_refused(kwargs, words):
    with pytest.raises(hw.RecordingError) as e:
        hw.Recording.from_frame(si_frame(), SIDECAR, **kwargs)
    for w in words:
        assert w in str(e.value), str(e.value)


def test_only_a_frame_is_a_frame():
    with pytest.raises(TypeError, match="a pandas DataFrame, not ndarray"):
        hw.Recording.from_frame(np.zeros((3, 3)), SIDECAR)


def test_missing_samples_are_missing_and_a_bad_sidecar_is_named():
    f = si_frame()
    f.loc[10:12, "pressure_a"] = np.nan
    assert hw.Recording.from_frame(f, SIDECAR).rows == 200
    with pytest.raises(hw.RecordingError, match="mode"):
        hw.Recording.from_frame(f, {"format": "hydrowave-recording/1", "mode": "sideways"})


def test_a_recording_file_reads_as_the_cli_reads_it(tmp_path):
    si_frame().to_csv(tmp_path / "r.csv", index=False)
    (tmp_path / "r.json").write_text(json.dumps(SIDECAR))
    r = hw.Recording.read(tmp_path / "r.csv")
    assert r.rows == 200 and r.sidecar["mode"] == "open_loop" and r.name == "r.csv"
    (tmp_path / "bad.csv").write_text("time;position;valve_command\n0;0;0\n")
    (tmp_path / "bad.json").write_text(json.dumps(SIDECAR))
    with pytest.raises(hw.RecordingError, match="separated by ';'"):
        hw.Recording.read(tmp_path / "bad.csv")


def test_a_recording_written_reads_back_as_it_was_and_the_cli_reads_it(tmp_path):
    f = si_frame()
    f.loc[10:12, "pressure_a"] = np.nan
    r = hw.Recording.from_frame(f, SIDECAR, name="made")
    csv = r.write(tmp_path / "sub" / "made.csv")
    back = hw.Recording.read(csv)
    assert back.rows == r.rows and back.sidecar == r.sidecar
    for c, v in r.columns.items():
        np.testing.assert_array_equal(back.columns[c], v)
    with pytest.raises(ValueError, match="must end in .csv"):
        r.write(tmp_path / "made.txt")
