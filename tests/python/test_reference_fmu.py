"""The FMU in fmpy against the independent reference trajectories: position within 0.05 mm and
chamber pressures within 0.2 bar at every 1 ms sample."""
import numpy as np
import pytest

from conftest import load_reference

OUTPUTS = ["position", "velocity", "spool_position", "pressure_a", "pressure_b", "command", "flow_a", "flow_b"]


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


@pytest.mark.parametrize("name", ["F1", "F2", "F3"])
def test_fmu_matches_reference(rig_factory, name):
    ref, out = run_reference(rig_factory, name)
    worst = {c: float(np.max(np.abs(out[:, i] - ref[c]))) for i, c in enumerate(OUTPUTS)}
    print(f"{name}: worst |FMU - reference|: " + ", ".join(f"{k} {v:.3e}" for k, v in worst.items()))
    assert worst["position"] < 5e-5, worst
    assert worst["pressure_a"] < 2e4, worst
    assert worst["pressure_b"] < 2e4, worst
    # The controller's conventions match too: the command agrees to far better than a volt.
    assert worst["command"] < 1e-3, worst
