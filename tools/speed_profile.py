#!/usr/bin/python3
"""Where in a ribbon mixer the bed moves: for each run folder, over its
snapshots after the first two (snapshots/*.bin, docs/FORMATS.md), the
mass-weighted mean bead speed in shells of distance from the shaft axis (the
axis along z at x = 0, y = casing_width/2, from the run's case.toml), and the
share of the bed's mass in each shell. Shells by bead centre: a coarse bead's
centre stays farther from the trough, so the outermost shell holds fewer.

usage: tools/speed_profile.py RUN_DIR [RUN_DIR ...]
"""
import glob
import re
import struct
import sys

import numpy as np

EDGES_MM = [0, 20, 30, 38, 44, 50, 56, 62, 70]


def read_snapshot(path):
    b = open(path, "rb").read()
    n = struct.unpack("<Q", b[16:24])[0]
    o = 40 + 4 * n  # header, then the ids
    pos = np.frombuffer(b[o:o + 24 * n]).reshape(n, 3)
    vel = np.frombuffer(b[o + 24 * n:o + 48 * n]).reshape(n, 3)
    radius = np.frombuffer(b[o + 72 * n:o + 80 * n])  # after the angular velocities
    return pos, vel, radius


def axis_height(run):
    """casing_width/2 in m (130 mm by default, RibbonMixerSpec)."""
    text = open(run + "/case.toml").read()
    m = re.search(r'^\s*casing_width\s*=\s*"([0-9.]+)\s*mm"', text, re.M)
    return 0.5 * (float(m.group(1)) * 1e-3 if m else 0.130)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    edges = np.array(EDGES_MM) * 1e-3
    print("shells (mm from the axis):", " ".join(f"{a}-{b}" for a, b in zip(EDGES_MM, EDGES_MM[1:])))
    print("each: mean speed in cm/s (share of the mass)")
    for run in sys.argv[1:]:
        y0 = axis_height(run)
        moved, mass = np.zeros(len(edges) - 1), np.zeros(len(edges) - 1)
        for f in sorted(glob.glob(run + "/snapshots/*.bin"))[2:]:
            pos, vel, radius = read_snapshot(f)
            shell = np.digitize(np.hypot(pos[:, 0], pos[:, 1] - y0), edges) - 1
            m, speed = radius ** 3, np.linalg.norm(vel, axis=1)
            inside = (shell >= 0) & (shell < len(mass))
            np.add.at(moved, shell[inside], (m * speed)[inside])
            np.add.at(mass, shell[inside], m[inside])
        cells = [f"{100 * v / w:5.1f} ({w / mass.sum():.2f})" if w > 0 else "    -       " for v, w in zip(moved, mass)]
        print(run.rstrip("/").split("/")[-1], " ".join(cells))


if __name__ == "__main__":
    main()
