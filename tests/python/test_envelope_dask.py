"""A small campaign three ways: the local runner, killed with SIGKILL mid-campaign and started
again; scripts/envelope_dask.py on a 2-worker LocalCluster with one worker killed mid-campaign;
and the Dask client itself killed and started again. Every way ends with the uninterrupted local
table, byte for byte (results.csv and results.parquet), each run once."""
import csv
import os
import signal
import subprocess
import sys
import time

import pyarrow.parquet as pq
import pytest

from conftest import ROOT

BIN = os.environ.get("HYDROWAVE_BIN", str(ROOT / "target" / "release" / "hydrowave"))
CLIENT = ROOT / "scripts" / "envelope_dask.py"

# 24 runs of 200 s (about 0.15 s each): long enough to be killed in the middle.
CAMPAIGN = """
description = "test: 4 x 3 JONSWAP seas at 1:10, two PTO dampings"
duration = 200.0
[sea]
kind = "jonswap"
hs = { from = 0.5, to = 3.5, n = 4 }
tp = [5.0, 8.0, 12.0]
scale = [10.0]
[settings]
"pto.damping" = [500.0, 2000.0]
"""
TOTAL = 24


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    d = tmp_path_factory.mktemp("campaign")
    (d / "c.toml").write_text(CAMPAIGN)
    return d / "c.toml"


@pytest.fixture(scope="module")
def uninterrupted(campaign, tmp_path_factory):
    out = tmp_path_factory.mktemp("local")
    subprocess.run([BIN, "envelope", str(campaign), "--out", str(out)], check=True,
                   capture_output=True)
    return out


def rows(out):
    with open(out / "results.csv", newline="") as f:
        return list(csv.DictReader(f))


def wait_for_rows(out, n, proc, timeout=60):
    """Blocks until results.csv holds at least n rows; returns how many it held."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            have = len((out / "results.csv").read_text().splitlines()) - 1
        except FileNotFoundError:
            have = 0
        if have >= n:
            return have
        assert proc.poll() is None, f"ended before {n} rows: {proc.communicate()}"
        time.sleep(0.01)
    pytest.fail(f"fewer than {n} rows after {timeout} s")


def assert_same_table(out, uninterrupted):
    got = rows(out)
    assert len(got) == TOTAL
    assert sorted(int(r["run"]) for r in got) == list(range(TOTAL)), "a run lost or repeated"
    assert all(r["status"] == "ok" for r in got)
    assert (out / "results.csv").read_bytes() == (uninterrupted / "results.csv").read_bytes()
    assert (out / "results.parquet").read_bytes() == (uninterrupted / "results.parquet").read_bytes()


def test_the_parquet_table_is_the_csv_table(uninterrupted):
    table = pq.read_table(uninterrupted / "results.parquet").to_pylist()
    for want, got in zip(rows(uninterrupted), table):
        assert got["run"] == int(want["run"]) and got["status"] == want["status"]
        assert got["tracking_rms_m"] == float(want["tracking_rms_m"])
        assert got["pto.damping"] == float(want["pto.damping"])
        assert got["end_stop_contacts"] == int(want["end_stop_contacts"])
        assert got["error"] is None
    assert len(table) == TOTAL


def test_a_killed_local_campaign_resumes_to_the_same_table(campaign, uninterrupted, tmp_path):
    proc = subprocess.Popen([BIN, "envelope", str(campaign), "--out", str(tmp_path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    had = wait_for_rows(tmp_path, 3, proc)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert had < TOTAL
    again = subprocess.run([BIN, "envelope", str(campaign), "--out", str(tmp_path)],
                           check=True, capture_output=True, text=True)
    done_before = int(again.stdout.split(" done before")[0].split()[-1])
    assert 3 <= done_before < TOTAL, again.stdout
    assert_same_table(tmp_path, uninterrupted)


def test_dask_survives_a_killed_worker_with_the_same_table(campaign, uninterrupted, tmp_path):
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        pids = client.run(os.getpid)
        assert len(pids) == 2
        proc = subprocess.Popen([sys.executable, str(CLIENT), str(campaign), "--out", str(tmp_path),
                                 "--scheduler", cluster.scheduler_address, "--hydrowave", BIN],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        had = wait_for_rows(tmp_path, 3, proc)
        os.kill(next(iter(pids.values())), signal.SIGKILL)
        out, err = proc.communicate(timeout=300)
        assert proc.returncode == 0, err
    assert had < TOTAL
    assert f"dask: {TOTAL} runs, 0 done before, {TOTAL} run on the cluster" in out
    assert_same_table(tmp_path, uninterrupted)


def test_a_killed_dask_client_resumes_to_the_same_table(campaign, uninterrupted, tmp_path):
    cmd = [sys.executable, str(CLIENT), str(campaign), "--out", str(tmp_path), "--workers", "2",
           "--hydrowave", BIN]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)
    had = wait_for_rows(tmp_path, 3, proc)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert had < TOTAL
    again = subprocess.run(cmd, check=True, capture_output=True, text=True)
    done_before = int(again.stdout.split(" done before")[0].split()[-1])
    assert 3 <= done_before < TOTAL, again.stdout
    assert_same_table(tmp_path, uninterrupted)
