"""hydrowave.Rig and simulate: the same numbers as the CLI, references and inputs of every kind,
units, the CLI's errors, progress, Ctrl-C and a thread pool (the GIL released)."""
import os
import subprocess
import threading
import warnings
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import hydrowave as hw
from ctrl_c import interrupted_after

ROOT = Path(__file__).resolve().parents[3]
CLI = os.environ.get("HYDROWAVE_BIN", str(ROOT / "target" / "release" / "hydrowave"))


def test_keywords_and_dict_name_the_same_parameters():
    a = hw.Rig(pto_damping=2000.0, controller_kp=400.0, wave_ramp_time=5.0)
    b = hw.Rig({"pto.damping": 2000.0, "controller.kp": 400.0, "wave.ramp_time": 5.0})
    assert a.parameters == b.parameters == {"pto.damping": 2000.0, "controller.kp": 400.0, "wave.ramp_time": 5.0}
    assert "pto.damping" in repr(a)


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"parameters": {"valve.gian": 1e-4}}, ["unknown parameter 'valve.gian'", "did you mean 'valve.gain'"]),
        ({"pto_dampign": 1.0}, ["unknown parameter 'pto.dampign'", "did you mean 'pto.damping'"]),
        ({"pto_damping": -1.0}, ["'pto.damping' = -1", "outside its physical range", "[0, 1000000]"]),
        ({"cylinder_rod": 0.06}, ["cylinder.rod", "must be smaller than cylinder.bore"]),
        ({"cylinder_rod_a": 0.05}, ["cylinder.rod_a = 0.05 m", "must be smaller than cylinder.bore", "chamber A"]),
        ({"load_inclination": 2.0}, ["'load.inclination' = 2", "outside its physical range", "1.5707963267948966"]),
        ({"pto_damping": "a lot"}, ["parameter 'pto.damping' = 'a lot' is not a number"]),
        ({"valve_gain": float("nan")}, ["'valve.gain' = NaN is not a finite number"]),
    ],
)
def test_bad_parameters_raise_parameter_error_with_the_cli_message(kwargs, words):
    with pytest.raises(hw.ParameterError) as e:
        hw.Rig(**kwargs)
    assert isinstance(e.value, ValueError) and isinstance(e.value, hw.HydroWaveError)
    for w in words:
        assert w in str(e.value), str(e.value)


def test_parameters_must_be_a_mapping():
    with pytest.raises(TypeError, match="a dict of canonical name to value, not list"):
        hw.Rig([("pto.damping", 1.0)])


def test_parameter_table_has_units_defaults_and_ranges():
    p = hw.parameters()
    assert p.loc["pto.damping", "unit"] == "N.s/m"
    assert p.loc["valve.gain", "start"] > 0
    assert (p["min"] <= p["start"]).all() and (p["start"] <= p["max"]).all()


def test_regular_sea_is_the_cli_run_to_the_last_digit(tmp_path):
    out = tmp_path / "cli"
    subprocess.run([CLI, "simulate", str(ROOT / "scenarios" / "regular_sea.toml"), "--out", str(out)], check=True, capture_output=True)
    cli = pd.read_csv(out / "regular_sea.csv").set_index("time")
    df = hw.Rig().simulate(30.0, reference=hw.Regular(height_m=0.8, period_s=8.0, scale=5.0), progress=False)
    assert list(df.columns) == list(cli.columns)
    assert len(df) == len(cli) == 30001
    for c in ["position", "pressure_a", "command", "tracking_error"]:
        scale = max(np.abs(cli[c]).max(), 1e-30)
        assert np.abs(df[c].to_numpy() - cli[c].to_numpy()).max() <= 1e-9 * scale, c
    assert df.attrs["units"]["position"] == "m" and df.attrs["units"]["pressure_a"] == "Pa"
    assert df.attrs["units"]["valve_command"] == "V" and df.index.name == "time"
    assert any("tracking error" in s for s in df.attrs["summary"])


