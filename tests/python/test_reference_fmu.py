"""The FMU in fmpy against the independent reference trajectories: position within 0.05 mm and
chamber pressures within 0.2 bar at every 1 ms sample, and `command` in its one meaning (what the
valve was given over the step just ended) within 0.01 V in every mode."""
import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import load_reference

OUTPUTS = ["position", "velocity", "spool_position", "pressure_a", "pressure_b", "command", "flow_a", "flow_b",
           "piston_force"]


def run_reference(rig_factory, name):
    meta, ref = load_reference(name)
    rig = rig_factory(params=meta["parameters"], stop=meta["stop_time"])
    has_cmd = "valve_command" in ref.dtype.names
    rows = []
    n = len(ref)
    for k in range(n):
        if has_cmd:
            rig.set("valve_command", ref["valve_command"][k])
        rows.append(rig.get(OUTPUTS))
        if k + 1 < n:
            rig.slave.doStep(ref["time"][k], ref["time"][k + 1] - ref["time"][k])
            rig.t = ref["time"][k + 1]
    return ref, np.array(rows)


def previous_row(column):
    """The reference prints at row k the command taken at t_k; the FMU at t_k the one held over
    the step that ended there, the reference's row k-1 (row 0: sample 0 itself)."""
    return np.concatenate([column[:1], column[:-1]])


def worst(ref, out, names):
    w = {}
    for i, c in enumerate(names):
        want = previous_row(ref[c]) if c == "command" else ref[c]
        w[c] = float(np.max(np.abs(out[:, i] - want)))
    return w


@pytest.mark.parametrize("name", ["F1", "F2", "F3", "D1"])
def test_fmu_matches_reference(rig_factory, name):
    ref, out = run_reference(rig_factory, name)
    w = worst(ref, out, OUTPUTS)
    print(f"{name}: worst |FMU - reference|: " + ", ".join(f"{k} {v:.3e}" for k, v in w.items()))
    assert w["position"] < 5e-5, w
    assert w["pressure_a"] < 2e4, w
    assert w["pressure_b"] < 2e4, w
    # The controller's conventions match too: the command agrees to far better than a volt.
    assert w["command"] < 1e-3, w


def test_vertical_differential_cylinder_through_simulate_fmu(fmu):
    """D1 as a user runs it: fmpy's own co-simulation loop at 1 ms with the valve_command column as
    input (fmpy applies an input at a time before the step from it)."""
    meta, ref = load_reference("D1")
    u = np.array(list(zip(ref["time"], ref["valve_command"])), dtype=[("time", float), ("valve_command", float)])
    names = ["position", "pressure_a", "pressure_b", "piston_force", "command"]
    r = simulate_fmu(fmu, stop_time=meta["stop_time"], output_interval=1e-3, input=u,
                     start_values=meta["parameters"], output=names)
    assert len(r) == len(ref) and np.allclose(r["time"], ref["time"])
    out = np.column_stack([r[n] for n in names])
    w = worst(ref, out, names)
    print("D1 through simulate_fmu: " + ", ".join(f"{k} {v:.3e}" for k, v in w.items()))
    assert w["position"] < 5e-5 and w["pressure_a"] < 2e4 and w["pressure_b"] < 2e4, w
    assert w["piston_force"] < 0.05 * np.max(np.abs(ref["piston_force"])), w
    assert w["command"] < 0.01, w
