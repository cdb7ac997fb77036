"""Writes quickstart.ipynb from the cells below (no outputs stored): edit here, then run
`python examples/notebooks/make_quickstart.py`; tests/python/api/test_notebook.py checks that the
notebook is what this script writes and that it runs clean."""
from pathlib import Path

import nbformat

CELLS = [
    ("md", """# HydroWave quick start

The electro-hydraulic wave simulator from a notebook: simulate a sea, plot it, make a recording
of a rig with a hidden effect, diagnose it, play the test the report asks for, and run a small
capability envelope. Everything runs on the same Rust core as the `hydrowave` CLI and the FMU.
Install with `pip install .` in the repository (add `tqdm` for progress bars)."""),
    ("code", """import matplotlib.pyplot as plt
import hydrowave as hw

hw.__version__"""),
    ("md", """## A rig and a sea

Parameters go by their canonical names (`hw.parameters()` lists them with units and ranges);
as keywords the first dot is an underscore. The JONSWAP sea is given at full scale and
Froude-scaled by `scale` (1:5 here), so 0.5 m becomes 0.1 m of rod travel."""),
    ("code", """rig = hw.Rig(pto_damping=5000.0)
sea = rig.simulate(120.0, reference=hw.Jonswap(hs_m=0.5, tp_s=8.0, seed=1))
print("\\n".join(sea.attrs["summary"]))
sea[["position", "reference", "pressure_a"]].describe()"""),
    ("code", """fig, (a, b) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
window = sea.loc[40:70]
a.plot(window.index, 1e3 * window["reference"], label="reference")
a.plot(window.index, 1e3 * window["position"], label="rod position", lw=1)
a.set_ylabel("position, mm"); a.legend(loc="upper right")
b.plot(window.index, 1e3 * window["tracking_error"], color="C3")
b.set_ylabel("tracking error, mm"); b.set_xlabel("time, s")
fig.suptitle("JONSWAP Hs 0.5 m, Tp 8 s at 1:5: the rig follows the sea")
plt.show()"""),
    ("md", """## A recording with a hidden effect

`hw.synthesize` runs the rig emulator: a rig whose physics the model does not know (here dry
friction), a closed-loop test with only the position measured, sensor noise, and a sidecar that
states what a lab would know, never the answer. Your own data comes in with
`hw.Recording.from_frame(df, sidecar, columns={...}, units={"position": "mm", ...})`."""),
    ("code", """rec = hw.synthesize("position_only_friction")
rec"""),
    ("code", """report = hw.diagnose(rec)
report"""),
    ("code", """print(report.verdict, "-", report.headline)
report.probabilities.head(4)"""),
    ("md", """## The next test

With the position alone, leakage and friction look alike, so the report designs a test that
tells them apart. Play it on the model first (it must stay within the stroke), then on the rig
(here the emulator again), and diagnose both recordings together. Up to two rounds."""),
    ("code", """stated = hw.Rig(rec.sidecar["parameters"])   # the rig as the sidecar states it
model_run = stated.simulate(**report.next_test_inputs())
ax = (1e3 * model_run["position"]).plot(figsize=(10, 3), title="the next test on the model")
ax.set_ylabel("position, mm"); ax.set_xlabel("time, s")
plt.show()"""),
    ("code", """recordings = [rec]
for round_ in (1, 2):
    if report.next_test is None:
        break
    recordings.append(hw.synthesize("position_only_friction", next_test=report, round=round_))
    report = hw.diagnose(recordings)
    print(f"round {round_}: {report.verdict}", report.probabilities.head(2).round(3).to_dict())
report"""),
    ("code", """print("fitted:", {k: round(v, 1) for k, v in report.fitted_parameters.items()})
print("calibrated FMU:", report.calibrated_fmu)"""),
    ("md", """## A small capability envelope

Which seas can the rig reproduce? Each run is a sea and a setting; the table has tracking,
the share of the time the reference was too fast or beyond the stroke, and the power. Pass
`client=` a `dask.distributed.Client` to run it on a cluster."""),
    ("code", """campaign = {
    "duration": 60.0,
    "sea": {"kind": "jonswap", "hs": [0.5, 1.0, 1.5, 2.0], "tp": [6.0, 10.0], "scale": [5.0]},
}
table = hw.envelope(campaign)
table[["hs_m", "tp_s", "tracking_rms_m", "too_fast_share", "beyond_stroke_share"]]"""),
    ("code", """fig, ax = plt.subplots(figsize=(7, 4))
for tp, rows in table.groupby("tp_s"):
    ax.plot(rows["hs_m"], 1e3 * rows["tracking_rms_m"], "o-", label=f"Tp {tp:g} s")
ax.axhline(1.0, color="grey", ls="--", lw=1, label="1 mm")
ax.set_yscale("log"); ax.set_xlabel("Hs at full scale, m"); ax.set_ylabel("tracking RMS, mm"); ax.legend()
ax.set_title("Tracking error over the sea states (1:5)")
plt.show()"""),
]


def notebook() -> nbformat.NotebookNode:
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    make = {"md": nbformat.v4.new_markdown_cell, "code": nbformat.v4.new_code_cell}
    nb.cells = [make[kind](text) for kind, text in CELLS]
    for k, cell in enumerate(nb.cells):
        cell["id"] = f"cell-{k:02d}"
    return nb


if __name__ == "__main__":
    path = Path(__file__).with_name("quickstart.ipynb")
    nbformat.write(notebook(), path)
    print(f"wrote {path}")
