"""Capability envelopes: a campaign of seas and settings, run here or on a Dask cluster."""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Mapping, Union

import pandas as pd

from . import _core
from ._progress import bar


def envelope(campaign: Union[str, Path, Mapping], client=None, progress=True) -> pd.DataFrame:
    """Runs every run of a campaign and returns its results table (one row per run, the columns
    of the CLI's results.csv: the sea, the settings, tracking, speed and stroke shares, power).

    ``campaign``: a campaign TOML file, or its content as a dict, e.g.::

        {"duration": 120.0,
         "sea": {"kind": "jonswap", "hs": [0.5, 1.0, 1.5], "tp": [6.0, 8.0], "scale": [5.0]},
         "settings": {"pto.damping": [5000.0, 10000.0]}}

    (docs/envelope.md has every field). Without ``client`` the runs share this machine's cores
    (the same parallel runner as ``hydrowave envelope``); with a ``dask.distributed.Client`` each
    run is a task on the cluster, its workers needing ``hydrowave`` installed. Ctrl-C stops the
    local runs; on a cluster it cancels the tasks.
    """
    text, origin, is_json = _text(campaign)
    header, total = _core.campaign_plan(text, origin, is_json)
    if client is None:
        with bar(progress, float(total), "run", "envelope") as tick:
            header, rows = _core.campaign_local(text, origin, is_json, tick)
        lines = [",".join(_quote(c) for c in r) for r in rows]
    else:
        lines = _on_cluster(client, text, origin, is_json, total, progress)
    table = "\n".join([",".join(_quote(c) for c in header), *[ln.rstrip("\n") for ln in lines]])
    return pd.read_csv(io.StringIO(table)).sort_values("run").set_index("run")


def _text(campaign):
    if isinstance(campaign, Mapping):
        return json.dumps(dict(campaign)), "the campaign", True
    path = Path(campaign)
    try:
        text = path.read_text()
    except OSError as e:
        raise _core.CampaignError(f"{path}: {e.strerror}") from None
    return text, str(path), False


def _quote(cell: str) -> str:
    return '"' + cell.replace('"', '""') + '"' if ("," in cell or '"' in cell) else cell


def _on_cluster(client, text, origin, is_json, total, progress):
    from distributed import as_completed

    futures = client.map(_core.campaign_run, [text] * total, [origin] * total, [is_json] * total, range(total), pure=False)
    rows = []
    try:
        with bar(progress, float(total), "run", "envelope") as tick:
            for k, f in enumerate(as_completed(futures), 1):
                rows.append(f.result())
                if tick:
                    tick(k, total, "runs")
    except KeyboardInterrupt:
        client.cancel(futures)
        raise
    return rows
