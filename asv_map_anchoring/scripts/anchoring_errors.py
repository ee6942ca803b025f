#!/usr/bin/python3
"""Median absolute position error of several trajectories against the truth (issue 10 table).

usage: anchoring_errors.py --truth TRUTH.tum NAME=TRAJECTORY.tum [NAME=TRAJECTORY.tum ...]

Every trajectory (TUM, base_link in the same world frame as the truth) is compared with the truth
interpolated at its own stamps; prints a Markdown table of the median 3D and horizontal errors
[m] and each one's change against the first (the raw GPS, by convention).
"""
import argparse
import sys

import numpy as np


def read_tum(path):
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.shape[0] < 2 or data.shape[1] != 8:
        sys.exit("%s: expected at least two rows of 't x y z qx qy qz qw'" % path)
    return data[:, 0], data[:, 1:4]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--truth", required=True)
    parser.add_argument("series", nargs="+", help="NAME=PATH")
    args = parser.parse_args()
    t_truth, p_truth = read_tum(args.truth)
    rows = []
    for item in args.series:
        if "=" not in item:
            sys.exit("series '%s' is not NAME=PATH" % item)
        name, path = item.split("=", 1)
        t, p = read_tum(path)
        inside = (t >= t_truth[0]) & (t <= t_truth[-1])
        if not inside.any():
            sys.exit("%s: no stamp inside the truth's time span" % path)
        truth = np.column_stack([np.interp(t[inside], t_truth, p_truth[:, i]) for i in range(3)])
        e = p[inside] - truth
        rows.append((name, float(np.median(np.linalg.norm(e, axis=1))),
                     float(np.median(np.linalg.norm(e[:, :2], axis=1)))))
    print("| series | median e_pos 3D [m] | vs %s | median horizontal [m] | vs %s |"
          % (rows[0][0], rows[0][0]))
    print("|---|---|---|---|---|")
    for name, e3, e2 in rows:
        print("| %s | %.3f | %+.1f %% | %.3f | %+.1f %% |"
              % (name, e3, 100.0 * (e3 / rows[0][1] - 1.0), e2, 100.0 * (e2 / rows[0][2] - 1.0)))


if __name__ == "__main__":
    main()
