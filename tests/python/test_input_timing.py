"""One input timing in every interface. valve_command and position_reference act at the rig's 1 ms
controller samples (the PC's DAQ), whatever the interface or communication step; pto_force acts at
once. Three cases whose inputs change half-way between samples (an open-loop +-1 V square wave, a
closed loop following an external square reference) or every sample (the closed-loop regular sea)
run through FMI 2.0 and 3.0 co-simulation (at 1 ms and at 0.25 ms steps), model exchange under
fmpy's CVODE (rtol 1e-8) and Euler, and an event-naive importer that restarts its CVODE only where
the FMU says so (as fmusim does). All stay within 1e-7 m of FMI 2.0 co-simulation (Euler within
its 3e-6 m). Without the restarts the FMU asks for, that importer fails or drifts far off.

`python tests/python/test_input_timing.py` prints the table of the largest differences."""
import os
import pathlib
import sys
import subprocess

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model, FMU2Slave

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import naive_importer  # noqa: E402
from conftest import ROOT, fmu_path  # noqa: E402

OUT = ["position", "pressure_a", "pressure_b", "command"]


def fmu3_path():
    return pathlib.Path(os.environ.get("HYDROWAVE_FMU3", ROOT / "target" / "fmu" / "HydroWave3.fmu"))


def square(stop, period, low, high, first=0.0005):
    """Edges (time, value) of a square wave starting at `high`, switching half-way between samples."""
    edges, v = [(0.0, high)], high
    for t in np.arange(first + period / 2, stop, period / 2):
        v = low if v == high else high
        edges.append((float(t), v))
    return edges


def table_of(edges, name, stop):
    """fmpy's input table for `edges`: each jump as two rows at the same time."""
    rows = [(0.0, edges[0][1])]
    for (t, v), (_, before) in zip(edges[1:], edges):
        rows += [(t, before), (t, v)]
    rows.append((stop, edges[-1][1]))
    return np.array(rows, dtype=[("time", float), (name, float)])


# name -> (start values, input name, input edges, stop time)
CASES = {
    "open-loop square wave": ({"controller.mode": 0}, "valve_command", square(2.0, 0.2, -1.0, 1.0), 2.0),
    "closed loop, square reference": ({"reference.kind": 0}, "position_reference",
                                      square(2.0, 0.4, -0.05, 0.05), 2.0),
    "closed loop, regular sea": ({}, None, [], 5.0),
}


def interfaces():
    """name -> run(case) returning (times, {output: values})."""
    f2, f3 = str(fmu_path()), str(fmu3_path())

    def fmpy_run(f, kind, **kw):
        def run(case):
            sv, name, edges, stop = CASES[case]
            inp = table_of(edges, name, stop) if name else None
            kw.setdefault("output_interval", 1e-3)
            r = simulate_fmu(f, fmi_type=kind, start_values=sv, stop_time=stop, input=inp, output=OUT, **kw)
            return r["time"], {c: r[c] for c in OUT}
        return run

    def naive(f):
        def run(case):
            sv, name, edges, stop = CASES[case]
            t, o, _ = naive_importer.simulate(f, stop, sv, edges, name)
            return t, o
        return run

    cs = dict(relative_tolerance=1e-10)
    return {
        "2.0 CS, 1 ms": fmpy_run(f2, "CoSimulation", **cs),
        "2.0 CS, 0.25 ms": fmpy_run(f2, "CoSimulation", output_interval=2.5e-4, **cs),
        "3.0 CS, 1 ms": fmpy_run(f3, "CoSimulation", **cs),
        "2.0 ME, fmpy CVODE": fmpy_run(f2, "ModelExchange", solver="CVode", relative_tolerance=1e-8),
        "3.0 ME, fmpy CVODE": fmpy_run(f3, "ModelExchange", solver="CVode", relative_tolerance=1e-8),
        "2.0 ME, restarts when told": naive(f2),
        "3.0 ME, restarts when told": naive(f3),
    }


def on_grid(times, values, stop):
    """Values at every 1 ms sample t_k (the last row at t_k: after any event there)."""
    grid = np.round(np.arange(0.0, stop + 1e-9, 1e-3), 9)
    at = {round(t, 9): i for i, t in enumerate(times)}
    rows = [at[t] for t in grid]
    return {c: v[rows] for c, v in values.items()}


def differences(case, runs):
    """Largest |position| and |pressure| difference of each interface from 2.0 CS at 1 ms."""
    stop = CASES[case][3]
    base = on_grid(*runs["2.0 CS, 1 ms"], stop)
    out = {}
    for name, (t, o) in runs.items():
        g = on_grid(t, o, stop)
        out[name] = (abs(g["position"] - base["position"]).max(),
                     max(abs(g[p] - base[p]).max() for p in ("pressure_a", "pressure_b")))
    return out


