#!/usr/bin/python3
"""The rotating drum's two classic measures, from a run folder's snapshots
(snapshots/*.bin, docs/FORMATS.md; the groups' types need format version 2):

- the dynamic angle of repose: the top bead of each 2·d_max-wide column of the
  cross-section (x–y), a straight line fitted through the middle half of the
  surface, its angle to the horizontal;
- radial segregation: for each group, the volume-weighted mean distance of its
  beads from the bed's centroid (x–y) over that of all beads (< 1: the group
  lies in the core), and its enrichment in the core, its volume share within
  the circle about the centroid that holds a quarter of the bed's volume over
  its share of the whole bed (1: mixed, > 1: a core of it).

Each snapshot at or after --from seconds is a row; the last line gives the
medians over them.

usage: tools/drum_analysis.py RUN_DIR [--from SECONDS] [--names coarse,fine]
(numpy: Debian's python3-numpy, in packages.txt; run it with /usr/bin/python3)
"""
import argparse
import glob
import os
import struct

import numpy as np


def read_snapshot(path):
    b = open(path, "rb").read()
    version, n = struct.unpack_from("<I", b, 8)[0], struct.unpack_from("<Q", b, 16)[0]
    time = struct.unpack_from("<d", b, 24)[0]
    o = 40 + 4 * n
    position = np.frombuffer(b, dtype="<f8", count=3 * n, offset=o).reshape(n, 3)
    radius = np.frombuffer(b, dtype="<f8", count=n, offset=o + 72 * n)
    kind = np.frombuffer(b, dtype="<u2", count=n, offset=o + 80 * n) if version == 2 else np.zeros(n, dtype=int)
    return time, position, radius, kind


def repose_angle(xy, radius):
    """Degrees: the slope of the top surface's middle half."""
    width = 4 * radius.max()
    top = xy[:, 1] + radius
    bins = np.floor((xy[:, 0] - xy[:, 0].min()) / width).astype(int)
    columns = [(xy[bins == k, 0].mean(), top[bins == k].max()) for k in np.unique(bins)]
    x = np.array([c[0] for c in columns])
    y = np.array([c[1] for c in columns])
    lo, hi = np.quantile(x, [0.25, 0.75])
    keep = (x >= lo) & (x <= hi)
    slope = np.polyfit(x[keep], y[keep], 1)[0]
    return np.degrees(np.arctan(abs(slope)))


def radial(xy, radius, kind, groups):
    volume = radius ** 3
    centre = (xy * volume[:, None]).sum(0) / volume.sum()
    distance = np.linalg.norm(xy - centre, axis=1)
    mean_all = (distance * volume).sum() / volume.sum()
    order = np.argsort(distance)
    cumulative = np.cumsum(volume[order]) / volume.sum()
    core = np.zeros(len(xy), dtype=bool)
    core[order[cumulative <= 0.25]] = True
    out = []
    for g in groups:
        mine = kind == g
        ratio = (distance[mine] * volume[mine]).sum() / volume[mine].sum() / mean_all
        share_core = volume[mine & core].sum() / volume[core].sum()
        share_all = volume[mine].sum() / volume.sum()
        out.append((ratio, share_core / share_all))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run")
    parser.add_argument("--from", dest="start", type=float, default=0, help="first snapshot time, s")
    parser.add_argument("--names", default="", help="the groups' names, comma-separated, in type order")
    a = parser.parse_args()
    files = sorted(glob.glob(os.path.join(a.run, "snapshots", "*.bin")))
    if not files:
        raise SystemExit(f"{a.run}: no snapshots")
    names = a.names.split(",") if a.names else None
    rows = []
    for f in files:
        time, position, radius, kind = read_snapshot(f)
        if time < a.start:
            continue
        groups = sorted(set(kind.tolist()))
        if names is None:
            names = [f"type{g}" for g in groups]
        rows.append((time, repose_angle(position[:, :2], radius), radial(position[:, :2], radius, kind, groups)))
    if not rows:
        raise SystemExit(f"{a.run}: no snapshot at or after {a.start} s")
    head = "time_s  angle_deg  " + "  ".join(f"{n}:r/r_all {n}:core_enrichment" for n in names)
    print(head)
    for time, angle, per in rows:
        print(f"{time:6.2f}  {angle:9.2f}  " + "  ".join(f"{r:10.3f} {c:10.3f}" for r, c in per))
    angles = np.median([r[1] for r in rows])
    per = np.median(np.array([[x for pair in r[2] for x in pair] for r in rows]), axis=0)
    print(f"median  {angles:9.2f}  " + "  ".join(f"{per[2 * k]:10.3f} {per[2 * k + 1]:10.3f}" for k in range(len(names))))


if __name__ == "__main__":
    main()
