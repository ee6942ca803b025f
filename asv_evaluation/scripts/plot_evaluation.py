#!/usr/bin/env python3
"""Figures of an evaluation folder, in the style of the paper's Fig. 4 and Fig. 5.

Reads what `evaluate` wrote (metrics.csv and trajectories/*.tum) and writes
figures/top_view.png (ground truth, GPS and filters with two zoomed insets) and
figures/metrics_boxplot.png (the five metrics of Eq. 5-9, GPS as baseline).
Plots only: every number is computed by the C++ evaluation, not here.
"""
import argparse
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = {"ground_truth": "black", "gps": "tab:purple", "ic": "tab:brown", "mb3d": "tab:blue",
          "mbcf": "tab:green"}
METRICS = [("e_pos", "position error [m]"), ("e_vel", "velocity error [m/s]"),
           ("d_pos", "position discontinuity [m]"), ("d_vel", "velocity discontinuity [m/s]"),
           ("d_att", "attitude discontinuity [rad]")]


def read_tum(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            rows.append([float(v) for v in line.split()])
    return np.array(rows).reshape(-1, 8)


def save_atomically(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=130, bbox_inches="tight")
    os.replace(tmp, path)
    plt.close(fig)


def plot_top_view(folder, out_dir):
    traj_dir = os.path.join(folder, "trajectories")
    tracks = {}
    for name in ["ground_truth", "gps", "ic", "mb3d", "mbcf"]:
        path = os.path.join(traj_dir, name + ".tum")
        if os.path.exists(path):
            tracks[name] = read_tum(path)
    if "ground_truth" not in tracks and not tracks:
        return None
    fig, ax = plt.subplots(figsize=(8, 8))
    for name, t in tracks.items():
        style = "." if name == "gps" else "-"
        ax.plot(t[:, 1], t[:, 2], style, color=COLORS.get(name), label=name.upper() if name != "ground_truth" else "GT",
                markersize=2, linewidth=1.2 if name != "ground_truth" else 2.0)
    ax.set_xlabel("east [m] (map)")
    ax.set_ylabel("north [m] (map)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    # Two insets where the GPS strays furthest from the truth (the paper's insets 1 and 2).
    if "ground_truth" in tracks and "gps" in tracks and len(tracks["gps"]) > 10:
        gt, gps = tracks["ground_truth"], tracks["gps"]
        gx = np.interp(gps[:, 0], gt[:, 0], gt[:, 1])
        gy = np.interp(gps[:, 0], gt[:, 0], gt[:, 2])
        err = np.hypot(gps[:, 1] - gx, gps[:, 2] - gy)
        order = np.argsort(-err)
        centres = [order[0]]
        for i in order[1:]:
            if abs(gps[i, 0] - gps[centres[0], 0]) > 30.0:
                centres.append(i)
                break
        for k, i in enumerate(centres):
            inset = ax.inset_axes([0.02 + 0.5 * k, 0.02, 0.32, 0.32])
            cx, cy, half = gps[i, 1], gps[i, 2], max(4.0, 1.5 * err[i])
            for name, t in tracks.items():
                style = "." if name == "gps" else "-"
                inset.plot(t[:, 1], t[:, 2], style, color=COLORS.get(name), markersize=3)
            inset.set_xlim(cx - half, cx + half)
            inset.set_ylim(cy - half, cy + half)
            inset.set_xticks([])
            inset.set_yticks([])
            inset.set_title("(%d)" % (k + 1), fontsize=8)
            ax.indicate_inset_zoom(inset, edgecolor="gray")
    path = os.path.join(out_dir, "top_view.png")
    save_atomically(fig, path)
    return path


def plot_boxplots(folder, out_dir):
    values = defaultdict(lambda: defaultdict(list))
    with open(os.path.join(folder, "metrics.csv")) as f:
        for row in csv.DictReader(f):
            values[row["metric"]][row["series"]].append(float(row["value"]))
    fig, axes = plt.subplots(1, len(METRICS), figsize=(4 * len(METRICS), 4))
    for ax, (metric, label) in zip(axes, METRICS):
        series = values.get(metric, {})
        names = [n for n in ["gps", "ic", "mb3d", "mbcf"] if n in series] + \
            sorted(n for n in series if n not in ("gps", "ic", "mb3d", "mbcf"))
        if names:
            ax.boxplot([series[n] for n in names], labels=[n.upper() for n in names], showfliers=False)
        ax.set_title(label, fontsize=9)
        ax.grid(True, alpha=0.3)
    path = os.path.join(out_dir, "metrics_boxplot.png")
    save_atomically(fig, path)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", help="evaluation folder (holds metrics.csv and trajectories/)")
    args = parser.parse_args()
    if not os.path.exists(os.path.join(args.folder, "metrics.csv")):
        sys.exit("plot_evaluation: %s has no metrics.csv (run evaluate first)" % args.folder)
    out_dir = os.path.join(args.folder, "figures")
    os.makedirs(out_dir, exist_ok=True)
    for path in (plot_top_view(args.folder, out_dir), plot_boxplots(args.folder, out_dir)):
        if path:
            print("plot_evaluation: wrote %s" % path)


if __name__ == "__main__":
    main()