@pytest.fixture(scope="module")
def runs():
    return {case: {name: run(case) for name, run in interfaces().items()} for case in CASES}


@pytest.mark.parametrize("case", list(CASES))
def test_every_interface_agrees_with_co_simulation(runs, case):
    d = differences(case, runs[case])
    for name, (dy, dp) in d.items():
        print(f"{case}: {name}: {dy:.2e} m, {dp:.2e} Pa")
        assert dy < 1e-7 and dp < 100.0, (case, name, dy, dp)


@pytest.mark.parametrize("case", ["open-loop square wave", "closed loop, square reference"])
def test_fmpy_euler_agrees_within_its_tolerance(case):
    """fmpy's explicit Euler at 1e-5 s (first order: the first 0.5 s, the reference's first jump
    included) within its stated 3e-6 m."""
    sv, name, edges, _ = CASES[case]
    stop = 0.5
    kw = dict(start_values=sv, stop_time=stop, input=table_of(edges, name, stop), output=OUT)
    cs = simulate_fmu(str(fmu_path()), relative_tolerance=1e-10, output_interval=1e-3, **kw)
    eu = simulate_fmu(str(fmu_path()), fmi_type="ModelExchange", solver="Euler", step_size=1e-5,
                      output_interval=1e-5, **kw)
    a, b = on_grid(cs["time"], {"position": cs["position"]}, stop), on_grid(
        np.round(eu["time"], 9), {"position": eu["position"]}, stop)
    dy = abs(a["position"] - b["position"]).max()
    print(f"{case}: 2.0 ME, fmpy Euler 1e-5 s: {dy:.2e} m")
    assert dy < 3e-6


@pytest.mark.parametrize("fmu", ["2.0", "3.0"])
def test_without_the_restarts_it_asks_for_the_naive_importer_fails(fmu):
    """The counter-test: the same importer ignoring the FMU's flags keeps CVODE's history across
    the command jumps, and fails or lands far off. The flags are what keeps it right."""
    f = str(fmu_path() if fmu == "2.0" else fmu3_path())
    sv, name, edges, stop = CASES["open-loop square wave"]
    told_t, told, restarts = naive_importer.simulate(f, stop, sv, edges, name)
    # One restart per command jump that reaches the valve, not one per sample.
    assert restarts == len(edges) - 1, restarts
    try:
        t, never, _ = naive_importer.simulate(f, stop, sv, edges, name, restart="never")
    except RuntimeError as e:
        print(f"{fmu} without restarts: CVODE fails: {e}")
        return
    dy = abs(never["position"] - told["position"]).max()
    print(f"{fmu} without restarts: {dy:.2e} m off")
    assert dy > 1e-4


def test_command_is_what_the_valve_gets_in_both_interfaces():
    """A valve_command set at 10.5 ms reaches the valve at the 11 ms sample: `command` shows 0 V
    until then, in co-simulation and in model exchange alike, and the spool has not moved. In
    co-simulation the 11 ms sample is taken when the step from 11 ms starts: at 11 ms `command`
    still says what the valve had over the step just ended."""
    f = str(fmu_path())
    md = read_model_description(f)
    unzip = extract(f)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    watch = [vr["command"], vr["spool_position"]]
    cs = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier="HydroWave", instanceName="cs")
    cs.instantiate()
    cs.setupExperiment(startTime=0.0)
    cs.enterInitializationMode()
    cs.setInteger([vr["controller.mode"]], [0])
    cs.exitInitializationMode()
    t = 0.0
    for h in [1e-3] * 10 + [5e-4]:
        cs.doStep(t, h)
        t += h
    cs.setReal([vr["valve_command"]], [1.0])
    assert cs.getReal(watch) == [0.0, 0.0]
    cs.doStep(t, 5e-4)
    assert cs.getReal(watch) == [0.0, 0.0]
    cs.doStep(0.011, 1e-3)
    command, spool = cs.getReal(watch)
    assert command == 1.0 and spool > 0.0
    cs.terminate()
    cs.freeInstance()

    me = FMU2Model(guid=md.guid, unzipDirectory=unzip, modelIdentifier="HydroWave", instanceName="me")
    me.instantiate()
    me.setupExperiment(startTime=0.0)
    me.enterInitializationMode()
    me.setInteger([vr["controller.mode"]], [0])
    me.exitInitializationMode()
    info = me.newDiscreteStates()
    me.enterContinuousTimeMode()

    def event_at(t, command=None):
        """The event at `t` (the states are left as they are: only the discrete part matters)."""
        me.setTime(t)
        me.enterEventMode()
        if command is not None:
            me.setReal([vr["valve_command"]], [command])
        info = me.newDiscreteStates()
        me.enterContinuousTimeMode()
        return info

    while info[5] < 0.0105 - 1e-12:
        info = event_at(info[5])
    info = event_at(0.0105, command=1.0)
    assert not info[3], "no restart: nothing reaches the valve before 11 ms"
    assert info[5] == pytest.approx(0.011)
    assert me.getReal([vr["command"]]) == [0.0]
    info = event_at(0.011)
    assert info[3], "the command reaches the valve at 11 ms: the importer must restart"
    assert me.getReal([vr["command"]]) == [1.0]
    me.terminate()
    me.freeInstance()


