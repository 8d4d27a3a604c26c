#!/usr/bin/python3
"""How much of a bed is in motion: for each run folder, over its snapshots
after the first two (snapshots/*.bin, docs/FORMATS.md), the mass fraction of
the beads faster than 0.02, 0.05 and 0.1 m/s and the mass-weighted quartiles
of the bead speed.

usage: tools/moving_fraction.py RUN_DIR [RUN_DIR ...]
"""
import glob
import struct
import sys

import numpy as np


def read_snapshot(path):
    b = open(path, "rb").read()
    n = struct.unpack("<Q", b[16:24])[0]
    o = 40 + 4 * n  # header, then the ids
    vel_at = o + 24 * n  # after the positions
    vel = np.frombuffer(b[vel_at:vel_at + 24 * n]).reshape(n, 3)
    r_at = vel_at + 48 * n  # after the velocities and the angular velocities
    radius = np.frombuffer(b[r_at:r_at + 8 * n])
    return vel, radius


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for run in sys.argv[1:]:
        fractions = {0.02: [], 0.05: [], 0.1: []}
        quartiles = []
        for f in sorted(glob.glob(run + "/snapshots/*.bin"))[2:]:
            vel, radius = read_snapshot(f)
            speed, mass = np.linalg.norm(vel, axis=1), radius ** 3
            for threshold, values in fractions.items():
                values.append(mass[speed > threshold].sum() / mass.sum())
            order = np.argsort(speed)
            cumulative = np.cumsum(mass[order]) / mass.sum()
            quartiles.append([speed[order][np.searchsorted(cumulative, p)] for p in (0.25, 0.5, 0.75)])
        q = np.mean(quartiles, 0)
        print(run.rstrip("/").split("/")[-1],
              " ".join(f"> {t:.2f} m/s: {np.mean(v):.2f}" for t, v in fractions.items()),
              f" speed quartiles {q[0]:.3f} {q[1]:.3f} {q[2]:.3f} m/s")


if __name__ == "__main__":
    main()
