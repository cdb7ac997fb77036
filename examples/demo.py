"""The default regular sea through the FMU with fmpy: CSV, PNG and a summary.

Usage: python examples/demo.py --fmu target/fmu/HydroWave.fmu --out out/demo
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.util import write_csv  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--fmu", required=True)
    ap.add_argument("--out", default="out/demo")
    ap.add_argument("--stop-time", type=float, default=30.0)
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    md = read_model_description(args.fmu)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    res = simulate_fmu(args.fmu, stop_time=args.stop_time, step_size=1e-3, output_interval=1e-3, output=outputs)
    write_csv(str(out / "regular_sea.csv"), res)

    t = res["time"]
    ramp = 10.0
    after = t >= ramp
    amp = 0.8 / 5 / 2
    e = res["tracking_error"][after]
    rms, emax = np.sqrt(np.mean(e**2)), np.max(np.abs(e))

    fig, ax = plt.subplots(4, 1, figsize=(12, 11), sharex=True)
    # The reference is drawn wide and light, the position thin on top: both stay visible.
    ax[0].plot(t, 1e3 * res["reference"], "-", color="#f4a0a0", lw=4, label="reference")
    ax[0].plot(t, 1e3 * res["position"], "b-", lw=1.2, label="position")
    ax[0].set_ylabel("position [mm]")
    ax[1].plot(t, 1e3 * res["tracking_error"], "r-", lw=1, label="reference - position")
    ax[1].axvline(ramp, color="0.5", ls=":", lw=1)
    ax[1].set_ylabel("tracking error [mm]")
    ax[2].plot(t, res["command"], "k-", label="command")
    ax[2].set_ylabel("valve command [V]")
    for name, c in [("pressure_a", "b"), ("pressure_b", "r"), ("supply_pressure", "g")]:
        ax[3].plot(t, 1e-5 * res[name], c + "-", label=name)
    ax[3].set_ylabel("pressure [bar]")
    ax[3].set_xlabel("time [s]")
    for a in ax:
        # Legends in the margin, never over the data.
        a.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
        a.grid(alpha=0.3)
    fig.suptitle("HydroWave FMU in fmpy: regular sea H 0.8 m, T 8 s (full scale), 1:5")
    fig.tight_layout()
    fig.savefig(out / "regular_sea.png", dpi=100)

    print(f"wrote {out / 'regular_sea.csv'} and {out / 'regular_sea.png'}")
    print(f"tracking error after the {ramp:.0f} s ramp: RMS {1e3 * rms:.3f} mm ({100 * rms / amp:.2f} % of the "
          f"{1e3 * amp:.0f} mm amplitude), max {1e3 * emax:.3f} mm ({100 * emax / amp:.2f} %)")
    print(f"PTO mean power {np.mean(res['pto_power'][after]):.1f} W, "
          f"hydraulic power drawn {np.mean(res['hydraulic_power'][after]):.1f} W, "
          f"peak command {np.max(np.abs(res['command'])):.2f} V")


if __name__ == "__main__":
    main()
