"""hydrowave.testday: a part of the emulator's test day (four runs of one rig, its leakage growing
and its oil warming, and the run with the fault) diagnosed here and on a Dask cluster: the same
table, the declared values inside their intervals, the fault run alone flagged."""
import pandas as pd
import pytest

import hydrowave as hw

RUNS = ["run01_open_steps", "run02_closed_steps", "run03_open_triangle", "run07_open_triangle", "run12_closed_multisine"]


@pytest.fixture(scope="module")
def day(tmp_path_factory):
    d = tmp_path_factory.mktemp("day")
    for name in RUNS:
        hw.synthesize(name, out=d)
    return d


def test_a_test_day_table_flags_the_fault_and_follows_the_leakage(day, tmp_path):
    runs, drift, md = hw.testday(day, tmp_path / "here", progress=False)
    assert list(runs["recording"]) == [f"{n}.csv" for n in RUNS]
    flagged = runs[runs["flag"].notna()]
    assert list(flagged["recording"]) == ["run07_open_triangle.csv"], runs[["recording", "flag"]]
    assert flagged["named_effects"].iloc[0] == "valve_dead_time"
    leak = runs["cylinder.internal_leakage"]
    assert (leak.diff().dropna() > 0).all(), leak
    assert (runs["cylinder.internal_leakage_status"] == "calibrated").all()
    assert drift.loc["cylinder.internal_leakage", "moves"]
    assert drift.loc["load.viscous_friction", "change_per_run"] < 0
    assert "What moves from run to run" in md
    # Started again, nothing is diagnosed twice: the same table comes back.
    again, _, _ = hw.testday(day, tmp_path / "here", progress=False)
    pd.testing.assert_frame_equal(again, runs, check_exact=True)


def test_a_test_day_on_a_dask_cluster_is_the_local_table(day, tmp_path):
    distributed = pytest.importorskip("distributed")
    here, _, _ = hw.testday(day, tmp_path / "here", progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            there, _, _ = hw.testday(day, tmp_path / "cluster", client=client, progress=False)
    assert (tmp_path / "cluster" / "testday.csv").read_bytes() == (tmp_path / "here" / "testday.csv").read_bytes()
    pd.testing.assert_frame_equal(there, here, check_exact=True)


def test_a_folder_without_recordings_is_refused_with_its_path(tmp_path):
    with pytest.raises(hw.DiagnosisError, match="no recording"):
        hw.testday(tmp_path, tmp_path / "out", progress=False)
