"""A real rig: calibrate on the first half of a log, predict the second half.

`faster.csv` is one run of the NRC FASTER fatigue rig (see README.md beside it): a servo valve
drives an actuator that loads a beam, logged at 129 Hz as the valve command `u` (V) and the
displacement `d` (mm). Nothing else about the rig is published, so every rig value is declared
uncertain, with the wide ranges a lab would assume for such an actuator. The diagnosis
calibrates them on the first half; `Report.validate` replays the second half, which the
diagnosis never saw, with the learned values and with the stated ones.

    python examples/faster/faster.py [OUT_FOLDER]
"""
import sys
from pathlib import Path

import numpy as np
import pandas as pd

import hydrowave as hw

HERE = Path(__file__).resolve().parent

# Stated values are a guess at a fatigue-test actuator (a balanced, double-rod cylinder); each
# one the data can speak to is declared uncertain over a range a lab would assume.
STATED = {
    "cylinder.bore": 0.063,
    "cylinder.rod": 0.036,
    "cylinder.rod_a": 0.036,
    "supply.pressure": 200e5,
    "pto.damping": 0.0,
    "pto.stiffness": 1e6,
    "load.mass": 50.0,
}
UNCERTAIN = {
    "cylinder.bore": [0.04, 0.1],
    "supply.pressure": [100e5, 300e5],
    # The notch width sets the valve's flow at full opening: about 10-60 L/min here.
    "valve.notch_width": [1e-3, 20e-3],
    # The beam is a spring on the rod; its mass and the actuator's move together.
    "pto.stiffness": [1e5, 1e8],
    "load.mass": [10.0, 500.0],
}


def sidecar(initial_position_m: float, half: str) -> dict:
    """What a lab writes beside such a log: open loop on the logged command, every rig value
    uncertain, the displacement transducer's 0.001 inch steps as its resolution."""
    return {
        "format": "hydrowave-recording/1",
        "mode": "open_loop",
        "description": f"NRC FASTER fatigue rig (decargroup/system_norm_koopman, MIT), {half}",
        "parameters": STATED,
        "initial": {"position": initial_position_m},
        "uncertain": UNCERTAIN,
        "sensors": {"position": {"resolution": 25.4e-6}},
    }


def halves(csv: Path = HERE / "faster.csv") -> tuple:
    """The two halves of the log as recordings, each with its own time from zero."""
    log = pd.read_csv(csv)
    # The time is printed to five significant digits (from 100 s on it moves in 0.01 s steps):
    # the time base is rebuilt from the file's mean step.
    step_s = (log["t"].iloc[-1] - log["t"].iloc[0]) / (len(log) - 1)
    log["t"] = np.arange(len(log)) * step_s
    middle = len(log) // 2
    out = []
    for name, part in [("first_half", log.iloc[:middle]), ("second_half", log.iloc[middle:])]:
        part = part.assign(t=part["t"] - part["t"].iloc[0])
        meta = sidecar(float(part["d"].iloc[0]) * 1e-3, name)
        out.append(hw.Recording.from_frame(part, meta, columns={"t": "time", "u": "valve_command", "d": "position"},
                                           units={"position": "mm"}, name=f"{name}.csv"))
    return tuple(out)


def main(out: Path) -> tuple:
    """Diagnoses the first half, validates on the second; returns the report and the table."""
    first, second = halves()
    report = hw.diagnose(first, out=out / "diagnosis", progress=False)
    print(report.headline)
    table = report.validate(second)
    print(table.to_string(index=False))
    return report, table


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out/faster"))
