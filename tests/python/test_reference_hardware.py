"""The hardware of other rigs (a datasheet valve D2, a pressure-compensated one D3, a counterbalance
valve behind a float-centre valve D4) through both FMUs in fmpy, against the independent reference:
position within 0.05 mm, chamber and port pressures within 0.2 bar at every 1 ms sample, in FMI 2.0
co-simulation and model exchange and FMI 3.0 co-simulation; and on D4, co-simulation and model
exchange at a tight tolerance agree within 1e-7 m."""
import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import load_reference
from test_fmi3 import fmu3  # noqa: F401 (a fixture)

CASES = ["D2", "D3", "D4"]
INPUTS = ["valve_command", "pto_force", "position_reference"]
PRESSURES = ["pressure_a", "pressure_b", "port_pressure_a", "port_pressure_b"]
OUT = ["position"] + PRESSURES


def input_table(data):
    """The reference's input columns, as fmpy's input (a zero-order hold of each sample)."""
    names = [n for n in INPUTS if n in data.dtype.names]
    return np.array(list(zip(data["time"], *[data[n] for n in names])),
                    dtype=[("time", float)] + [(n, float) for n in names])


def worst_at_samples(result, data):
    """The largest difference per output at the reference's samples (for model exchange, the row
    after each sample's event: fmpy records both sides of it)."""
    t = result["time"]
    last = {round(tt, 9): i for i, tt in enumerate(t)}
    rows = [(k, last[round(tk, 9)]) for k, tk in enumerate(data["time"])]
    return {c: max(abs(result[c][i] - data[c][k]) for k, i in rows) for c in OUT}


def check(w, label):
    print(f"{label}: " + ", ".join(f"{k} {v:.3e}" for k, v in w.items()))
    assert w["position"] < 5e-5, (label, w)
    for c in PRESSURES:
        assert w[c] < 2e4, (label, c, w)


def run(fmu, name, fmi_type, **kw):
    meta, data = load_reference(name)
    r = simulate_fmu(fmu, fmi_type=fmi_type, start_values=meta["parameters"], stop_time=meta["stop_time"],
                     input=input_table(data), output_interval=1e-3, output=OUT, **kw)
    return r, data


@pytest.mark.parametrize("name", CASES)
def test_fmi2_co_simulation_meets_the_reference(rig_factory, name):
    """Driven by hand as an importer does: each input set at its sample, a 1 ms step."""
    meta, data = load_reference(name)
    rig = rig_factory(params=meta["parameters"], stop=meta["stop_time"])
    given = [n for n in INPUTS if n in data.dtype.names]
    rows = []
    for k in range(len(data)):
        for n in given:
            rig.set(n, data[n][k])
        rows.append(rig.get(OUT))
        if k + 1 < len(data):
            rig.slave.doStep(data["time"][k], data["time"][k + 1] - data["time"][k])
    out = np.array(rows)
    check({c: float(np.max(np.abs(out[:, i] - data[c]))) for i, c in enumerate(OUT)}, f"{name} FMI 2.0 CS")


@pytest.mark.parametrize("name", CASES)
def test_fmi2_model_exchange_meets_the_reference(fmu, name):
    r, data = run(fmu, name, "ModelExchange", solver="CVode", relative_tolerance=1e-6)
    check(worst_at_samples(r, data), f"{name} FMI 2.0 ME CVODE rtol 1e-6")


@pytest.mark.parametrize("name", CASES)
def test_fmi3_co_simulation_meets_the_reference(fmu3, name):  # noqa: F811
    r, data = run(fmu3, name, "CoSimulation")
    check(worst_at_samples(r, data), f"{name} FMI 3.0 CS")


def test_co_simulation_and_model_exchange_agree_on_the_counterbalance_valve(fmu):
    """At a tolerance where both integrators resolve the check valve's switching, the two
    interfaces give one trajectory (1e-7 m; each is about 5e-9 m from the reference there)."""
    cs, data = run(fmu, "D4", "CoSimulation", relative_tolerance=1e-8)
    me, _ = run(fmu, "D4", "ModelExchange", solver="CVode", relative_tolerance=1e-8)
    last = {round(tt, 9): i for i, tt in enumerate(me["time"])}
    at = np.array([me["position"][last[round(t, 9)]] for t in cs["time"]])
    gap = float(np.max(np.abs(at - cs["position"])))
    print(f"D4 |CS - ME| at rtol 1e-8: {gap:.3e} m")
    assert gap < 1e-7
