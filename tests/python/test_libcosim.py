"""The same FMU under libcosim (Open Simulation Platform, built on FMI Library) through
libcosimpy: it loads, runs at 1 ms steps and gives fmpy's trajectory."""
import numpy as np
from fmpy import simulate_fmu
from libcosimpy.CosimEnums import CosimExecutionState
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

NS = 1_000_000_000


def test_runs_under_libcosim_like_under_fmpy(fmu, md):
    log_output_level(CosimLogLevel.WARNING)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    ex = CosimExecution.from_step_size(step_size=int(1e-3 * NS))
    slave = CosimLocalSlave(fmu_path=fmu, instance_name="rig")
    idx = ex.add_local_slave(local_slave=slave)
    assert idx >= 0
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    assert ex.real_initial_value(idx, vr["pto.damping"], 5000.0)
    assert ex.simulate_until(target_time=int(12.0 * NS))
    assert ex.status().state != CosimExecutionState.ERROR.value
    pos, err = obs.last_real_values(slave_index=idx, variable_references=[vr["position"], vr["tracking_error"]])

    res = simulate_fmu(fmu, stop_time=12.0, step_size=1e-3, output_interval=1e-3,
                       start_values={"pto.damping": 5000.0}, output=["position", "tracking_error"])
    print(f"libcosim position at 12 s {pos:.9f} m, fmpy {res['position'][-1]:.9f} m")
    assert abs(pos - res["position"][-1]) < 1e-9
    assert abs(err) < 0.0225 * 0.08
