"""The Python package against the CLI and against an fmpy loop, per run (issue: the API within
10 % of the CLI on the 600 s JONSWAP sea, at least 5x the fmpy co-simulation loop at 1 ms;
a diagnosis through the API costs what it costs through the CLI). Best of five (three for
the fmpy loop); prints a Markdown table.

    python benches/python_api.py --fmu target/fmu/HydroWave.fmu --bin target/release/hydrowave
"""
import argparse
import re
import subprocess
import tempfile
import time
import warnings
from pathlib import Path

import hydrowave as hw

ROOT = Path(__file__).resolve().parents[1]
SEA = hw.Jonswap(hs_m=1.5, tp_s=8.0, gamma=3.3, scale=5.0, components=200, seed=1)
DURATION = 600.0


def best(f, n=3):
    return min(f() for _ in range(n))


def cli_simulate(binary):
    """The CLI's own figure for the simulation (its wall time excluding CSV and PNG writing),
    and the whole process."""
    with tempfile.TemporaryDirectory() as d:
        start = time.perf_counter()
        out = subprocess.run([binary, "simulate", str(ROOT / "scenarios" / "jonswap_sea.toml"), "--out", d],
                             check=True, capture_output=True, text=True).stdout
        process = time.perf_counter() - start
    sim = float(re.search(r"simulated in ([0-9.]+) s wall", out).group(1))
    return sim, process


def api_simulate():
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", hw.RigWarning)  # the sea asks more than the rig gives: known
        df = hw.Rig().simulate(DURATION, reference=SEA, progress=False)
    assert len(df) == 600_001
    return time.perf_counter() - start


def fmpy_loop(fmu):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzip = extract(fmu)
    start = time.perf_counter()
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier="HydroWave", instanceName="bench")
    s.instantiate()
    s.setupExperiment(startTime=0.0, stopTime=DURATION)
    s.enterInitializationMode()
    s.setInteger([vr["controller.mode"], vr["reference.kind"]], [1, 3])
    s.exitInitializationMode()
    outs = [vr["position"], vr["tracking_error"]]
    for k in range(int(round(DURATION / 1e-3))):
        s.doStep(k * 1e-3, 1e-3)
        s.getReal(outs)
    s.terminate()
    s.freeInstance()
    return time.perf_counter() - start


def diagnosis(binary):
    with tempfile.TemporaryDirectory() as d:
        rec = hw.synthesize("valve_dead_time_m1_n0", out=d, duration=30.0)
        start = time.perf_counter()
        subprocess.run([binary, "diagnose", str(rec.path), "--out", f"{d}/cli"], check=True, capture_output=True)
        cli = time.perf_counter() - start
        start = time.perf_counter()
        hw.diagnose(rec, out=f"{d}/api", progress=False)
        api = time.perf_counter() - start
    return cli, api


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fmu", required=True)
    ap.add_argument("--bin", required=True)
    a = ap.parse_args()
    # This machine is a VM with noisy neighbours: the best of five of each, interleaved.
    runs, apis = [], []
    for _ in range(5):
        runs.append(cli_simulate(a.bin))
        apis.append(api_simulate())
    cli_sim, cli_process = min(r[0] for r in runs), min(r[1] for r in runs)
    api = min(apis)
    loop = best(lambda: fmpy_loop(a.fmu), n=3)
    d_cli, d_api = min(diagnosis(a.bin) for _ in range(2))
    print("| 600 s JONSWAP sea (Hs 1.5 m, Tp 8 s, 1:5), 1 ms output | wall, s | real time | vs API |")
    print("|---|---|---|---|")
    for name, t in [("CLI: simulation (its own figure)", cli_sim), ("CLI: whole process (CSV, PNG)", cli_process),
                    ("Python API: rig.simulate to a DataFrame", api), ("fmpy co-simulation loop, 1 ms steps", loop)]:
        print(f"| {name} | {t:.2f} | {DURATION / t:.0f}x | {t / api:.2f} |")
    print(f"\nAPI / CLI simulation: {api / cli_sim:.3f} (target <= 1.10); fmpy loop / API: {loop / api:.1f}x (target >= 5)")
    print(f"diagnosis of a 30 s recording at 1 kHz: CLI {d_cli:.2f} s, API {d_api:.2f} s ({d_api / d_cli:.2f})")


if __name__ == "__main__":
    main()