def test_step_follows_the_paper_step_and_jonswap_is_seeded():
    df = hw.Rig({"initial.position": -0.185}).simulate(4.0, reference=hw.Step(size_m=0.37, time_s=0.1), progress=False)
    assert df["position"].iloc[0] == pytest.approx(-0.185, abs=1e-9)
    assert df["position"].iloc[-1] == pytest.approx(0.185, abs=2e-3)
    a = hw.Rig().simulate(20.0, reference=hw.Jonswap(hs_m=0.5, seed=3), output_interval=0.01, progress=False)
    b = hw.Rig().simulate(20.0, reference=hw.Jonswap(hs_m=0.5, seed=3), output_interval=0.01, progress=False)
    c = hw.Rig().simulate(20.0, reference=hw.Jonswap(hs_m=0.5, seed=4), output_interval=0.01, progress=False)
    assert np.array_equal(a["reference"], b["reference"])
    assert not np.array_equal(a["reference"], c["reference"])
    assert len(a) == 2001


def test_open_loop_inputs_of_every_kind():
    rig = hw.Rig()
    step = rig.simulate(0.06, valve_command=hw.CommandStep(0.01, 0.0, 5.0), progress=False)
    # The paper's valve step: the spool reaches half its stroke (5 V of 10 V) within 60 ms.
    assert step["spool_position"].iloc[-1] == pytest.approx(0.5e-3, rel=0.02)
    assert step["valve_command"].loc[0.005] == 0.0 and step["valve_command"].loc[0.02] == 5.0
    const = rig.simulate(0.05, valve_command=1.0, progress=False)
    assert (const["valve_command"] == 1.0).all()
    sine = rig.simulate(1.0, valve_command=hw.Sine(2.0, 0.5), pto_force=hw.CommandStep(0.5, 0.0, 500.0), progress=False)
    assert sine["valve_command"].max() == pytest.approx(2.0, rel=1e-3)
    assert sine["pto_force"].loc[0.4] == 0.0 and sine["pto_force"].loc[0.6] == 500.0
    t = np.array([0.0, 0.01, 0.02])
    held = rig.simulate(0.03, valve_command=hw.Series(np.array([0.0, 3.0, -3.0]), time=t), progress=False)
    assert held["valve_command"].loc[0.015] == 3.0 and held["valve_command"].loc[0.025] == -3.0


def test_a_series_reference_from_a_pandas_column():
    t = np.linspace(0.0, 4.0, 401)
    frame = pd.DataFrame({"t": t, "x": 0.02 * np.sin(2 * np.pi * 0.5 * t)})
    df = hw.Rig().simulate(4.0, reference=hw.Series(frame, column="x", time="t"), progress=False)
    assert np.abs(df["position_reference"].to_numpy()[::10] - frame["x"].to_numpy()).max() < 1e-12
    # `reference` is the sample the controller followed over the interval that ended at the row.
    given = df["position_reference"].to_numpy()
    assert np.array_equal(df["reference"].to_numpy(), np.concatenate([given[:1], given[:-1]]))
    assert df["tracking_error"].abs().max() < 2e-3
    by_index = hw.Series(frame.set_index("t")["x"])
    assert np.array_equal(by_index.time, t)


@pytest.mark.parametrize(
    "call, kind, words",
    [
        (lambda r: r.simulate(1.0), hw.ScenarioError, ["say how the valve is driven"]),
        (lambda r: r.simulate(1.0, reference=hw.Regular(), valve_command=1.0), hw.ScenarioError, ["not both"]),
        (lambda r: r.simulate(1.0, reference=1.0), hw.ScenarioError, ["give a Step, Regular, Jonswap or Series"]),
        (lambda r: r.simulate(-1.0, valve_command=1.0), hw.ScenarioError, ["stop_time = -1 s must be positive"]),
        (lambda r: r.simulate(1.0, valve_command="5 V"), hw.ScenarioError, ["valve_command = '5 V'"]),
        (lambda r: r.simulate(1.0, reference=hw.Regular(height_m=99.0)), hw.ParameterError, ["wave.height", "outside its physical range"]),
        (lambda r: hw.Series([1.0, 2.0], time=[0.0, 0.0]), hw.ScenarioError, ["time[1] = 0.0 s does not increase"]),
        (lambda r: hw.Series([1.0, np.nan], time=[0.0, 1.0]), hw.ScenarioError, ["value 1 (at 1.0 s) is not a finite number"]),
        (lambda r: hw.Series([1.0, 2.0]), TypeError, ["sample times"]),
    ],
)
def test_bad_simulations_say_what_to_change(call, kind, words):
    with pytest.raises(kind) as e:
        call(hw.Rig())
    for w in words:
        assert w in str(e.value), str(e.value)


