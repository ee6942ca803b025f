#!/usr/bin/env python3
"""Top view (PNG) of the true track and the GPS fixes of a mission bag, headless.

usage: plot_mission.py <bag> <png> [--datum LAT LON HEIGHT]

GPS fixes (WGS84) are converted to the local ENU `map` frame at the datum through ECEF, the
same local tangent plane that GeographicLib's LocalCartesian gives the simulator.
"""
import argparse
import math
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import rosbag  # noqa: E402

WGS84_A = 6378137.0  # semi-major axis [m]
WGS84_F = 1.0 / 298.257223563
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)
DEFAULT_DATUM = (47.32023, 8.553017, 406.0)  # docs/conventions.md [deg, deg, m]


def geodetic_to_ecef(lat_deg, lon_deg, height_m):
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    n = WGS84_A / np.sqrt(1.0 - WGS84_E2 * np.sin(lat) ** 2)
    return np.stack([(n + height_m) * np.cos(lat) * np.cos(lon),
                     (n + height_m) * np.cos(lat) * np.sin(lon),
                     (n * (1.0 - WGS84_E2) + height_m) * np.sin(lat)], axis=-1)


def geodetic_to_enu(lat_deg, lon_deg, height_m, datum):
    origin = geodetic_to_ecef(*datum)
    d = geodetic_to_ecef(np.asarray(lat_deg), np.asarray(lon_deg), np.asarray(height_m)) - origin
    lat0, lon0 = math.radians(datum[0]), math.radians(datum[1])
    east = -math.sin(lon0) * d[..., 0] + math.cos(lon0) * d[..., 1]
    north = (-math.sin(lat0) * math.cos(lon0) * d[..., 0] - math.sin(lat0) * math.sin(lon0) * d[..., 1]
             + math.cos(lat0) * d[..., 2])
    return east, north


def read_bag(path):
    truth, fixes = [], []
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages(topics=["/ground_truth/odometry", "/gps/fix"]):
            if topic == "/ground_truth/odometry":
                truth.append((msg.pose.pose.position.x, msg.pose.pose.position.y))
            elif all(math.isfinite(v) for v in (msg.latitude, msg.longitude, msg.altitude)):
                fixes.append((msg.latitude, msg.longitude, msg.altitude))
    return np.array(truth).reshape(-1, 2), np.array(fixes).reshape(-1, 3)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bag")
    parser.add_argument("png")
    parser.add_argument("--datum", nargs=3, type=float, default=DEFAULT_DATUM,
                        metavar=("LAT_DEG", "LON_DEG", "HEIGHT_M"))
    args = parser.parse_args(argv)
    try:
        truth, fixes = read_bag(args.bag)
    except Exception as error:  # a corrupt or missing bag: say so, no traceback
        print("plot_mission.py: cannot read %s: %s" % (args.bag, error), file=sys.stderr)
        return 1
    if len(truth) == 0:
        print("plot_mission.py: %s has no /ground_truth/odometry" % args.bag, file=sys.stderr)
        return 1
    figure, axes = plt.subplots(figsize=(8, 7))
    axes.plot(truth[:, 0], truth[:, 1], "k-", linewidth=1.2, label="true track (CoG)")
    if len(fixes):
        east, north = geodetic_to_enu(fixes[:, 0], fixes[:, 1], fixes[:, 2], tuple(args.datum))
        axes.plot(east, north, ".", color="purple", markersize=2, label="GPS fixes (%d)" % len(fixes))
    axes.plot(truth[0, 0], truth[0, 1], "go", label="start")
    axes.set_xlabel("east [m] (map)")
    axes.set_ylabel("north [m] (map)")
    axes.set_aspect("equal", adjustable="datalim")
    axes.grid(True, linewidth=0.3)
    axes.legend(loc="best")
    axes.set_title(os.path.basename(args.bag))
    # Written atomically: a temporary file in the target directory, renamed when complete.
    directory = os.path.dirname(os.path.abspath(args.png))
    handle, temporary = tempfile.mkstemp(suffix=".png", dir=directory)
    os.close(handle)
    try:
        figure.savefig(temporary, dpi=120, format="png")
        os.replace(temporary, args.png)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
    print("plot_mission.py: wrote %s (%d truth poses, %d GPS fixes)" % (args.png, len(truth), len(fixes)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
