#!/usr/bin/python3
"""Runs the fixed regression case and compares its series.csv and mixing.csv
with the golden files, number by number: each value may differ from the
golden one by at most 1e-7 of the largest magnitude in its column. The case
(fixed_case.toml) is short enough that round-off stays round-off: a change in
the last bit of the stiffness moves no column by more than 3e-10 of its scale,
so an optimisation that reorders sums passes with a wide margin; a change of
physics moves them far more: 1e-9 of the stiffness moves a torque by 9e-7,
1e-6 of the friction or the restitution moves a contact count (counts
therefore have to match exactly).

usage: compare.py BLENDEM_EXE WORK_DIR [--update]
"""
import math
import os
import shutil
import subprocess
import sys

exe, work = sys.argv[1], sys.argv[2]
here = os.path.dirname(os.path.abspath(__file__))
golden = os.path.join(here, "golden")
out = os.path.join(work, "regression_run")
shutil.rmtree(out, ignore_errors=True)
subprocess.run([exe, "run", os.path.join(here, "fixed_case.toml"), "--out", out, "--quiet", "--threads", "2"],
               check=True)
if "--update" in sys.argv:
    os.makedirs(golden, exist_ok=True)
    for f in ("series.csv", "mixing.csv"):
        shutil.copy(os.path.join(out, f), os.path.join(golden, f))
    print("golden files updated")
    sys.exit(0)

failures = 0
for name in ("series.csv", "mixing.csv"):
    got = [l.split(",") for l in open(os.path.join(out, name)).read().splitlines()]
    want = [l.split(",") for l in open(os.path.join(golden, name)).read().splitlines()]
    if len(got) != len(want) or got[0] != want[0]:
        print(f"{name}: {len(got)} lines against {len(want)} golden, or another header")
        failures += 1
        continue
    header = want[0]
    scale = [0.0] * len(header)
    for row in want[1:]:
        for col, b in enumerate(row):
            try:
                y = float(b)
            except ValueError:
                continue
            if math.isfinite(y):
                scale[col] = max(scale[col], abs(y))
    worst = (0.0, "")
    for line, (g, w) in enumerate(zip(got[1:], want[1:]), start=2):
        for col, (a, b) in enumerate(zip(g, w)):
            if a == b:
                continue
            try:
                x, y = float(a), float(b)
            except ValueError:
                print(f"{name}:{line}: {header[col]}: '{a}' against golden '{b}'")
                failures += 1
                continue
            if math.isnan(x) and math.isnan(y):
                continue
            rel = abs(x - y) / scale[col] if scale[col] > 0 else math.inf
            if not rel <= worst[0]:
                worst = (rel, f"{name}:{line}: {header[col]} = {a}, golden {b}")
            if not rel <= 1e-7:
                print(f"{name}:{line}: {header[col]} = {a}, golden {b} ({rel:.2e} of the column's scale)")
                failures += 1
    print(f"{name}: largest difference {worst[0]:.2e} of its column's scale {worst[1]}")
if failures:
    print(f"{failures} values moved beyond round-off")
    sys.exit(1)
print("regression: results unchanged")
