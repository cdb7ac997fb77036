"""A test day: a folder of one rig's recordings, each diagnosed on its own, here or on a Dask
cluster, and one table of what every run calibrated and which values move from run to run."""

from __future__ import annotations

from pathlib import Path
from typing import Tuple, Union

import pandas as pd

from . import _core
from ._progress import bar

PathLike = Union[str, Path]


def testday(folder: PathLike, out: PathLike, client=None, progress=True) -> Tuple[pd.DataFrame, pd.DataFrame, str]:
    """Diagnoses every recording in ``folder`` (``NAME.csv`` with ``NAME.json``, one rig's runs,
    in name order) that ``out`` has no report of, each into ``out/NAME/``, then writes the day's
    tables into ``out`` as ``hydrowave testday`` does. Returns ``(runs, drift, markdown)``: a
    DataFrame of ``testday.csv`` (a row per run: verdict, flag, position RMS, every declared
    value with its 95 % interval and status), one of ``drift.csv`` (a row per declared value:
    its trend per run and whether it ``moves``), and ``testday.md``'s text.

    Without ``client`` the runs are diagnosed one after another on this machine (each diagnosis
    uses every core). With a ``dask.distributed.Client`` each run is a task; its workers need
    ``hydrowave`` installed and ``folder`` and ``out`` on a file system they share with this
    client. Started again, only the runs ``out`` lacks are diagnosed.
    """
    folder, out = Path(folder), Path(out)
    out.mkdir(parents=True, exist_ok=True)
    missing = list(_core.testday_missing(str(folder), str(out)))
    if client is None:
        with bar(progress, float(len(missing)), "run", "test day") as tick:
            for k, index in enumerate(missing, 1):
                _core.testday_run(str(folder), str(out), index)
                if tick:
                    tick(k, len(missing), "runs")
    else:
        _on_cluster(client, folder, out, missing, progress)
    markdown = _core.testday_tables(str(folder), str(out))
    runs = pd.read_csv(out / "testday.csv").set_index("run")
    drift = pd.read_csv(out / "drift.csv").set_index("name")
    return runs, drift, markdown


def _on_cluster(client, folder, out, missing, progress):
    from distributed import as_completed

    n = len(missing)
    futures = client.map(_core.testday_run, [str(folder)] * n, [str(out)] * n, missing, pure=False)
    try:
        with bar(progress, float(n), "run", "test day") as tick:
            for k, f in enumerate(as_completed(futures), 1):
                f.result()
                if tick:
                    tick(k, n, "runs")
    except KeyboardInterrupt:
        client.cancel(futures)
        raise
