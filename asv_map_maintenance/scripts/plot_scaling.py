#!/usr/bin/python3
"""Plots the CSV of bench_asv_map_maintenance_scaling to a PNG.

usage: plot_scaling.py SCALING.csv OUT.png

Three panels against the map size (log-log): CPU time of the ICP registration of a 30k-point sweep,
CPU time of one P(dynamic) update with it, and the peak resident memory of the process. One line
per map layout (dense: the harbour sampled ever more finely; shore: more harbour tiles along the
shore beyond 1M points). Rows that failed (ok = 0) are left out and named on stderr.
"""
import csv
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REQUIRED = ("layout", "map_points", "icp_ms", "dynamic_ms", "peak_rss_mib", "ok")


def read_rows(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in REQUIRED if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError("%s: missing columns %s" % (path, ", ".join(missing)))
        rows = []
        for line_no, row in enumerate(reader, start=2):
            if row["ok"] != "1":
                print("%s:%d: %s %s failed, not plotted" % (path, line_no, row["layout"],
                                                           row.get("target_points", "?")),
                      file=sys.stderr)
                continue
            try:
                rows.append({"layout": row["layout"],
                             "map_points": float(row["map_points"]),
                             "icp_ms": float(row["icp_ms"]),
                             "dynamic_ms": float(row["dynamic_ms"]),
                             "peak_rss_mib": float(row["peak_rss_mib"])})
            except ValueError as e:
                raise ValueError("%s:%d: %s" % (path, line_no, e))
    if not rows:
        raise ValueError("%s: no successful rows" % path)
    return rows


def plot(rows, out_path):
    layouts = sorted({r["layout"] for r in rows})
    panels = (("icp_ms", "ICP of a 30k sweep [ms CPU]", 100.0),
              ("dynamic_ms", "P(dynamic) update [ms CPU]", 50.0),
              ("peak_rss_mib", "peak resident memory [MiB]", None))
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for ax, (key, title, target) in zip(axes, panels):
        for layout in layouts:
            pts = sorted((r["map_points"], r[key]) for r in rows if r["layout"] == layout)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=layout)
        if target is not None:
            ax.axhline(target, color="grey", linestyle="--", linewidth=1,
                       label="target (1M map) %.0f ms" % target)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("map points")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.suptitle("asv_map_maintenance scaling (one core)")
    fig.tight_layout()
    # Atomic: a partial PNG never replaces a good one.
    folder = os.path.dirname(os.path.abspath(out_path))
    fd, tmp = tempfile.mkstemp(prefix=".plot_scaling.", suffix=".png", dir=folder)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, out_path)
    except Exception:
        os.unlink(tmp)
        raise


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        plot(read_rows(argv[1]), argv[2])
    except (OSError, ValueError) as e:
        print("plot_scaling: %s" % e, file=sys.stderr)
        return 1
    print("plot written to %s" % argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
