#!/usr/bin/python3
"""Plot the GPS offset estimated by anchor_session against the true one (issue 10 figure).

usage: plot_offsets.py STATES.csv [--gps GPS.tum --truth TRUTH.tum] [--out offsets.png]
                       [--window 10] [--title TEXT]

STATES.csv is anchor_session's --states-out file, or process_bag's online_offsets_<filter>.csv
(same columns: the filter's online estimate with map.feedback). With --gps and --truth (TUM, same world
frame, base_link) the true offset is gps - truth at every fix (dots) and its moving mean over
--window seconds (line: the white noise averaged out), shown against the estimate with its 2-sigma
band. Without them only the estimate is plotted. The figure is written atomically.
"""
import argparse
import os
import sys
import tempfile

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_tum(path):
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.shape[1] != 8:
        sys.exit("%s: expected 8 columns 't x y z qx qy qz qw', got %d" % (path, data.shape[1]))
    return data[:, 0], data[:, 1:4]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("states")
    parser.add_argument("--gps")
    parser.add_argument("--truth")
    parser.add_argument("--out", default="offsets.png")
    parser.add_argument("--title", default="GPS offset: estimated (anchor smoother) vs true")
    parser.add_argument("--window", type=float, default=10.0,
                        help="[s] moving-mean window of GPS - truth (removes the white noise)")
    args = parser.parse_args()
    if (args.gps is None) != (args.truth is None):
        sys.exit("--gps and --truth go together")

    states = np.genfromtxt(args.states, delimiter=",", names=True)
    t0 = states["t"][0]
    t = states["t"] - t0
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(9, 8))
    true_t = true_offset = None
    if args.truth:
        tg, pg = read_tum(args.gps)
        tt, pt = read_tum(args.truth)
        inside = (tg >= tt[0]) & (tg <= tt[-1])
        true_t = tg[inside] - t0
        true_offset = np.column_stack(
            [pg[inside, i] - np.interp(tg[inside], tt, pt[:, i]) for i in range(3)])
        # Moving mean over +-window/2 by cumulative sums (stamps need not be regular).
        cums = np.vstack([np.zeros(3), np.cumsum(true_offset, axis=0)])
        lo = np.searchsorted(true_t, true_t - 0.5 * args.window, side="left")
        hi = np.searchsorted(true_t, true_t + 0.5 * args.window, side="right")
        true_mean = (cums[hi] - cums[lo]) / (hi - lo)[:, None]
    registered = states["registrations"] > 0
    for i, (axis, name) in enumerate(zip(axes, ["east", "north", "up"])):
        est = states["offset_" + "xyz"[i]]
        std = states["offset_std_" + "xyz"[i]]
        if true_offset is not None:
            axis.plot(true_t, true_offset[:, i], ",", color="0.6", label="GPS - truth (per fix)")
            axis.plot(true_t, true_mean[:, i], color="k", lw=1.0,
                      label="GPS - truth (%g s mean)" % args.window)
        axis.fill_between(t, est - 2 * std, est + 2 * std, color="C0", alpha=0.25,
                          label="estimate 2-sigma")
        axis.plot(t, est, color="C0", label="estimated offset")
        axis.plot(t[registered], np.full(registered.sum(), axis.get_ylim()[0]), "|", color="C2",
                  label="registered")
        axis.set_ylabel(name + " offset [m]")
        axis.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right", fontsize="small", ncol=2)
    axes[-1].set_xlabel("time since session start [s]")
    fig.suptitle(args.title)
    fig.tight_layout()
    out_dir = os.path.dirname(os.path.abspath(args.out))
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=out_dir)
    os.close(fd)
    os.chmod(tmp, 0o644)
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, args.out)
    print("wrote", args.out)


if __name__ == "__main__":
    main()
