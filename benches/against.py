"""Two builds side by side, interleaved on one machine (`scripts/bench --against REV`): the
machine is a shared VM whose speed drifts by tens of per cent over minutes, so only ratios
measured in the same minutes say anything. Per repetition, in alternating order:

- the 600 s JONSWAP sea (Hs 1.5 m, Tp 8 s, 1:5) through the FMI 2.0 C API, 1 ms fmi2DoStep
  (benches/c/sea_rtf.c loads each build's shared library);
- `hydrowave simulate` of the same sea as a whole process (CSV and plots), against the
  simulation time it reports;
- this build's Python API (`Rig.simulate`) against an fmpy co-simulation loop on its FMU;

and once per build, the diagnosis of synthetic recordings (wall time and verdict, beside the
target set for each: a 30 s recording at 1 kHz with an effect of the vocabulary, one whose
residual needs discovery, a 5 s recording at 100 Hz, a 600 s recording), of the first half of
the real fatigue rig's log (`--faster`), and of every recording of the independent tiers
(`--tiers DIR ...`: per build the slowest, the median and the total).

    python benches/against.py --old DIR --new DIR --harness EXE [--reps 5] [--faster] [--tiers DIR ...]

DIR holds a build: libhydrowave.so, the hydrowave binary and modelDescription.xml.
"""
import argparse
import re
import statistics
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from pathlib import Path

SEA = {"reference.kind": 3, "wave.height": 1.5, "wave.period": 8.0}
DURATION = 600.0
ROOT = Path(__file__).resolve().parents[1]


class Build:
    def __init__(self, name, folder):
        self.name = name
        self.folder = Path(folder)
        md = ET.parse(self.folder / "modelDescription.xml").getroot()
        self.guid = md.get("guid")
        self.vr = {v.get("name"): v.get("valueReference") for v in md.iter("ScalarVariable")}
        self.integer = {v.get("name") for v in md.iter("ScalarVariable") if v.find("Integer") is not None}

    def c_api(self, harness):
        args = [str(harness), str(self.folder / "libhydrowave.so"), self.guid, str(DURATION), self.vr["position"]]
        args += [f"{'i' if k in self.integer else ''}{self.vr[k]}={v}" for k, v in SEA.items()]
        out = subprocess.run(args, check=True, capture_output=True, text=True).stdout.split()
        return DURATION / float(out[1]), float(out[3])

    def cli(self):
        with tempfile.TemporaryDirectory() as d:
            start = time.perf_counter()
            out = subprocess.run([str(self.folder / "hydrowave"), "simulate",
                                  str(ROOT / "scenarios" / "jonswap_sea.toml"), "--out", d],
                                 check=True, capture_output=True, text=True).stdout
            process = time.perf_counter() - start
        return process, float(re.search(r"simulated in ([0-9.]+) s wall", out).group(1))

    def diagnose(self, recording, out):
        start = time.perf_counter()
        first = subprocess.run([str(self.folder / "hydrowave"), "diagnose", str(recording), "--out", str(out)],
                               check=True, capture_output=True, text=True).stdout.splitlines()[0]
        return time.perf_counter() - start, first.split(":")[1].strip()


def python_api_against_fmpy(fmu):
    """fmpy loop time / API time on the same sea (benches/python_api.py's two runs)."""
    from python_api import api_simulate, fmpy_loop

    return fmpy_loop(fmu) / api_simulate()


def median_ratio(a, b):
    return statistics.median(x / y for x, y in zip(a, b))


def simulations(old, new, harness, fmu, reps):
    rows = {"old_rtf": [], "new_rtf": [], "old_cli": [], "new_cli": [], "api_vs_fmpy": [], "dy": []}
    for r in range(reps):
        for b in ([old, new] if r % 2 == 0 else [new, old]):
            rtf, y = b.c_api(harness)
            process, sim = b.cli()
            rows[f"{b.name}_rtf"].append(rtf)
            rows[f"{b.name}_cli"].append(process / sim)
            rows.setdefault(f"{b.name}_y", []).append(y)
        ratio = python_api_against_fmpy(fmu)
        rows["api_vs_fmpy"].append(ratio)
        print(f"repetition {r + 1}: C API {rows['old_rtf'][-1]:.0f}x -> {rows['new_rtf'][-1]:.0f}x real time; "
              f"CLI whole / simulation {rows['old_cli'][-1]:.2f} -> {rows['new_cli'][-1]:.2f}; "
              f"Python API {ratio:.1f}x the fmpy loop", flush=True)
    return rows


