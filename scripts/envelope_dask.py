#!/usr/bin/env python3
"""Runs a `hydrowave envelope` campaign on a Dask cluster.

    python scripts/envelope_dask.py CAMPAIGN.toml --out DIR                  # a LocalCluster here
    python scripts/envelope_dask.py CAMPAIGN.toml --out DIR --scheduler tcp://HOST:8786

The campaign file and DIR mean what they mean to `hydrowave envelope`, and the table it leaves
is the same, byte for byte: every worker runs the native rig (`hydrowave envelope --run I`, one
process per run) and hands back the row exactly as the local runner would write it; this client
appends each row to DIR/results.csv as it arrives, and at the end `hydrowave envelope
--max-runs 0` sorts the table, writes results.parquet and draws the plots.

Nothing is lost or run twice: DIR is asked first which runs it is missing (`--plan`), so a client
killed at any moment and started again runs only those; a worker that dies takes its run with it
and the scheduler gives that run to another worker; a row that arrives twice is written once.

Every worker needs the `hydrowave` binary: at the path given by --hydrowave (default: the
HYDROWAVE_BIN environment variable, else `hydrowave` on PATH) on a shared file system, or at
--worker-hydrowave in the workers' container image. From Python, `run(client, campaign, out,
binary)` does the same on any Client (dask-jobqueue, Kubernetes): see docs/envelope.md.
"""

import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def run_on_worker(binary, campaign_text, index):
    """One run, on a worker: its row as results.csv holds it, and its wall time."""
    with tempfile.TemporaryDirectory(prefix="hydrowave-") as d:
        path = Path(d) / "campaign.toml"
        path.write_text(campaign_text)
        cmd = [binary, "envelope", str(path), "--out", d, "--run", str(index)]
        done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"run {index}: {done.stderr.strip()}")
    return json.loads(done.stdout)


def hydrowave(binary, *args):
    """The local binary's answer to one command, or exit with what it said."""
    done = subprocess.run([binary, *args], capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(done.stderr.strip() or f"{binary} {' '.join(args)} failed")
    return done.stdout


def missing_runs(binary, campaign, out):
    plan = json.loads(hydrowave(binary, "envelope", str(campaign), "--out", str(out), "--plan"))
    return plan["total"], plan["missing"]


class Appender:
    """results.csv and timing.csv of DIR, appended one whole row at a time."""

    def __init__(self, out):
        self.results = open(out / "results.csv", "a", encoding="utf-8", newline="")
        timing = out / "timing.csv"
        fresh = not timing.exists() or timing.stat().st_size == 0
        self.timing = open(timing, "a", encoding="utf-8")
        if fresh:
            self.timing.write("run,wall_s\n")
        self.written = set()

    def add(self, answer):
        run = answer["run"]
        if run in self.written:
            return False
        self.results.write(answer["row"])
        self.results.flush()
        os.fsync(self.results.fileno())
        self.timing.write(f"{run},{answer['wall_s']:.4f}\n")
        self.timing.flush()
        self.written.add(run)
        return True

    def close(self):
        self.results.close()
        self.timing.close()


def progress(done, todo, started):
    """One line that updates on a terminal; in a log, a line at every tenth of the runs."""
    elapsed = time.monotonic() - started
    left = elapsed / done * (todo - done) if done else float("nan")
    line = f"dask: {done}/{todo} runs, {elapsed:.0f} s elapsed, about {left:.0f} s left"
    if sys.stderr.isatty():
        print(f"\r{line}", end="\n" if done == todo else "", file=sys.stderr, flush=True)
    elif done == todo or done % max(1, todo // 10) == 0:
        print(line, file=sys.stderr, flush=True)


def farm_out(client, binary, campaign_text, runs, appender):
    """Submits every run, appends rows as they arrive; returns how many were written."""
    from dask.distributed import as_completed

    tag = hashlib.sha256(campaign_text.encode()).hexdigest()[:12]
    futures = [client.submit(run_on_worker, binary, campaign_text, i, key=f"hydrowave-{tag}-{i}")
               for i in runs]
    started, done = time.monotonic(), 0
    for future in as_completed(futures):
        done += appender.add(future.result())
        progress(done, len(runs), started)
    return done


def connect(args):
    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        return Client(args.scheduler), None
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    return Client(cluster), cluster


def resolve_binary(given):
    binary = given or os.environ.get("HYDROWAVE_BIN") or shutil.which("hydrowave")
    if not binary or not Path(binary).exists():
        sys.exit("cannot find the hydrowave binary: pass --hydrowave PATH or set HYDROWAVE_BIN")
    return str(Path(binary).resolve())


def run(client, campaign, out, binary, worker_binary=None):
    """Runs what `out` is missing of `campaign` on `client`'s cluster and finishes the table;
    returns the local binary's summary. `worker_binary` is the binary's path on the workers
    (default: the same path as here)."""
    campaign, out = Path(campaign), Path(out)
    total, runs = missing_runs(binary, campaign, out)
    appender = Appender(out)
    try:
        written = farm_out(client, worker_binary or binary, campaign.read_text(), runs, appender)
    finally:
        appender.close()
    summary = hydrowave(binary, "envelope", str(campaign), "--out", str(out), "--max-runs", "0")
    return (f"dask: {total} runs, {total - len(runs)} done before, {written} run on the cluster\n"
            + summary.strip())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("campaign", type=Path)
    ap.add_argument("--out", type=Path, default=Path("out/envelope"))
    ap.add_argument("--scheduler", help="address of a running scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster workers (default 2)")
    ap.add_argument("--hydrowave", help="the hydrowave binary here (default: HYDROWAVE_BIN, PATH)")
    ap.add_argument("--worker-hydrowave",
                    help="its path on the workers, when not the same (a container image's)")
    args = ap.parse_args(argv)
    binary = resolve_binary(args.hydrowave)
    missing_runs(binary, args.campaign, args.out)  # a bad campaign fails before any cluster starts
    client, cluster = connect(args)
    try:
        print(run(client, args.campaign, args.out, binary, args.worker_hydrowave))
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    main()
