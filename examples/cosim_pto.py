"""Rig + third-party PTO in two co-simulation engines, from one shipped SSP.

Builds the pythonfmu PTO (examples/pto/HydraulicPTO.py) into an FMU, packs it with HydroWave.fmu
and examples/rig_pto/SystemStructure.ssd into an .ssp, runs it in libcosim (libcosimpy) and in
fmpy's SSP simulation, and plots position, PTO force and power.

Usage: python examples/cosim_pto.py [--fmu target/fmu/HydroWave.fmu] [--mode hydraulic|damper]
"""
import os
import pathlib
import shutil
import sys
import tempfile

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from rigpto import build_pto_fmu, build_ssp, run_fmpy, run_libcosim  # noqa: E402


def main():
    import argparse

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--fmu", default=os.environ.get("HYDROWAVE_FMU", "target/fmu/HydroWave.fmu"))
    ap.add_argument("--out", default="out/cosim")
    ap.add_argument("--stop-time", type=float, default=30.0)
    ap.add_argument("--mode", choices=["hydraulic", "damper"], default="hydraulic")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        pto = build_pto_fmu(tmp)
        ssp = build_ssp(args.fmu, pto, out / f"rig_pto_{args.mode}.ssp", args.mode)
        shutil.copy(pto, out / "HydraulicPTO.fmu")
    a = run_libcosim(ssp, args.stop_time, 1e-3)
    b = run_fmpy(ssp, args.stop_time, 1e-3)
    fig, ax = plt.subplots(3, 1, figsize=(11, 9), sharex=True)
    for res, name, style in [(a, "libcosim", "b-"), (b, "fmpy.ssp", "r--")]:
        ax[0].plot(res["time"], 1e3 * res["position"], style, label=name)
        ax[1].plot(res["time"], res["pto_force"], style, label=name)
        ax[2].plot(res["time"], res["pto_power"], style, label=name)
    ax[0].set_ylabel("position [mm]")
    ax[1].set_ylabel("PTO force [N]")
    ax[2].set_ylabel("PTO power [W]")
    ax[2].set_xlabel("time [s]")
    ax[0].legend()
    fig.suptitle(f"HydroWave rig + pythonfmu PTO ({args.mode}), 1 ms coupling")
    fig.tight_layout()
    fig.savefig(out / f"cosim_{args.mode}.png", dpi=100)
    dev = np.max(np.abs(a["position"] - b["position"]))
    print(f"libcosim vs fmpy.ssp: max position difference {dev:.3e} m; "
          f"mean PTO power {np.mean(a['pto_power']):.1f} W (libcosim), {np.mean(b['pto_power']):.1f} W (fmpy)")
    print(f"wrote {out / f'cosim_{args.mode}.png'} and {ssp}")


if __name__ == "__main__":
    main()
