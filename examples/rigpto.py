"""Builds and runs the rig + third-party PTO system: the PTO FMU with pythonfmu, the .ssp archive,
and the two co-simulation engines (libcosim through libcosimpy, fmpy's SSP simulation)."""
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
SSV_NS = {"ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
NS = 1_000_000_000


def build_pto_fmu(out_dir):
    """The PTO FMU, built from examples/pto/HydraulicPTO.py with pythonfmu (never committed)."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    exe = pathlib.Path(sys.executable).with_name("pythonfmu")
    subprocess.run([str(exe), "build", "-f", str(HERE / "pto" / "HydraulicPTO.py"), "-d", str(out_dir)],
                   check=True, stdout=subprocess.DEVNULL)
    return out_dir / "HydraulicPTO.fmu"


def build_ssp(rig_fmu, pto_fmu, ssp_path, pto_mode="hydraulic"):
    """Packs SystemStructure.ssd, both FMUs and the parameter sets into one .ssp."""
    with zipfile.ZipFile(ssp_path, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(HERE / "rig_pto" / "SystemStructure.ssd", "SystemStructure.ssd")
        z.write(rig_fmu, "resources/HydroWave.fmu")
        z.write(pto_fmu, "resources/HydraulicPTO.fmu")
        z.write(HERE / "rig_pto" / "rig.ssv", "resources/rig.ssv")
        z.write(HERE / "rig_pto" / f"pto_{pto_mode}.ssv", "resources/pto.ssv")
    return ssp_path


class _Param:
    def __init__(self, name, value):
        self.name, self.value = name, value


class _ParamSet:
    def __init__(self, parameters):
        self.parameters = parameters


def _ssv_parameters(ssp_path, component, member):
    with zipfile.ZipFile(ssp_path) as z:
        root = ET.fromstring(z.read(member))
    out = []
    for p in root.findall("ssv:Parameters/ssv:Parameter", SSV_NS):
        (typed,) = list(p)
        value = typed.get("value")
        value = int(value) if typed.tag.endswith("Integer") else float(value)
        out.append(_Param(f"{component}.{p.get('name')}", value))
    return out


def run_fmpy(ssp_path, stop_time, step):
    """fmpy's SSP master. It reads the SSD's connections; its parameter_set argument takes the
    same .ssv files, named with the component as prefix."""
    from fmpy.ssp.simulation import simulate_ssp

    params = _ParamSet(_ssv_parameters(ssp_path, "rig", "resources/rig.ssv")
                       + _ssv_parameters(ssp_path, "pto", "resources/pto.ssv"))
    res = simulate_ssp(str(ssp_path), stop_time=stop_time, step_size=step, parameter_set=params)
    # fmpy records after each step: row k holds the values at time[k] + step. Its time is summed
    # step by step and may run one step past stop_time.
    n = int(round(stop_time / step))
    return {"time": res["time"][:n] + step, "position": res["rig.position"][:n], "velocity": res["rig.velocity"][:n],
            "pto_force": res["rig.pto_force"][:n], "pto_power": res["rig.pto_power"][:n]}


def run_libcosim(ssp_path, stop_time, step, extra=()):
    """libcosim (OSP) loads the same .ssp, parameter bindings included; a last-value observer
    reads the outputs after every step."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_ssp_file(ssp_path=str(ssp_path), step_size=int(round(step * NS)))
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    rig = ex.slave_index_from_instance_name("rig")
    pto = ex.slave_index_from_instance_name("pto")
    rig_vars = {v.name.decode(): v.reference for v in ex.slave_variables(rig)}
    pto_vars = {v.name.decode(): v.reference for v in ex.slave_variables(pto)}
    names = ["position", "velocity", "pto_force", "pto_power"]
    n = int(round(stop_time / step))
    out = {k: np.empty(n) for k in ["time"] + names + list(extra)}
    for k in range(n):
        if not ex.step():
            raise RuntimeError(f"libcosim step {k} failed")
        vals = obs.last_real_values(slave_index=rig, variable_references=[rig_vars[v] for v in names])
        out["time"][k] = (k + 1) * step
        for name, v in zip(names, vals):
            out[name][k] = v
        if extra:
            pv = obs.last_real_values(slave_index=pto, variable_references=[pto_vars[v] for v in extra])
            for name, v in zip(extra, pv):
                out[name][k] = v
    return out
