#!/usr/bin/python3
"""A coarse-grained case is exactly the plain case of its coarse beads: runs
coarse.toml (8000 Table 1 beads at l = 2) and plain.toml (the 1000 beads of
3 mm and 8000 N/m they become, stated directly) and requires series.csv to be
the same byte for byte, and mixing.csv too but for its ratio column (247-style
ratios are given in original beads: 216 there, 27 here, the same 9 mm cells).
This covers what the case loader derives at l > 1: count, lattice and jitter,
mass, stiffness, damping, skin, cells and the discard rule.

usage: equivalence.py BLENDEM_EXE WORK_DIR
"""
import csv
import os
import shutil
import subprocess
import sys

exe, work = sys.argv[1], sys.argv[2]
here = os.path.dirname(os.path.abspath(__file__))
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
runs = {}
for name in ("coarse", "plain"):
    out = os.path.join(work, name)
    subprocess.run([exe, "run", os.path.join(here, name + ".toml"), "--out", out, "--quiet", "--threads", "2"],
                   check=True, stdout=subprocess.DEVNULL)
    runs[name] = out

failures = []
series = [open(os.path.join(runs[n], "series.csv")).read() for n in ("coarse", "plain")]
if series[0] != series[1]:
    failures.append("series.csv differs")


def without_ratio(run):
    rows = list(csv.reader(open(os.path.join(run, "mixing.csv"))))
    col = rows[0].index("ratio")
    return [r[:col] + r[col + 1:] for r in rows]


mixing = [without_ratio(runs[n]) for n in ("coarse", "plain")]
if mixing[0] != mixing[1]:
    failures.append("mixing.csv differs beyond its ratio column")
# The comparison means something: contacts formed and cells were measured.
last = list(csv.DictReader(open(os.path.join(runs["coarse"], "series.csv"))))[-1]
if int(last["contacts"]) < 50 or int(last["wall_contacts"]) < 10:
    failures.append(f"too few contacts to compare: {last['contacts']} between beads, {last['wall_contacts']} with walls")
col = mixing[0][0].index("cells_kept")
kept = [int(r[col]) for r in mixing[0][1:] if r[col]]
if not kept or max(kept) == 0:
    failures.append("no cell was measured")
for f in failures:
    print(f)
print("coarse and plain runs " + ("differ" if failures else "are the same"))
sys.exit(1 if failures else 0)
