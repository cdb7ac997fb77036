"""The diagnosis on recordings this project did not make: the independent implementation's 30
recordings beside the checkout (../shared/independent/, with their hidden truth and its scorer).
score.py must pass on both tiers, and the probabilities must mean what they say over the 30
reports: in every bin of the leader's stated probability with 5 or more reports, the share of
right leaders within 10 points of the mean stated probability."""
import json
import os
import pathlib
import re
import subprocess
import sys
import tempfile

import pytest

from conftest import ROOT

INDEPENDENT = ROOT.parent / "shared" / "independent"
TIERS = ["tier1", "tier2"]


def scored(tier):
    exe = os.environ.get("HYDROWAVE_BIN", str(ROOT / "target" / "release" / "hydrowave"))
    out = subprocess.run([sys.executable, str(INDEPENDENT / "score.py"), exe, str(INDEPENDENT / tier),
                          str(INDEPENDENT / f"answers-{tier}.json")], capture_output=True, text=True)
    print(out.stdout)
    return out


def leader_bets(stdout, answers):
    """(stated probability of the leader, whether the leader is the truth) per report."""
    bets = []
    for line in stdout.splitlines():
        m = re.match(r"(rec\d+): .* (tmp\w+)$", line.strip())
        if not m:
            continue
        rep = json.loads((pathlib.Path(tempfile.gettempdir()) / m.group(2) / "report.json").read_text())
        truth = answers[m.group(1)]
        want = set(truth.get("effects", [] if truth["effect"] == "none" else [truth["effect"]]))
        label, p = max(rep["probabilities"].items(), key=lambda kv: kv[1])
        got = set() if label == "none" else set(label.split("+"))
        bets.append((p, got == want))
    return bets


@pytest.fixture(scope="module")
def runs():
    if not (INDEPENDENT / "score.py").exists():
        pytest.fail(f"{INDEPENDENT} is missing: it lies beside the checkout, in CI too")
    return {t: scored(t) for t in TIERS}


@pytest.mark.parametrize("tier", TIERS)
def test_score_passes(runs, tier):
    assert runs[tier].returncode == 0, runs[tier].stdout[-2000:] + runs[tier].stderr[-2000:]


def test_probabilities_mean_what_they_say_on_the_independent_recordings(runs):
    bets = []
    for t in TIERS:
        answers = json.loads((INDEPENDENT / f"answers-{t}.json").read_text())["recordings"]
        bets += leader_bets(runs[t].stdout, answers)
    assert len(bets) == 30, len(bets)
    edges = [0.0, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0 + 1e-9]
    print("| stated probability | reports | mean p | share right |\n|---|---|---|---|")
    for lo, hi in zip(edges, edges[1:]):
        inside = [(p, ok) for p, ok in bets if lo <= p < hi]
        if not inside:
            continue
        mean_p = sum(p for p, _ in inside) / len(inside)
        share = sum(ok for _, ok in inside) / len(inside)
        print(f"| {lo:.1f}-{min(hi, 1.0):.1f} | {len(inside)} | {mean_p:.3f} | {share:.3f} |")
        if len(inside) >= 5:
            assert abs(mean_p - share) <= 0.10, (lo, hi, mean_p, share)
