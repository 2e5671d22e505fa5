#!/usr/bin/env python3
"""Figures of an `e2coop bench` run, from its summary.csv (and, for trajectories, nothing else).

usage: plot_bench.py OUT_DIR      writes OUT_DIR/figures/*.png

For every sweep key, one figure per metric group: turning energy, avoidance energy, minimum distance to an obstacle,
minimum distance between members, planning time, against the swept value, one line per planner,
error bars one standard deviation. Other sweep keys, if any, split the lines.
Needs matplotlib (Debian's python3-matplotlib is for /usr/bin/python3).
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METRICS = [
    ("turning_energy", "turning energy (J)", "Turning energy"),
    ("avoidance_energy", "avoidance energy (J)",
     "Avoidance energy (flight energy above the obstacle-free flight)"),
    ("min_obstacle_distance", "closest approach to an obstacle (m)", "Minimum obstacle distance"),
    ("min_uav_distance", "closest approach between members (m)", "Minimum member distance"),
    ("plan_time_mean_us", "planning time per member and step (us)", "Planning time"),
]

LABELS = {
    "obstacles[0].speed": "obstacle speed v_obs (m/s)",
    "safety.d_obs": "D_obs (m)",
    "safety.d_v2v": "D_v2v (m)",
    "swarm.count": "swarm size N",
    "swarm.radius": "formation radius tau (m)",
    "planner.lambda1": "lambda1",
}


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main():
    out = sys.argv[1]
    with open(os.path.join(out, "summary.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print("plot_bench.py: summary.csv has no rows", file=sys.stderr)
        return 1
    fixed = {"point", "planner", "runs"}
    keys = [k for k in rows[0].keys() if k not in fixed and not k.rsplit("_", 1)[-1] in ("mean", "std", "min", "max")]
    name = os.path.basename(os.path.normpath(out))
    figdir = os.path.join(out, "figures")
    os.makedirs(figdir, exist_ok=True)
    written = []
    for key in keys or [None]:
        others = [k for k in keys if k != key]
        for metric, ylabel, title in METRICS:
            if metric + "_mean" not in rows[0]:
                continue
            lines = defaultdict(list)
            for r in rows:
                x = number(r[key]) if key else 0.0
                y = number(r[metric + "_mean"])
                if x is None or y is None:
                    continue
                label = r["planner"] + "".join(f", {k}={r[k]}" for k in others)
                lines[label].append((x, y, number(r[metric + "_std"]) or 0.0))
            if not lines:
                continue
            fig, ax = plt.subplots(figsize=(6.4, 4.2))
            for label, pts in sorted(lines.items()):
                pts.sort()
                ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts],
                            marker="o", ms=4, capsize=3, lw=1.2, label=label)
            ax.set_xlabel(LABELS.get(key, key) if key else "")
            ax.set_ylabel(ylabel)
            ax.set_title(f"{title}: {name}")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
            stem = f"{metric}" + (f"_vs_{key.replace('[', '').replace(']', '').replace('.', '_')}" if key else "")
            path = os.path.join(figdir, stem + ".png")
            fig.savefig(path, dpi=120, bbox_inches="tight")
            plt.close(fig)
            written.append(path)
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
