"""Speed by interface: the same 30 s irregular sea (closed loop, JONSWAP Hs 1.5 m, Tp 7 s, 1:5)
through FMI 2.0 co-simulation, FMI 3.0 co-simulation, and model exchange under fmpy's CVODE
(2.0 and 3.0), each recorded at every 1 ms sample. Accuracy is the largest position difference
from a co-simulation run at rtol 1e-10. Best of three wall times.

    python benches/interfaces.py --fmu target/fmu/HydroWave.fmu --fmu3 target/fmu/HydroWave3.fmu
"""
import argparse
import time

import numpy as np
from fmpy import simulate_fmu

STOP = 30.0
SEA = {"reference.kind": 3, "wave.height": 1.5, "wave.period": 7.0}


def run(fmu, fmi_type="CoSimulation", **kw):
    return simulate_fmu(fmu, fmi_type=fmi_type, stop_time=STOP, output_interval=1e-3, start_values=SEA,
                        output=["position"], **kw)


def at_samples(r):
    """The last row at each 1 ms sample (model exchange records events twice)."""
    _, last = np.unique(r["time"][::-1], return_index=True)
    return r[len(r) - 1 - last]["position"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fmu", required=True)
    ap.add_argument("--fmu3", required=True)
    args = ap.parse_args()
    fine = at_samples(run(args.fmu, relative_tolerance=1e-10))
    cases = [
        ("FMI 2.0 co-simulation (own solver, rtol 1e-4)", args.fmu, "CoSimulation", {}),
        ("FMI 3.0 co-simulation (own solver, rtol 1e-4)", args.fmu3, "CoSimulation", {}),
        ("FMI 2.0 model exchange, fmpy CVODE rtol 1e-5", args.fmu, "ModelExchange", {"solver": "CVode"}),
        ("FMI 2.0 model exchange, fmpy CVODE rtol 1e-8", args.fmu, "ModelExchange",
         {"solver": "CVode", "relative_tolerance": 1e-8}),
        ("FMI 3.0 model exchange, fmpy CVODE rtol 1e-5", args.fmu3, "ModelExchange", {"solver": "CVode"}),
    ]
    print(f"{'30 s JONSWAP sea, 1 ms outputs':<50} {'wall [s]':>9} {'x real time':>12} {'max |dy| [m]':>13}")
    for name, fmu, kind, kw in cases:
        best, out = float("inf"), None
        for _ in range(3):
            t = time.perf_counter()
            out = run(fmu, kind, **kw)
            best = min(best, time.perf_counter() - t)
        err = float(np.max(np.abs(at_samples(out) - fine)))
        print(f"{name:<50} {best:>9.2f} {STOP / best:>12.0f} {err:>13.2e}")


if __name__ == "__main__":
    main()
