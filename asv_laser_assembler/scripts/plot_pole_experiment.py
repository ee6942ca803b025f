#!/usr/bin/env python3
"""Box plots of the pole experiment (Hitz et al. 2014, Fig. 6 right): RMS of the line fit and
inclination of the fitted line per pose source, from the pole_sweeps.csv of pole_experiment.

usage: plot_pole_experiment.py pole_sweeps.csv out.png
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rms, inclination, order = {}, {}, []
    with open(sys.argv[1], newline="") as f:
        for row in csv.DictReader(f):
            if row["source"] not in order:
                order.append(row["source"])
            if row["valid"] != "1":
                continue
            rms.setdefault(row["source"], []).append(float(row["rms_m"]) * 100.0)
            inclination.setdefault(row["source"], []).append(float(row["inclination_deg"]))
    if not rms:
        sys.exit("no valid sweep in " + sys.argv[1])
    labels = [s for s in order if s in rms]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    axes[0].boxplot([rms[s] for s in labels])
    axes[0].set_ylabel("RMS distance to fitted line [cm]")
    axes[1].boxplot([inclination[s] for s in labels])
    axes[1].set_ylabel("inclination from vertical [deg]")
    for ax in axes:
        ax.set_xticks(range(1, len(labels) + 1))
        ax.set_xticklabels(labels, rotation=20)
        ax.grid(True, axis="y", alpha=0.3)
    counts = ", ".join("%s %d" % (s, len(rms[s])) for s in labels)
    fig.suptitle("Pole experiment, valid sweeps per source: " + counts)
    fig.tight_layout()
    tmp = sys.argv[2] + ".tmp.png"
    fig.savefig(tmp, dpi=100)
    os.replace(tmp, sys.argv[2])  # atomic: a reader never sees half a PNG


if __name__ == "__main__":
    main()
