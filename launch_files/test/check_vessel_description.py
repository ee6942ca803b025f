#!/usr/bin/env python3
"""The one vessel description: launch_files/urdf/asv.urdf (what boat.launch publishes on
/tf_static) must hold the mountings the simulator's scenarios of that boat put in their bags
(`frames` of each scenario), so that a live run and a simulated one pose the sensors alike.
Fails naming the frame, the field and both values; the scenarios of another vessel are listed
below with the reason, and a scenario in neither list fails too (decide which it is).

usage: check_vessel_description.py <repository root>
"""
import math
import os
import sys
import xml.etree.ElementTree as ET

import yaml

# Scenarios of the paper's boat, whose mountings asv.urdf describes.
SAME_BOAT = ["windy_waves", "calm_day", "drift", "pole_drift", "rough"]
# Another vessel, its own mountings (a URDF of its own would describe it).
OTHER_VESSELS = {"ship_swell": "a 30 m ship with its own sensor places"}
TOLERANCE = 1e-9  # [m], [rad]: the same numbers written twice


def urdf_mountings(path):
    mountings = {}
    for joint in ET.parse(path).getroot().iter("joint"):
        if joint.get("type") != "fixed":
            continue
        parent = joint.find("parent").get("link")
        child = joint.find("child").get("link")
        origin = joint.find("origin")
        xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()]
        rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()]
        mountings[child] = (parent, xyz, rpy)
    return mountings


def main(root):
    urdf = urdf_mountings(os.path.join(root, "launch_files", "urdf", "asv.urdf"))
    folder = os.path.join(root, "asv_simulation", "config", "scenarios")
    problems, checked = [], 0
    for name in sorted(f[:-5] for f in os.listdir(folder) if f.endswith(".yaml")):
        if name in OTHER_VESSELS:
            continue
        if name not in SAME_BOAT:
            problems.append("%s.yaml is in neither list of %s" % (name, os.path.basename(__file__)))
            continue
        with open(os.path.join(folder, name + ".yaml")) as f:
            frames = yaml.safe_load(f)["frames"]
        for frame, mount in sorted(frames.items()):
            checked += 1
            if frame not in urdf:
                problems.append("%s.yaml: frame %s is not a fixed joint of asv.urdf" % (name, frame))
                continue
            parent, xyz, rpy = urdf[frame]
            if parent != "base_link":
                problems.append("asv.urdf: %s hangs from %s, not base_link" % (frame, parent))
            for field, mine, theirs in (("translation", xyz, mount["translation"]),
                                        ("rotation_rpy", rpy, mount["rotation_rpy"])):
                if any(abs(a - b) > TOLERANCE for a, b in zip(mine, theirs)) or \
                        len(mine) != len(theirs) or not all(map(math.isfinite, mine)):
                    problems.append("%s: %s %s = %s in %s.yaml but %s in asv.urdf"
                                    % (frame, field, "xyz" if field == "translation" else "rpy",
                                       theirs, name, mine))
        missing = sorted(set(urdf) - set(frames))
        if missing:
            problems.append("%s.yaml has no frames %s that asv.urdf mounts" % (name, missing))
    for p in problems:
        print("check_vessel_description: " + p)
    if problems:
        print("check_vessel_description: FAILED: %d problem(s)" % len(problems))
        return 1
    print("check_vessel_description: ok: %d frames of %d scenarios match asv.urdf (%s: %s)"
          % (checked, len(SAME_BOAT), ", ".join(OTHER_VESSELS), "; ".join(OTHER_VESSELS.values())))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
