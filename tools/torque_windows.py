#!/usr/bin/python3
"""The blade torque of run folders averaged over time windows: for each
RUN_DIR, the mean of series.csv's blade_torque_Nm over 0.15-0.5 s and
0.5-1.0 s (the windows of docs/RESULTS.md's coarse-grain tests), and each
run's ratio to the first one given.

usage: tools/torque_windows.py RUN_DIR [RUN_DIR ...]
"""
import csv
import sys

WINDOWS = ((0.15, 0.5), (0.5, 1.0))


def window_means(run):
    rows = list(csv.DictReader(open(run + "/series.csv")))
    means = []
    for a, b in WINDOWS:
        values = [float(r["blade_torque_Nm"]) for r in rows if a <= float(r["time_s"]) <= b]
        means.append(sum(values) / len(values) if values else float("nan"))
    return means


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    first = None
    for run in sys.argv[1:]:
        means = window_means(run)
        first = first or means
        cells = "  ".join(f"{a}-{b} s: {m:.4f} N·m (× {m / f:.2f})" for (a, b), m, f in zip(WINDOWS, means, first))
        print(run.rstrip("/").split("/")[-1], cells)


if __name__ == "__main__":
    main()