def report_simulations(rows):
    print("\n| 600 s JONSWAP sea | old | new | new / old |")
    print("|---|---|---|---|")
    o, n = statistics.median(rows["old_rtf"]), statistics.median(rows["new_rtf"])
    print(f"| C API, real-time factor (median) | {o:.0f}x | {n:.0f}x | {median_ratio(rows['new_rtf'], rows['old_rtf']):.2f} |")
    o, n = statistics.median(rows["old_cli"]), statistics.median(rows["new_cli"])
    print(f"| CLI whole process / its simulation (median) | {o:.2f} | {n:.2f} | {n / o:.2f} |")
    print(f"\nPython API against the fmpy loop, each repetition: "
          + ", ".join(f"{v:.1f}x" for v in rows["api_vs_fmpy"]))
    print(f"final position, old - new: {abs(rows['old_y'][0] - rows['new_y'][0]):.2e} m")


def diagnoses(old, new, recordings, folder):
    """Each recording given as PATH or PATH=TARGET_S (the issue's wall-time target, printed)."""
    print("\n| diagnosis | rows | old, s | new, s | new / old | target, s | verdict old | verdict new |")
    print("|---|---|---|---|---|---|---|---|")
    for given in recordings:
        path, _, target = given.partition("=")
        rec = Path(path)
        rows = sum(1 for _ in rec.open()) - 1
        (to, vo), (tn, vn) = [b.diagnose(rec, folder / f"{b.name}-{rec.parent.name}-{rec.stem}") for b in (old, new)]
        print(f"| {rec.parent.name}/{rec.name} | {rows} | {to:.1f} | {tn:.1f} | {tn / to:.2f} | {target or '-'} "
              f"| {vo} | {vn} |", flush=True)


def tiers(old, new, folders, folder):
    """Every recording of the independent tiers with both builds, the order alternating: each
    one's seconds and verdict, then per build the total, median and slowest, against the
    targets (each at most 30 s, the median at most 5 s, the total at most a quarter of old's)."""
    times = {"old": [], "new": []}
    same = 0
    print("\n| tier recording | old, s | new, s | verdict old | verdict new |")
    print("|---|---|---|---|---|")
    for k, rec in enumerate(sorted(p for d in folders for p in Path(d).glob("rec*.csv"))):
        runs = {}
        for b in ([old, new] if k % 2 == 0 else [new, old]):
            runs[b.name] = b.diagnose(rec, folder / f"{b.name}-{rec.parent.name}-{rec.stem}")
        (to, vo), (tn, vn) = runs["old"], runs["new"]
        times["old"].append(to)
        times["new"].append(tn)
        same += vo.split()[0] == vn.split()[0]
        print(f"| {rec.parent.name}/{rec.name} | {to:.1f} | {tn:.1f} | {vo} | {vn} |", flush=True)
    print("\n| both tiers | old | new | target |")
    print("|---|---|---|---|")
    o, n = times["old"], times["new"]
    print(f"| slowest, s | {max(o):.1f} | {max(n):.1f} | 30 |")
    print(f"| median, s | {statistics.median(o):.1f} | {statistics.median(n):.1f} | 5 |")
    print(f"| total, s | {sum(o):.0f} | {sum(n):.0f} | {sum(o) / 4:.0f} (a quarter of old's) |")
    print(f"| same kind of verdict | {same} of {len(o)} | | all |")


def faster_first_half(folder):
    """The first half of examples/faster/faster.csv as a recording file, as the example declares
    it (every rig value uncertain)."""
    sys.path.insert(0, str(ROOT / "examples" / "faster"))
    from faster import halves

    first, _ = halves()
    return first.write(Path(folder) / "faster" / "first_half.csv")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--old", required=True)
    ap.add_argument("--new", required=True)
    ap.add_argument("--harness", required=True)
    ap.add_argument("--fmu", required=True, help="the new build's FMU, for the fmpy loop")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--recordings", nargs="*", default=[],
                    help="recordings to diagnose with both builds, each PATH or PATH=TARGET_SECONDS")
    ap.add_argument("--faster", action="store_true",
                    help="also diagnose the first half of examples/faster (target 30 s)")
    ap.add_argument("--tiers", nargs="*", default=[], help="folders of recNN.csv recordings to diagnose")
    a = ap.parse_args()
    old, new = Build("old", a.old), Build("new", a.new)
    if a.reps > 0:
        report_simulations(simulations(old, new, a.harness, a.fmu, a.reps))
    with tempfile.TemporaryDirectory() as d:
        given = list(a.recordings)
        if a.faster:
            given.append(f"{faster_first_half(d)}=30")
        diagnoses(old, new, given, Path(d))
        if a.tiers:
            tiers(old, new, a.tiers, Path(d))


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    main()
