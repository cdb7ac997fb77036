"""One campaign run two ways, to say which a Dask task should use: the native CLI
(`hydrowave envelope --run 0`, one process per run, figures reduced in Rust) against the FMU
driven from Python with fmpy (a 1 ms communication step, the outputs the figures need read at
every step). Both run the 600 s JONSWAP sea (Hs 1.5 m, Tp 8 s, 1:5), best of three.

    python benches/fmu_vs_cli.py --fmu target/fmu/HydroWave.fmu --bin target/release/hydrowave
"""
import argparse
import json
import subprocess
import tempfile
import time
from pathlib import Path

DURATION = 600.0
SEA = {"hs": 1.5, "tp": 8.0, "scale": 5.0}


def cli_run(binary):
    campaign = f"""duration = {DURATION}
[sea]
kind = "jonswap"
hs = [{SEA['hs']}]
tp = [{SEA['tp']}]
scale = [{SEA['scale']}]
"""
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "c.toml"
        path.write_text(campaign)
        start = time.perf_counter()
        out = subprocess.run([binary, "envelope", str(path), "--out", d, "--run", "0"],
                             check=True, capture_output=True, text=True).stdout
        wall = time.perf_counter() - start
    return wall, json.loads(out)["row"].split(",")[8]


def fmu_run(fmu):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzip = extract(fmu)
    start = time.perf_counter()
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier="HydroWave",
                  instanceName="bench")
    s.instantiate()
    s.setupExperiment(startTime=0.0, stopTime=DURATION)
    s.enterInitializationMode()
    s.setInteger([vr["controller.mode"], vr["reference.kind"]], [1, 3])
    names = ["wave.height", "wave.period", "wave.scale"]
    s.setReal([vr[n] for n in names], [SEA["hs"], SEA["tp"], SEA["scale"]])
    s.exitInitializationMode()
    outs = [vr[n] for n in ["tracking_error", "valve_command", "pto_power", "hydraulic_power"]]
    n = int(round(DURATION / 1e-3))
    sq, count = 0.0, 0
    for k in range(n):
        s.doStep(k * 1e-3, 1e-3)
        e = s.getReal(outs)[0]
        if (k + 1) * 1e-3 >= 10.0:
            sq, count = sq + e * e, count + 1
    s.terminate()
    s.freeInstance()
    return time.perf_counter() - start, f"{(sq / count) ** 0.5!r}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fmu", required=True)
    ap.add_argument("--bin", required=True)
    args = ap.parse_args()
    cli = min(cli_run(args.bin) for _ in range(3))
    fmu = min(fmu_run(args.fmu) for _ in range(3))
    print(f"{'one 600 s JONSWAP run':<44} {'wall [s]':>9} {'x real time':>12}  tracking RMS [m]")
    for name, (wall, rms) in [("CLI (hydrowave envelope --run)", cli),
                              ("FMU in fmpy, 1 ms doStep + getReal", fmu)]:
        print(f"{name:<44} {wall:>9.2f} {DURATION / wall:>12.0f}  {rms}")


if __name__ == "__main__":
    main()