def test_contradicting_mode_is_refused():
    with pytest.raises(hw.ScenarioError, match="controller.mode = 0 contradicts"):
        hw.Rig({"controller.mode": 0}).simulate(1.0, reference=hw.Regular())


def test_the_cli_warnings_arrive_as_rig_warnings():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        df = hw.Rig().simulate(12.0, reference=hw.Regular(height_m=3.0, period_s=4.0), progress=False)
    texts = [str(w.message) for w in caught if issubclass(w.category, hw.RigWarning)]
    assert texts and texts == df.attrs["warnings"]
    assert any("faster than the rig" in t or "beyond the stroke" in t for t in texts)


def test_progress_callback_hears_the_simulated_time():
    heard = []
    hw.Rig().simulate(5.0, reference=hw.Regular(), progress=lambda done, total, what: heard.append((done, total)))
    assert heard and all(t == 5.0 for _, t in heard)
    assert [d for d, _ in heard] == sorted(d for d, _ in heard) and heard[-1][0] >= 4.0


def test_ctrl_c_stops_a_long_run_and_the_next_run_is_clean():
    rig = hw.Rig()
    heard = []
    with pytest.raises(KeyboardInterrupt), interrupted_after(0.3):
        rig.simulate(20_000.0, reference=hw.Jonswap(), output_interval=0.1, progress=lambda d, t, w: heard.append(d))
    # It stopped early: far from the 20000 s asked for.
    assert heard and heard[-1] < 20_000.0
    again = rig.simulate(1.0, reference=hw.Regular(), progress=False)
    assert len(again) == 1001


def test_a_thread_pool_runs_simulations_with_the_gil_released():
    seeds = [1, 2, 3, 4]

    def run(seed):
        return hw.Rig().simulate(60.0, reference=hw.Jonswap(hs_m=0.5, seed=seed), output_interval=0.01, progress=False)

    alone = [run(s) for s in seeds]
    with ThreadPoolExecutor(max_workers=2) as pool:
        pooled = list(pool.map(run, seeds))
    for a, b in zip(alone, pooled):
        assert np.array_equal(a["position"].to_numpy(), b["position"].to_numpy())
    # While a run works on another thread, this thread runs Python: the run does not hold the GIL.
    done = threading.Event()
    worker = threading.Thread(target=lambda: (run(9), done.set()))
    spins = 0
    worker.start()
    while not done.is_set():
        spins += 1
    worker.join()
    assert spins > 10_000, spins


def test_an_mhkit_sea_drives_the_rig_as_a_series():
    from mhkit.wave.resource import jonswap_spectrum, surface_elevation

    scale = 5.0
    f = np.linspace(0.02, 0.5, 400)
    spectrum = jonswap_spectrum(f, 8.0, 0.5)
    t_full = np.arange(0.0, 60.0 * np.sqrt(scale), 0.05)
    eta = surface_elevation(spectrum, t_full, seed=1).iloc[:, 0].to_numpy()
    # Froude scaling to the rig: lengths / scale, times / sqrt(scale).
    reference = hw.Series(eta / scale, time=t_full / np.sqrt(scale))
    df = hw.Rig({"initial.position": reference.values[0]}).simulate(50.0, reference=reference, progress=False)
    expected = np.interp(df.index.to_numpy(), reference.time, reference.values)
    assert np.abs(df["position_reference"].to_numpy() - expected).max() < 1e-12
    assert df["tracking_error"].abs().max() < 5e-3 and df["position"].abs().max() > 0.01
