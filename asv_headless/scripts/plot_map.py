#!/usr/bin/env python3
"""Top view of a map.pcd written by asv_map_maintenance, the three point states coloured.

Reads the binary PCD's header for its fields (p_dynamic among them) and writes a PNG: static
points in grey, dynamic ones in yellow as in the paper's Fig. 7, unknown ones (not re-observed
enough to say: P(dynamic) between the map config's two thresholds) in light blue, optionally with
the boat's trajectory (a TUM file) on top. The thresholds come from the map maintenance config
(--map-config, default the package's config/map_maintenance.yaml).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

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


def thresholds(map_config):
    """(static, dynamic) P(dynamic) thresholds of a map maintenance config."""
    if map_config is None:
        try:
            import rospkg
            map_config = os.path.join(rospkg.RosPack().get_path("asv_map_maintenance"), "config",
                                      "map_maintenance.yaml")
        except Exception as e:  # noqa: BLE001 - any lookup failure means: say which flag helps
            sys.exit("plot_map: asv_map_maintenance not found (%s): pass --map-config" % e)
    with open(map_config) as f:
        m = yaml.safe_load(f)["map"]
    return float(m["static_probability_threshold"]), float(m["dynamic_probability_threshold"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("map", help="map.pcd")
    parser.add_argument("output", help="PNG to write")
    parser.add_argument("--trajectory", help="TUM trajectory to draw on top")
    parser.add_argument("--map-config", help="map maintenance YAML whose thresholds classify points")
    args = parser.parse_args()
    static_below, dynamic_from = thresholds(args.map_config)
    points = read_pcd(args.map)
    p = points["p_dynamic"]
    static, dynamic = p < static_below, p >= dynamic_from
    unknown = ~static & ~dynamic
    fig, ax = plt.subplots(figsize=(9, 9))
    for mask, size, colour, name in ((static, 0.3, "0.45", "static"), (unknown, 0.3, "lightskyblue", "unknown"),
                                     (dynamic, 0.6, "gold", "dynamic")):
        ax.scatter(points["x"][mask], points["y"][mask], s=size, c=colour, label="%s (%d)" % (name, mask.sum()))
    if args.trajectory and os.path.exists(args.trajectory):
        t = np.loadtxt(args.trajectory, comments="#").reshape(-1, 8)
        ax.plot(t[:, 1], t[:, 2], "-", color="tab:blue", linewidth=1, label="boat")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east [m] (map)")
    ax.set_ylabel("north [m] (map)")
    ax.set_title(os.path.basename(os.path.dirname(os.path.abspath(args.map))) + ": map, dynamic (P >= %.2f) in yellow, unknown in blue" % dynamic_from)
    ax.legend(loc="best", markerscale=10)
    ax.grid(True, alpha=0.3)
    tmp = args.output + ".tmp.png"
    fig.savefig(tmp, dpi=130, bbox_inches="tight")
    os.replace(tmp, args.output)
    print("plot_map: wrote %s (%d points: %d static, %d dynamic, %d unknown)"
          % (args.output, len(points), static.sum(), dynamic.sum(), unknown.sum()))


if __name__ == "__main__":
    main()
