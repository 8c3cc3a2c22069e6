#!/usr/bin/env python3
"""Plots of one `walkex sweep` folder (its sweep.json), with matplotlib, for `walkex report`.

Writes into OUT (default SWEEP_DIR/plots):
  scatter.png      pass (o) and fail (x) over the two most influential numeric parameters
  histograms.png   each limited metric's values over the samples, its limit marked
and prints the parameters' importance, one line each, most influential first.

Importance: |point-biserial correlation| between a parameter's drawn values and pass (1) / fail
(0) over the samples that ran through; 0 where every sample passed or failed alike, or the
parameter did not vary. A simple, stated measure: it finds a monotone influence, not an
interaction or a sweet spot.
Exit 0 written, 2 bad input (one line on stderr), 3 matplotlib missing.
"""
import json
import math
import os
import sys

from plot_common import command_line, save


def numeric(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def importance(xs, ys):
    n = len(xs)
    if n < 3:
        return 0.0
    mx, my = sum(xs) / n, sum(ys) / n
    sx = math.sqrt(sum((x - mx) ** 2 for x in xs))
    sy = math.sqrt(sum((y - my) ** 2 for y in ys))
    if sx == 0 or sy == 0:
        return 0.0
    return abs(sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / (sx * sy))


def read_sweep(folder):
    """The samples that ran through and the drawn keys of FOLDER/sweep.json."""
    path = os.path.join(folder, "sweep.json")
    try:
        with open(path) as f:
            sweep = json.load(f)
        samples = [s for s in sweep["samples"] if s.get("status") in ("passed", "failed")]
        keys = [q["key"] for q in sweep["sweep"]["parameters"]]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise ValueError(f"{path}: not a sweep's sweep.json ({e})")
    return samples, keys


def main():
    r = command_line(__doc__, "sweep", "sweep.json", read_sweep)
    if isinstance(r, int):
        return r
    (samples, keys), out, plt = r
    ranked = []
    for k in keys:
        pts = [(s["parameters"].get(k), 1.0 if s["passed"] else 0.0) for s in samples]
        pts = [(x, y) for x, y in pts if numeric(x)]
        ranked.append((importance([x for x, _ in pts], [y for _, y in pts]), k))
    ranked.sort(key=lambda r: -r[0])
    for imp, k in ranked:
        print(f"importance {imp:.3f} {k}")

    if len(ranked) >= 1 and samples:
        kx = ranked[0][1]
        ky = ranked[1][1] if len(ranked) > 1 else None
        fig, ax = plt.subplots(figsize=(7, 5.5))
        for ok, marker, colour, label in [(True, "o", "tab:green", "passed"), (False, "x", "tab:red", "failed")]:
            sel = [s for s in samples if s["passed"] == ok]
            xs = [s["parameters"].get(kx) for s in sel]
            ys = [s["parameters"].get(ky) if ky else 0.0 for s in sel]
            pts = [(x, y) for x, y in zip(xs, ys) if numeric(x) and numeric(y)]
            ax.scatter([x for x, _ in pts], [y for _, y in pts], marker=marker, c=colour, label=f"{label} ({len(sel)})")
        ax.set_xlabel(f"{kx} (importance {ranked[0][0]:.2f})")
        if ky:
            ax.set_ylabel(f"{ky} (importance {ranked[1][0]:.2f})")
        ax.legend(loc="best")
        ax.grid(alpha=0.3)
        ax.set_title("pass and fail over the two most influential parameters")
        print(save(fig, out, "scatter.png"))
        plt.close(fig)

    limited = sorted({m for s in samples for m in s.get("limits", {})})
    if limited:
        cols = min(3, len(limited))
        rows = (len(limited) + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3 * rows), squeeze=False)
        for ax, m in zip([x for r in axes for x in r], limited):
            vals = [s["metrics"][m] for s in samples if numeric(s["metrics"].get(m))]
            ax.hist(vals, bins=20, color="tab:blue", alpha=0.8)
            lim = next((s["limits"][m] for s in samples if m in s.get("limits", {})), None)
            for bound in ([lim] if numeric(lim) else [lim.get("min"), lim.get("max")] if isinstance(lim, dict) else []):
                if numeric(bound):
                    ax.axvline(bound, color="tab:red", ls="--")
            ax.set_title(m, fontsize=9)
        for ax in [x for r in axes for x in r][len(limited):]:
            ax.axis("off")
        print(save(fig, out, "histograms.png"))
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