if __name__ == "__main__":
    all_runs = {case: {name: run(case) for name, run in interfaces().items()} for case in CASES}
    print("| case | interface | largest position difference [m] | largest pressure difference [Pa] |")
    print("|---|---|---|---|")
    for case, r in all_runs.items():
        for name, (dy, dp) in differences(case, r).items():
            if name != "2.0 CS, 1 ms":
                print(f"| {case} | {name} | {dy:.1e} | {dp:.1e} |")


def pid_commands(t, r, y, p):
    """The controller of the model page recomputed from the reference and the position at each
    sample (kd = 0): u_k, the command taken at t_k, with the backward-difference feed-forward."""
    ts, u, integral = t[1] - t[0], np.zeros(len(t)), 0.0
    for k in range(len(t)):
        e = r[k] - y[k]
        rdot = 0.0 if k == 0 else (r[k] - r[k - 1]) / ts
        u_star = p["kp"] * e + integral + p["kff"] * rdot
        u[k] = np.clip(u_star, -10.0, 10.0)
        if abs(u_star) <= 10.0:
            integral += p["ki"] * ts * e
    return u


def test_command_means_one_thing_in_every_interface(fmu, tmp_path):
    """Closed loop on an external position_reference with feed-forward (the defaults), fmpy at
    1 ms steps: `command` at t_k is the command the valve was given over the step just ended,
    u_k-1, recomputed here from the position and the reference; the CLI writes the same numbers,
    and model exchange reads the same before its event at t_k."""
    n = 3001
    t = np.arange(n) * 1e-3
    r = 0.05 * np.sin(2 * np.pi * 0.7 * t) + 0.02 * (t >= 1.0)      # a sea with a step in it
    u = np.array(list(zip(t, r)), dtype=[("time", float), ("position_reference", float)])
    names = ["command", "reference", "tracking_error", "position"]
    cs = simulate_fmu(fmu, stop_time=t[-1], output_interval=1e-3, input=u,
                      start_values={"reference.kind": 0}, output=names)
    expected = pid_commands(t, r, cs["position"], {"kp": 500.0, "ki": 100.0, "kff": 60.0})
    held = np.concatenate([expected[:1], expected[:-1]])
    d_cs = np.max(np.abs(cs["command"] - held))
    ref_held = np.concatenate([r[:1], r[:-1]])
    d_ref = np.max(np.abs(cs["reference"] - ref_held))
    y_held = np.concatenate([cs["position"][:1], cs["position"][:-1]])
    d_err = np.max(np.abs(cs["tracking_error"] - (ref_held - y_held)))
    print(f"co-simulation: command {d_cs:.2e} V, reference {d_ref:.2e} m, tracking error {d_err:.2e} m "
          f"off the held sample; largest feed-forward jump {np.max(np.abs(np.diff(expected))):.2f} V")
    assert d_cs < 1e-6 and d_ref < 1e-12 and d_err < 1e-12

    (tmp_path / "reference.csv").write_text(
        "time,position_reference\n" + "\n".join(f"{float(a)!r},{float(b)!r}" for a, b in zip(t, r)) + "\n")
    (tmp_path / "ext.toml").write_text(
        'mode = "closed_loop"\nstop_time = 3.0\ninput_csv = "reference.csv"\n[parameters]\n"reference.kind" = 0\n')
    bin_ = os.environ.get("HYDROWAVE_BIN", str(ROOT / "target" / "release" / "hydrowave"))
    subprocess.run([bin_, "simulate", str(tmp_path / "ext.toml"), "--out", str(tmp_path / "out")],
                   check=True, capture_output=True)
    cli = np.genfromtxt(tmp_path / "out" / "ext.csv", delimiter=",", names=True)
    d_cli = np.max(np.abs(cli["command"] - cs["command"]))
    print(f"CLI against co-simulation: command {d_cli:.2e} V")
    assert d_cli < 1e-6

    me = simulate_fmu(fmu, fmi_type="ModelExchange", stop_time=t[-1], output_interval=1e-3, input=u,
                      start_values={"reference.kind": 0}, output=names)
    # fmpy records both sides of an event; the value before each sample's event is the held one.
    before = np.array([me["command"][np.flatnonzero(np.isclose(me["time"], tk, atol=1e-9))[0]] for tk in t])
    d_me = np.max(np.abs(before - held))
    print(f"model exchange (fmpy CVODE), before each sample's event: command {d_me:.2e} V")
    assert d_me < 0.01
