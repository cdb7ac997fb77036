"""The diagnosis of rig recordings and its report, as ``hydrowave diagnose`` writes it."""

from __future__ import annotations

import html
import json
import tempfile
from pathlib import Path
from typing import Optional, Sequence, Union

import pandas as pd

from . import _core
from ._progress import bar
from .recording import Recording

RecordingLike = Union[Recording, str, Path, pd.DataFrame]


def diagnose(
    recordings: Union[RecordingLike, Sequence[RecordingLike]],
    sidecar=None,
    out: Union[str, Path, None] = None,
    progress=True,
) -> "Report":
    """Finds what the model is missing from one or more recordings of the same rig.

    ``recordings``: a ``Recording``, a DataFrame (channels named and in SI units, ``time`` as a
    column or the index; ``sidecar`` then needed, a dict or a JSON path), a CSV path (its sidecar
    JSON beside it), or a list of them (the first is the one the report plots). Use
    ``Recording.from_frame`` for other names or units.

    Writes what the CLI writes into ``out`` (a new temporary folder when None): report.json,
    report.html, report.md, the plots, next_test.csv when a test would decide, and the
    calibrated HydroWave.fmu. Returns the ``Report``. A bar shows the stages when tqdm is
    installed; Ctrl-C stops the diagnosis.
    """
    items = recordings if isinstance(recordings, (list, tuple)) else [recordings]
    if not items:
        raise _core.RecordingError("no recording to diagnose")
    core = [_as_core(r, sidecar, k) for k, r in enumerate(items)]
    out = Path(out) if out is not None else Path(tempfile.mkdtemp(prefix="hydrowave-diagnosis-"))
    with bar(progress, 100.0, "%", "diagnose") as tick:
        headline, seconds = _core.diagnose(core, out, tick)
    return Report(out, headline=headline, seconds=seconds)


def _as_core(r, sidecar, k: int):
    if isinstance(r, Recording):
        return r._core()
    if isinstance(r, pd.DataFrame):
        if sidecar is None:
            raise _core.RecordingError(
                "a DataFrame needs its sidecar: diagnose(df, sidecar={'format': 'hydrowave-recording/1', 'mode': ...})"
            )
        return Recording.from_frame(r, sidecar, name=f"frame {k}")._core()
    if isinstance(r, (str, Path)):
        if sidecar is not None:
            return Recording.from_frame(pd.read_csv(r), sidecar, name=Path(r).name)._core()
        return str(r)
    raise TypeError(f"recording {k}: {type(r).__name__}; give a Recording, a DataFrame or a CSV path")


