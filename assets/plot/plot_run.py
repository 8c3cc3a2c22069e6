#!/usr/bin/env python3
"""Plots of one `walkex run` folder (its log.csv), with matplotlib: `walkex plot RUN_DIR`.

Writes into OUT (default RUN_DIR/plots):
  attitude.png   base height, roll and pitch against the reference over time, the spans where a
                 wheel stood on something above the level ground shaded (the paper's Fig. 8)
  lf_leg.png     the LF leg's HFE angle and its wheel's contact height
  wheels.png     each wheel's normal force and slip
  path.png       reference and executed base paths, the wheel tracks and the support polygon
                 every 2 s, from above (the paper's Fig. 11)
  commands.png   the joints' commands (torques and forces; speeds for velocity joints)
  timing.png     the controller's tick time
Exit 0 written, 2 bad input (one line on stderr), 3 matplotlib missing.
"""
import math
import os
import sys

from plot_common import command_line, read_columns, save

LEGS = ["LF", "RF", "LH", "RH"]
# A wheel's contact this far above where it stood at the start: on an obstacle.
OBSTACLE_M = 0.03


def read_log(path):
    return read_columns(path, "time_s", "log.csv")


def obstacle_spans(log):
    """Time spans where any wheel's contact stood above where it started (a bump, a curb)."""
    t = log["time_s"]
    on = [False] * len(t)
    for leg in LEGS:
        z = log.get(f"contact_z_{leg}_m")
        if not z:
            continue
        z0 = next((v for v in z if math.isfinite(v)), 0.0)
        for i, v in enumerate(z):
            on[i] = on[i] or (math.isfinite(v) and v - z0 > OBSTACLE_M)
    spans, start = [], None
    for i, flag in enumerate(on):
        if flag and start is None:
            start = t[i]
        if not flag and start is not None:
            spans.append((start, t[i]))
            start = None
    if start is not None:
        spans.append((start, t[-1]))
    return spans


def shade(ax, spans):
    for a, b in spans:
        ax.axvspan(a, b, color="orange", alpha=0.2, lw=0)


def plot_all(log, out, plt):
    t = log["time_s"]
    spans = obstacle_spans(log)
    deg = 180.0 / math.pi
    written = []

    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for ax, (key, unit, scale) in zip(axes, [("z", "height, m", 1.0), ("roll", "roll, °", deg),
                                             ("pitch", "pitch, °", deg)]):
        suffix = "_m" if key == "z" else "_rad"
        ax.plot(t, [scale * v for v in log[f"ref_{key}{suffix}"]], "b--", lw=1, label="reference")
        ax.plot(t, [scale * v for v in log[f"base_{key}{suffix}"]], "m-", lw=1.2, label="executed")
        ax.set_ylabel(f"base {unit}")
        shade(ax, spans)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best")
    axes[0].set_title("base attitude (shaded: a wheel on an obstacle)")
    axes[-1].set_xlabel("time, s")
    written.append(save(fig, out, "attitude.png"))
    plt.close(fig)

    fig, axes = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    axes[0].plot(t, log["q_LF_HFE_rad"], "k-", lw=1)
    axes[0].set_ylabel("LF HFE, rad")
    if "contact_z_LF_m" in log:
        axes[1].plot(t, log["contact_z_LF_m"], "k-", lw=1)
    axes[1].set_ylabel("LF contact height, m")
    axes[1].set_xlabel("time, s")
    for ax in axes:
        shade(ax, spans)
        ax.grid(alpha=0.3)
    written.append(save(fig, out, "lf_leg.png"))
    plt.close(fig)

    if "fn_LF_N" in log:
        fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
        for leg in LEGS:
            axes[0].plot(t, [v / 1000 for v in log[f"fn_{leg}_N"]], lw=1, label=leg)
            axes[1].plot(t, log[f"slip_{leg}"], lw=1, label=leg)
        axes[0].set_ylabel("normal force, kN")
        axes[1].set_ylabel("slip")
        axes[1].set_xlabel("time, s")
        axes[0].legend(loc="best", ncol=4)
        for ax in axes:
            shade(ax, spans)
            ax.grid(alpha=0.3)
        written.append(save(fig, out, "wheels.png"))
        plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 6))
    if "contact_x_LF_m" in log:
        # The wheel tracks, and the support polygon (the stance wheels' contacts) every 2 s.
        for leg in LEGS:
            ax.plot(log[f"contact_x_{leg}_m"], log[f"contact_y_{leg}_m"], lw=0.8, alpha=0.6,
                    label=f"{leg} track")
        next_t = t[0]
        for i, ti in enumerate(t):
            if ti + 1e-9 < next_t:
                continue
            next_t = ti + 2.0
            corners = [(log[f"contact_x_{leg}_m"][i], log[f"contact_y_{leg}_m"][i])
                       for leg in ["LF", "RF", "RH", "LH"]
                       if log.get(f"stance_{leg}", [1] * len(t))[i] > 0.5
                       and math.isfinite(log[f"contact_x_{leg}_m"][i])]
            if len(corners) >= 3:
                xs, ys = zip(*(corners + corners[:1]))
                ax.plot(xs, ys, color="grey", lw=0.6)
    ax.plot(log["ref_x_m"], log["ref_y_m"], "b--", lw=1, label="reference")
    ax.plot(log["base_x_m"], log["base_y_m"], "m-", lw=1.2, label="executed")
    ax.plot(log["base_x_m"][0], log["base_y_m"][0], "ko", label="start")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best")
    ax.grid(alpha=0.3)
    ax.set_title("from above: base paths, wheel tracks, support polygon every 2 s")
    written.append(save(fig, out, "path.png"))
    plt.close(fig)

    cmds = [c for c in log if c.startswith("cmd_") and (c.endswith("_Nm") or c.endswith("_N"))]
    fig, ax = plt.subplots(figsize=(9, 5))
    for c in cmds:
        ax.plot(t, [v / 1000 for v in log[c]], lw=0.8, label=c[4:])
    ax.set_ylabel("command, kN·m or kN")
    ax.set_xlabel("time, s")
    ax.legend(loc="upper right", ncol=4, fontsize=6)
    ax.grid(alpha=0.3)
    written.append(save(fig, out, "commands.png"))
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 3))
    ax.plot(t, [v / 1000 for v in log["tick_us"]], "k-", lw=0.6)
    ax.set_ylabel("controller tick, ms")
    ax.set_xlabel("time, s")
    ax.grid(alpha=0.3)
    written.append(save(fig, out, "timing.png"))
    plt.close(fig)
    return written


def main():
    r = command_line(__doc__, "run", "log.csv", lambda d: read_log(os.path.join(d, "log.csv")))
    if isinstance(r, int):
        return r
    log, out, plt = r
    for path in plot_all(log, out, plt):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
