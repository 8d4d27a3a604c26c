#!/usr/bin/python3
"""Plots the blade torque of several run folders against time, as means over
windows of 0.1 s (series.csv, column blade_torque_Nm), with gnuplot.

usage: tools/torque_plot.py OUT.png TITLE RUN_DIR:LABEL [RUN_DIR:LABEL ...]
e.g.   tools/torque_plot.py docs/results/coarse-check-fine/torque.png \\
           "Blade torque at l = 1, 2, 3" out/coarse-check-fine/cgf_l1:"l = 1" ...
"""
import csv
import os
import subprocess
import sys
import tempfile

WINDOW = 0.1  # s


def windows(path):
    sums = {}
    with open(os.path.join(path, "series.csv")) as f:
        for row in csv.DictReader(f):
            k = int(float(row["time_s"]) / WINDOW)
            s = sums.setdefault(k, [0.0, 0])
            s[0] += float(row["blade_torque_Nm"])
            s[1] += 1
    return [((k + 0.5) * WINDOW, s[0] / s[1]) for k, s in sorted(sums.items())]


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    out, title, runs = sys.argv[1], sys.argv[2], sys.argv[3:]
    tmp = tempfile.mkdtemp()
    plots = []
    for n, spec in enumerate(runs):
        path, _, label = spec.partition(":")
        dat = os.path.join(tmp, f"{n}.dat")
        with open(dat, "w") as f:
            for t, tau in windows(path):
                f.write(f"{t} {tau}\n")
        plots.append(f"'{dat}' using 1:2 with lines lw 2 title '{label or path}'")
    script = (f"set terminal pngcairo size 900,450\nset output '{out}'\nset title '{title}'\n"
              "set xlabel 'time (s)'\nset ylabel 'blade torque, 0.1 s means (N·m)'\nset grid\n"
              "set key top left\nplot " + ", ".join(plots) + "\n")
    subprocess.run(["gnuplot"], input=script, text=True, check=True)


if __name__ == "__main__":
    main()
