#!/usr/bin/env python3
"""The paper's demonstration figure (Fig. 11): trajectories over the environment field's contours.

usage: plot_demo.py OUT_DIR [PNG]
OUT_DIR comes from `e2coop run SCENARIO --planner E2Coop --out OUT_DIR --field-at T [--field-at T2]`;
one panel per field snapshot: contour lines of the field at time T (log-spaced levels), every
member's track (solid up to T, faint after), the members and the virtual leader at T, each
obstacle's path and its forbidden area (radius D_obs) at T.
"""
import csv
import glob
import json
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_tracks(out):
    tracks = defaultdict(list)
    with open(os.path.join(out, "trajectory.csv")) as f:
        for r in csv.DictReader(f):
            tracks[int(r["uav"])].append((float(r["t"]), float(r["x"]), float(r["y"])))
    obstacles = defaultdict(list)
    with open(os.path.join(out, "obstacles.csv")) as f:
        for r in csv.DictReader(f):
            obstacles[int(r["obstacle"])].append((float(r["t"]), float(r["x"]), float(r["y"])))
    return tracks, obstacles


def read_field(path):
    xs, ys, phi = [], [], []
    with open(path) as f:
        for r in csv.DictReader(f):
            xs.append(float(r["x"]))
            ys.append(float(r["y"]))
            phi.append(float(r["phi"]))
    ux, uy = sorted(set(xs)), sorted(set(ys))
    grid = np.array(phi).reshape(len(uy), len(ux))
    return np.array(ux), np.array(uy), grid


def main():
    out = sys.argv[1]
    png = sys.argv[2] if len(sys.argv) > 2 else os.path.join(out, "demo.png")
    snaps = sorted(glob.glob(os.path.join(out, "field_*.json")),
                   key=lambda p: float(os.path.basename(p)[6:-5]))
    if not snaps:
        print("plot_demo.py: no field_*.json in " + out + " (run with --field-at T)", file=sys.stderr)
        return 1
    tracks, obstacles = read_tracks(out)
    fig, axes = plt.subplots(1, len(snaps), figsize=(6.5 * len(snaps), 5.2), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, meta_path in zip(axes[0], snaps):
        with open(meta_path) as f:
            meta = json.load(f)
        t = meta["t"]
        gx, gy, phi = read_field(meta_path[:-5] + ".csv")
        positive = phi[phi > 0]
        if positive.size:
            levels = np.geomspace(max(positive.min(), positive.max() * 1e-3), positive.max(), 18)
            ax.contour(gx, gy, np.maximum(phi, levels[0] * 0.5), levels=levels, cmap="viridis",
                       linewidths=0.6, norm=matplotlib.colors.LogNorm())
        for i, pts in sorted(tracks.items()):
            c = colours[i % len(colours)]
            before = [(x, y) for (tt, x, y) in pts if tt <= t + 1e-9]
            after = [(x, y) for (tt, x, y) in pts if tt >= t - 1e-9]
            ax.plot([p[0] for p in before], [p[1] for p in before], color=c, lw=1.4, label=f"UAV {i}")
            ax.plot([p[0] for p in after], [p[1] for p in after], color=c, lw=0.8, alpha=0.35)
        for j, pts in sorted(obstacles.items()):
            ax.plot([p[1] for p in pts], [p[2] for p in pts], "r--", lw=0.9,
                    label="obstacle path" if j == 0 else None)
        for k, (x, y) in enumerate(meta["obstacles"]):
            ax.add_patch(plt.Circle((x, y), meta["d_obs"], color="r", alpha=0.15, lw=0))
            ax.plot(x, y, "rx", ms=7, label="obstacle at t" if k == 0 else None)
        mx = [m[0] for m in meta["members"]]
        my = [m[1] for m in meta["members"]]
        ax.plot(mx, my, "k^", ms=5, label="members at t")
        ax.plot(meta["leader"][0], meta["leader"][1], "k*", ms=11, label="virtual leader")
        ax.set_xlim(gx.min(), gx.max())
        ax.set_ylim(gy.min(), gy.max())
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(f"t = {t:.1f} s: field contours, D_obs = {meta['d_obs']:g} m")
        ax.legend(fontsize=7, loc="upper left")
    fig.suptitle(os.path.basename(os.path.normpath(out)) + ": E2Coop flight over the environment field")
    fig.savefig(png, dpi=120, bbox_inches="tight")
    print(png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
