#!/usr/bin/env python3
"""Plots of one `walkex plan` folder (its plan.csv), with matplotlib: `walkex plot PLAN_DIR`.

Writes into OUT (default PLAN_DIR/plots):
  plan_base.png       the base's position and heading over time
  plan_joints.png     the legs' joint positions over time
  plan_contacts.png   the contact schedule: each wheel's stance (bar) or swing (gap)
  plan_path.png       the base path and the wheels' planned contacts from above
  plan_margins.png    the constraints' margins over time (limits from plan.json's planner.yaml
                      and machine.yaml): static stability, joint limits, base roll/pitch, base
                      rate, shovel speed
Exit 0 written, 2 bad input (one line on stderr), 3 matplotlib missing.
"""
import json
import math
import os
import sys

from plot_common import command_line, read_columns, save

LEGS = ["LF", "RF", "LH", "RH"]


def read_plan(path):
    return read_columns(path, "t", "plan.csv")


def main():
    r = command_line(__doc__, "plan", "plan.csv",
                     lambda d: (read_plan(os.path.join(d, "plan.csv")), d))
    if isinstance(r, int):
        return r
    (plan, folder), out, plt = r
    t = plan["t"]

    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for k in ["base_x", "base_y", "base_z"]:
        axes[0].plot(t, plan[k], lw=1.2, label=k)
    axes[0].set_ylabel("m")
    axes[0].legend(loc="best")
    yaw = [math.degrees(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
           for x, y, z, w in zip(plan["base_qx"], plan["base_qy"], plan["base_qz"], plan["base_qw"])]
    axes[1].plot(t, yaw, "k-", lw=1.2)
    axes[1].set_ylabel("heading, °")
    axes[1].set_xlabel("time, s")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].set_title("planned base")
    print(save(fig, out, "plan_base.png"))
    plt.close(fig)

    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for ax, joint in zip(axes, ["HAA", "HFE", "STEER"]):
        for leg in LEGS:
            ax.plot(t, plan[f"q_{leg}_{joint}"], lw=1, label=leg)
        ax.set_ylabel(f"{joint}, rad")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", ncol=4)
    axes[-1].set_xlabel("time, s")
    axes[0].set_title("planned leg joints")
    print(save(fig, out, "plan_joints.png"))
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 2.8))
    for i, leg in enumerate(LEGS):
        stance = plan[f"stance_{leg}"]
        spans, start = [], None
        for k, s in enumerate(stance):
            if s > 0.5 and start is None:
                start = t[k]
            if s <= 0.5 and start is not None:
                spans.append((start, t[k] - start))
                start = None
        if start is not None:
            spans.append((start, t[-1] - start))
        ax.broken_barh(spans, (i - 0.35, 0.7), color="tab:green")
    ax.set_yticks(range(len(LEGS)))
    ax.set_yticklabels(LEGS)
    ax.set_xlabel("time, s")
    ax.set_title("contact schedule (bar: stance, gap: swing)")
    ax.grid(alpha=0.3, axis="x")
    print(save(fig, out, "plan_contacts.png"))
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 6))
    for leg in LEGS:
        xs = [x for x, s in zip(plan[f"wheel_{leg}_x"], plan[f"stance_{leg}"]) if s > 0.5]
        ys = [y for y, s in zip(plan[f"wheel_{leg}_y"], plan[f"stance_{leg}"]) if s > 0.5]
        ax.plot(xs, ys, ".", ms=2, label=f"{leg} in stance")
    ax.plot(plan["base_x"], plan["base_y"], "m-", lw=1.5, label="base")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.legend(loc="best")
    ax.grid(alpha=0.3)
    ax.set_title("planned base path and wheel contacts from above")
    print(save(fig, out, "plan_path.png"))
    plt.close(fig)
    margins(plan, folder, out, plt)
    return 0


def stability(plan):
    """The CoM's ground projection's distance inside the stance wheels' support polygon (their
    convex hull; negative: outside), per point."""
    out = []
    for k in range(len(plan["t"])):
        pts = [(plan[f"wheel_{leg}_x"][k], plan[f"wheel_{leg}_y"][k]) for leg in LEGS
               if plan[f"stance_{leg}"][k] > 0.5]
        c = (plan["com_x"][k], plan["com_y"][k])
        if len(pts) < 3:
            out.append(float("nan"))
            continue
        cx = sum(x for x, _ in pts) / len(pts)
        cy = sum(y for _, y in pts) / len(pts)
        pts.sort(key=lambda p: math.atan2(p[1] - cy, p[0] - cx))  # counter-clockwise
        m = math.inf
        for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]):
            ex, ey = x1 - x0, y1 - y0
            m = min(m, (ex * (c[1] - y0) - ey * (c[0] - x0)) / math.hypot(ex, ey))
        out.append(m)
    return out


def margins(plan, folder, out, plt):
    """Each sampled point's distance to the planner's limits (negative: violated); the stability
    margin from plan.csv's CoM columns (a plan written before them has none)."""
    try:
        with open(os.path.join(folder, "plan.json")) as f:
            values = json.load(f)["configuration"]["values"]
        limits, joints = values["planner"]["limits"], values["machine"]["joints"]
    except (OSError, ValueError, KeyError):
        return None
    t = plan["t"]
    rows = []
    worst = []
    for k in range(len(t)):
        m = math.inf
        for name, j in joints.items():
            lo, hi = j["limits"].get("lower"), j["limits"].get("upper")
            q = plan.get(f"q_{name}")
            if lo is None or hi is None or q is None:
                continue
            m = min(m, q[k] - lo, hi - q[k])
        worst.append(m)
    rows.append(("joint limits, rad or m", worst, limits["joint_limit_margin"]))
    if "com_x" in plan:
        rows.insert(0, ("stability, m", stability(plan), limits["stability_margin_m"]))
    deg = 180.0 / math.pi
    rp = []
    for x, y, z, w in zip(plan["base_qx"], plan["base_qy"], plan["base_qz"], plan["base_qw"]):
        roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
        pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
        rp.append(limits["base_roll_pitch_deg"] - deg * max(abs(roll), abs(pitch)))
    rows.append(("base roll/pitch, °", rp, 0.0))
    rate = [limits["base_angular_rate_dps"] - deg * max(abs(a), abs(b), abs(c))
            for a, b, c in zip(plan["base_wx"], plan["base_wy"], plan["base_wz"])]
    rows.append(("base angular rate, °/s", rate, 0.0))
    if "shovel_vx" in plan:
        speed = [limits["shovel_speed_mps"] - math.sqrt(a * a + b * b + c * c)
                 for a, b, c in zip(plan["shovel_vx"], plan["shovel_vy"], plan["shovel_vz"])]
        rows.append(("shovel speed, m/s", speed, 0.0))
    fig, axes = plt.subplots(len(rows), 1, figsize=(9, 2.2 * len(rows)), sharex=True)
    for ax, (label, v, floor) in zip(axes, rows):
        ax.plot(t, v, "k-", lw=1)
        ax.axhline(floor, color="tab:red", ls="--", lw=0.8)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].set_title("margins to the planner's limits (dashed: the least it may keep)")
    axes[-1].set_xlabel("time, s")
    print(save(fig, out, "plan_margins.png"))
    plt.close(fig)
    return True


if __name__ == "__main__":
    sys.exit(main())