class Report:
    """A diagnosis report (format ``hydrowave-diagnosis/3``) read from its folder.

    Typed fields: ``verdict`` (``none``, ``named``, ``ambiguous``, ``unexplained``),
    ``headline``, ``reason``, ``probabilities`` (a Series over every hypothesis weighed, summing
    to one, most probable first), ``named_effects``, ``discovered`` (correction terms found
    beyond the vocabulary, with their description in words), ``suspect_parameters`` (stated
    values that may be wrong, a DataFrame), ``next_test`` (the valve command of the test that
    would decide, a DataFrame indexed by time, or None), ``fitted_parameters`` (the named
    effects' and the correction terms' values), ``calibrated_parameters`` (uncertain nominal
    ones), ``undetermined_parameters`` (declared values the data cannot decide), ``findings``
    (what the data says by itself, before any fit), ``still_missing``, ``leave_one_out`` (with
    several recordings: each predicted by the final model fitted on the others, one row per
    recording and measured channel: ``noise``, ``stated_rms``, ``learned_rms``, SI units),
    ``parts`` (each part of the final model taken out: one row per part and measured channel,
    ``part``, ``kind``, ``with``, ``without``: the held-out RMS in noise units);
    ``data`` is the whole report.json. ``calibrated_fmu`` is the FMU with the
    fitted model. In Jupyter the report shows inline.
    """

    def __init__(self, folder: Union[str, Path], headline: Optional[str] = None, seconds: Optional[float] = None):
        self.folder = Path(folder)
        self.data = json.loads((self.folder / "report.json").read_text())
        d = self.data
        self.verdict: str = d["verdict"]
        self.reason: str = d["reason"]
        self.headline: str = headline or d["reason"]
        self.seconds = seconds
        self.probabilities: pd.Series = pd.Series(d["probabilities"], name="probability", dtype=float).sort_values(ascending=False)
        self.named_effects: list = list(d["named_effects"])
        self.discovered: list = list(d.get("discovered") or [])
        self.suspect_parameters: pd.DataFrame = pd.DataFrame(d.get("suspect_parameters") or [], columns=["name", "stated", "would_be", "unit", "explains_percent"])
        self.fitted_parameters: dict = dict(d.get("fitted_parameters") or {})
        self.calibrated_parameters: dict = dict(d.get("calibrated_parameters") or {})
        self.undetermined_parameters: list = list(d.get("undetermined_parameters") or [])
        self.findings: list = list(d.get("findings") or [])
        self.still_missing: dict = dict(d.get("still_missing") or {})
        self.leave_one_out: pd.DataFrame = pd.DataFrame(
            [{"recording": r["recording"], **c} for r in d.get("leave_one_out") or [] for c in r["channels"]],
            columns=["recording", "channel", "noise", "stated_rms", "learned_rms"])
        self.parts: pd.DataFrame = pd.DataFrame(
            [{"part": p["part"], "kind": p["kind"], "channel": c, "with": v["with"], "without": v["without"]}
             for p in d.get("parts") or [] for c, v in p["heldout_rms_over_noise"].items()],
            columns=["part", "kind", "channel", "with", "without"])
        self.unexplained: bool = bool(d.get("unexplained"))
        self.calibrated_fmu: Path = self.folder / d.get("calibrated_fmu", "HydroWave.fmu")
        csv = self.folder / "next_test.csv"
        self.next_test: Optional[pd.DataFrame] = pd.read_csv(csv).set_index("time") if csv.exists() else None

    def __repr__(self) -> str:
        return f"Report({self.verdict}: {self.headline})"

    def next_test_inputs(self) -> dict:
        """The next test as ``Rig.simulate`` keywords (``stop_time``, and ``valve_command`` or
        ``reference``, and ``pto_force`` as ``Series``), to play it on a model before the rig:
        ``rig.simulate(**report.next_test_inputs())``. Empty when no test is needed."""
        from .references import Series

        t = self.next_test
        if t is None:
            return {}
        kw = {"stop_time": float(t.index[-1])}
        for column in t.columns:
            key = "reference" if column == "position_reference" else column
            kw[key] = Series(t[column])
        return kw

    def validate(self, recordings: Union[RecordingLike, Sequence[RecordingLike]], sidecar=None) -> pd.DataFrame:
        """Replays recordings this diagnosis did not see with what it learned (calibrated.json in
        its folder) and with the stated values, as ``hydrowave validate`` does: one row per
        recording and measured channel, with ``noise``, ``stated_rms``, ``learned_rms`` and what
        of each lies beyond the noise (``stated_beyond_noise``, ``learned_beyond_noise``), in the
        channel's SI unit."""
        items = recordings if isinstance(recordings, (list, tuple)) else [recordings]
        core = [_as_core(r, sidecar, k) for k, r in enumerate(items)]
        rows = _core.validate(self.folder, core)
        return pd.DataFrame(rows, columns=["recording", "channel", "noise", "stated_rms", "learned_rms",
                                           "stated_beyond_noise", "learned_beyond_noise"])

    def to_json(self) -> str:
        """report.json's text."""
        return (self.folder / "report.json").read_text()

    def to_html(self) -> str:
        """report.html: one self-contained page (the plots inside)."""
        return (self.folder / "report.html").read_text()

    def _repr_html_(self) -> str:
        # The page has its own styles; an iframe keeps them from the notebook's and back.
        page = html.escape(self.to_html(), quote=True)
        return f'<iframe srcdoc="{page}" style="width:100%;height:900px;border:1px solid #ccc"></iframe>'
