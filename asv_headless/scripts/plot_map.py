#!/usr/bin/env python3
"""Top view of a map.pcd written by asv_map_maintenance, dynamic points coloured.

Reads the binary PCD's header for its fields (p_dynamic among them) and writes a PNG:
static points (P(dynamic) < 0.5) in grey, dynamic ones in yellow as in the paper's Fig. 7,
optionally with the boat's trajectory (a TUM file) on top.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NUMPY_TYPES = {("F", 4): "<f4", ("F", 8): "<f8", ("U", 4): "<u4", ("U", 8): "<u8", ("I", 4): "<i4"}


def read_pcd(path):
    with open(path, "rb") as f:
        header = {}
        while True:
            line = f.readline()
            if not line:
                sys.exit("plot_map: %s: no DATA line" % path)
            text = line.decode("ascii", "replace").strip()
            if text.startswith("#") or not text:
                continue
            key, _, value = text.partition(" ")
            header[key] = value.split()
            if key == "DATA":
                break
        if header["DATA"] != ["binary"]:
            sys.exit("plot_map: %s: only binary PCD is supported" % path)
        dtype = np.dtype([(name, NUMPY_TYPES[(t, int(s))]) for name, t, s in
                          zip(header["FIELDS"], header["TYPE"], header["SIZE"])])
        count = int(header["POINTS"][0])
        data = np.frombuffer(f.read(dtype.itemsize * count), dtype=dtype, count=count)
    return data


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("map", help="map.pcd")
    parser.add_argument("output", help="PNG to write")
    parser.add_argument("--trajectory", help="TUM trajectory to draw on top")
    parser.add_argument("--threshold", type=float, default=0.5, help="P(dynamic) of a dynamic point")
    args = parser.parse_args()
    points = read_pcd(args.map)
    dynamic = points["p_dynamic"] >= args.threshold
    fig, ax = plt.subplots(figsize=(9, 9))
    ax.scatter(points["x"][~dynamic], points["y"][~dynamic], s=0.3, c="0.45", label="static (%d)" % (~dynamic).sum())
    ax.scatter(points["x"][dynamic], points["y"][dynamic], s=0.6, c="gold", label="dynamic (%d)" % dynamic.sum())
    if args.trajectory and os.path.exists(args.trajectory):
        t = np.loadtxt(args.trajectory, comments="#").reshape(-1, 8)
        ax.plot(t[:, 1], t[:, 2], "-", color="tab:blue", linewidth=1, label="boat")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east [m] (map)")
    ax.set_ylabel("north [m] (map)")
    ax.set_title(os.path.basename(os.path.dirname(os.path.abspath(args.map))) + ": map, P(dynamic) >= %.2f in yellow" % args.threshold)
    ax.legend(loc="best", markerscale=10)
    ax.grid(True, alpha=0.3)
    tmp = args.output + ".tmp.png"
    fig.savefig(tmp, dpi=130, bbox_inches="tight")
    os.replace(tmp, args.output)
    print("plot_map: wrote %s (%d points, %d dynamic)" % (args.output, len(points), dynamic.sum()))


if __name__ == "__main__":
    main()
