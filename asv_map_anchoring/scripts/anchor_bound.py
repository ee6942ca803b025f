#!/usr/bin/python3
"""Best anchor any method can reach from the sessions' GPS: the bound behind issue 10's figures.

usage: anchor_bound.py SESSION_DIR [SESSION_DIR ...]

Each SESSION_DIR is a process_bag output folder with trajectories/gps.tum and
trajectories/ground_truth.tum (base_link, same world frame). The GPS offset of a fix is
GPS - truth. Registration to a map ties the sessions to each other, never to the true world, so
the only absolute information in N sessions is their GPS: with perfect registrations and
smoothing, the map's anchor error is the mean of the sessions' mean offsets (sessions months apart
have independent offsets), and a boat perfectly localized against that map is off by exactly
that much. Prints, per session, the mean offset over the session and, after each session, the
horizontal error of that ideal anchor; a method claiming less has used the truth.
"""
import sys

import numpy as np


def read_tum(path):
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.shape[0] < 2 or data.shape[1] != 8:
        sys.exit("%s: expected at least two rows of 't x y z qx qy qz qw'" % path)
    return data[:, 0], data[:, 1:4]


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        sys.exit(__doc__)
    means = []
    print("| session | mean GPS offset E, N, U [m] | ideal anchor after it, horizontal [m] |")
    print("|---|---|---|")
    for folder in sys.argv[1:]:
        t_gps, p_gps = read_tum(folder + "/trajectories/gps.tum")
        t_true, p_true = read_tum(folder + "/trajectories/ground_truth.tum")
        inside = (t_gps >= t_true[0]) & (t_gps <= t_true[-1])
        if inside.sum() < 2:
            sys.exit("%s: the GPS and the truth do not overlap in time" % folder)
        offset = np.column_stack(
            [p_gps[inside, i] - np.interp(t_gps[inside], t_true, p_true[:, i]) for i in range(3)])
        means.append(offset.mean(axis=0))
        anchor = np.mean(means, axis=0)
        print("| %s | %.2f, %.2f, %.2f | %.2f |" % (folder.rstrip("/").split("/")[-1], means[-1][0],
                                                   means[-1][1], means[-1][2],
                                                   np.hypot(anchor[0], anchor[1])))


if __name__ == "__main__":
    main()
