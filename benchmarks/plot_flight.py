#!/usr/bin/env python3
"""Quick look at one flight: trajectories (coloured by mode) and obstacle paths.

usage: plot_flight.py OUT_DIR [PNG]   (OUT_DIR from `e2coop run ... --out OUT_DIR`)
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    out = sys.argv[1]
    png = sys.argv[2] if len(sys.argv) > 2 else out + "/flight.png"
    uavs = defaultdict(list)
    with open(out + "/trajectory.csv") as f:
        for r in csv.DictReader(f):
            uavs[int(r["uav"])].append((float(r["x"]), float(r["y"]), r["mode"]))
    obstacles = defaultdict(list)
    with open(out + "/obstacles.csv") as f:
        for r in csv.DictReader(f):
            obstacles[int(r["obstacle"])].append((float(r["x"]), float(r["y"])))
    fig, ax = plt.subplots(figsize=(10, 5))
    for i, pts in sorted(uavs.items()):
        ax.plot([p[0] for p in pts], [p[1] for p in pts], lw=1, label=f"UAV {i}")
        av = [p for p in pts if p[2] == "avoiding"]
        ax.scatter([p[0] for p in av], [p[1] for p in av], s=2, c="k")
    for j, pts in sorted(obstacles.items()):
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "r--", lw=1, label=f"obstacle {j}")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(fontsize=7)
    ax.set_title(out)
    fig.savefig(png, dpi=110, bbox_inches="tight")
    print(png)


if __name__ == "__main__":
    main()
