#!/usr/bin/env python3
"""The state estimator's Monte-Carlo consistency test over several runs of one scenario.

Reads the log.csv of each run (`walkex run … --estimator tsif`, one seed each), averages the NEES
over the runs at each tick and reports the share of ticks whose average lies inside the two-sided
95 % interval of χ²(runs·9)/runs, then per time window the blocks' means (position, attitude,
velocity; χ²(3) each, expectation 3). Ticks before the filter's alignment (NEES 0) are left out.

    scripts/nees_ensemble.py RUN1/log.csv RUN2/log.csv … [--window 4]
"""
import argparse
import csv
import math
import sys


def chi2_cdf(x, k):
    """Regularised lower incomplete gamma P(k/2, x/2), by its series."""
    a, z = k / 2.0, x / 2.0
    if z <= 0.0:
        return 0.0
    term = total = 1.0 / a
    n = 1
    while term > 1e-16 * total:
        term *= z / (a + n)
        total += term
        n += 1
    return total * math.exp(-z + a * math.log(z) - math.lgamma(a))


def chi2_quantile(p, k):
    lo, hi = 0.0, 10.0 * k + 100.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if chi2_cdf(mid, k) < p:
            lo = mid
        else:
            hi = mid
    return lo


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("logs", nargs="+", help="log.csv of each run")
    ap.add_argument("--window", type=float, default=4.0, help="window length for the per-block means, s")
    args = ap.parse_args()
    columns = ["est_nees", "est_nees_pos", "est_nees_att", "est_nees_vel"]
    runs = []
    for path in args.logs:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in ["time_s"] + columns if c not in (reader.fieldnames or [])]
            if missing:
                sys.exit(f"{path}: line 1: no column {', '.join(missing)} (run with --estimator tsif)")
            runs.append([(float(r["time_s"]), [float(r[c]) for c in columns]) for r in reader])
    n = len(runs)
    ticks = min(len(r) for r in runs)
    lo, hi = chi2_quantile(0.025, 9 * n) / n, chi2_quantile(0.975, 9 * n) / n
    inside = counted = 0
    windows = {}
    for i in range(ticks):
        if any(r[i][1][0] == 0.0 for r in runs):  # still aligning
            continue
        mean = [sum(r[i][1][c] for r in runs) / n for c in range(4)]
        counted += 1
        inside += lo <= mean[0] <= hi
        w = windows.setdefault(int(runs[0][i][0] // args.window), [0, [0.0] * 4])
        w[0] += 1
        w[1] = [a + b for a, b in zip(w[1], mean)]
    print(f"{n} runs, {counted} ticks: the mean NEES inside [{lo:.3f}, {hi:.3f}] (χ²({9 * n})/{n}, 95 %) at "
          f"{100.0 * inside / max(counted, 1):.1f} % of them")
    print("window_s  all(9)  position  attitude  velocity")
    for k in sorted(windows):
        cnt, s = windows[k]
        print(f"{k * args.window:5.0f}–{(k + 1) * args.window:<3.0f} " + "  ".join(f"{v / cnt:7.2f}" for v in s))


if __name__ == "__main__":
    main()
