"""The reliability diagram of the diagnosis's probabilities: the trust suite's reports binned by
the stated probability of their most probable hypothesis, against the share of them that is right.
Reads the bets the suite writes (tests/diagnose_suite.rs, with HYDROWAVE_TRUST_OUT set) and writes
a PNG; scripts/bench runs both.

    python benches/reliability.py target/trust/bets.csv --out target/bench/reliability.png
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

EDGES = [0.0, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0 + 1e-9]


def bins(bets):
    out = []
    for lo, hi in zip(EDGES, EDGES[1:]):
        inside = [b for b in bets if lo <= b[0] < hi]
        n = len(inside)
        mean = sum(b[0] for b in inside) / n if n else float("nan")
        right = sum(b[1] for b in inside) / n if n else float("nan")
        out.append((lo, min(hi, 1.0), n, mean, right))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bets")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    with open(a.bets) as f:
        bets = [(float(r["probability"]), r["right"] == "true") for r in csv.DictReader(f)]
    table = bins(bets)
    print(f"reliability of {len(bets)} reports\n  bin      reports  mean p  share right")
    for lo, hi, n, mean, right in table:
        print(f"  {lo:.1f}-{hi:.1f} {n:>8} {mean:>7.3f} {right:>12.3f}")
    fig, ax = plt.subplots(figsize=(6.5, 5.5), dpi=120)
    ax.plot([0, 1], [0, 1], color="0.6", lw=1, label="stated = observed")
    ax.fill_between([0, 1], [-0.1, 0.9], [0.1, 1.1], color="0.9", label="within 10 points")
    for lo, hi, n, mean, right in table:
        if n == 0:
            continue
        ax.plot([lo, hi], [right, right], color="tab:blue", lw=3)
        ax.plot(mean, right, "o", color="tab:blue", ms=5 + 1.5 * n ** 0.5)
        ax.annotate(f"{n}", (mean, right), textcoords="offset points", xytext=(6, -14), fontsize=9)
    ax.plot([], [], "o-", color="tab:blue", label="share right (dot at mean p, size ~ reports)")
    ax.set_xlim(0, 1.02)
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("stated probability of the report's most probable hypothesis")
    ax.set_ylabel("share of those reports that are right")
    ax.set_title(f"Reliability of the diagnosis ({len(bets)} reports of the trust suite)")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
