"""A LabVIEW TDMS log into a HydroWave recording, then diagnosed.

A rig's logger writes a TDMS file: a group per test, a channel per sensor, its own names and
units (mm, bar), the sample interval as the channels' `wf_increment` property. npTDMS reads it
into a DataFrame; `Recording.from_frame` renames and converts. So that the example runs anywhere,
it first writes such a file from one of the emulator's recordings (a rig with a hidden dead time);
with your own log, start at `read_log`.

    python examples/tdms_recording.py [OUT_FOLDER]
"""
import sys
from pathlib import Path

import numpy as np
from nptdms import ChannelObject, GroupObject, RootObject, TdmsFile, TdmsWriter

import hydrowave as hw

# The logger's channel names and units, as a lab's LabVIEW VI might write them.
COLUMNS = {"Position [mm]": "position", "Ventil Sollwert [V]": "valve_command", "Druck A [bar]": "pressure_a", "Druck B [bar]": "pressure_b"}
UNITS = {"position": "mm", "pressure_a": "bar", "pressure_b": "bar"}


def write_demo_log(path: Path) -> dict:
    """Writes a TDMS log of a synthetic test; returns the sidecar a lab would write beside it."""
    rec = hw.synthesize("valve_dead_time_m0_n0", out=path.parent / "synth")
    dt = float(np.diff(rec.columns["time"]).mean())
    to_unit = {"position": 1e3, "pressure_a": 1e-5, "pressure_b": 1e-5, "valve_command": 1.0}
    channels = [
        ChannelObject("Test 1", name, rec.columns[channel] * to_unit[channel], properties={"wf_increment": dt, "wf_start_offset": 0.0})
        for name, channel in COLUMNS.items()
    ]
    with TdmsWriter(path) as w:
        w.write_segment([RootObject(properties={"rig": "HydroWave demo"}), GroupObject("Test 1"), *channels])
    return rec.sidecar


def read_log(path: Path, sidecar: dict) -> hw.Recording:
    """The TDMS group as a DataFrame (npTDMS gives the time track from wf_increment), then the
    recording: renamed, converted to SI, checked."""
    group = TdmsFile.read(path)["Test 1"]
    frame = group.as_dataframe(time_index=True)
    frame.columns = [c.strip("/'").split("'/'")[-1] for c in frame.columns]
    frame.index.name = "time"
    return hw.Recording.from_frame(frame, sidecar, columns=COLUMNS, units=UNITS, name=path.name)


def main(out: Path) -> hw.Report:
    out.mkdir(parents=True, exist_ok=True)
    log = out / "rig_log.tdms"
    sidecar = write_demo_log(log)
    rec = read_log(log, sidecar)
    print(rec)
    report = hw.diagnose(rec, out=out / "diagnosis", progress=False)
    print(report.headline)
    return report


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out/tdms"))
