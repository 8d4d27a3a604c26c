#!/usr/bin/python3
"""`blendem bench` on a small bed: the figures it prints and writes as JSON,
and the memory split by part, whose parts must add up to the total.

usage: bench_output.py BLENDEM_EXE WORK_DIR
"""
import json
import math
import os
import shutil
import subprocess
import sys

exe, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
out_json = os.path.join(work, "bench.json")
run = subprocess.run([exe, "bench", "-n", "2000", "-s", "3", "-t", "1", "--cache", os.path.join(work, "cache"),
                      "--json", out_json], capture_output=True, text=True, check=True)
failures = []
for needle in ("particle-steps/s", "core share", "bytes per particle", "of which particles",
               "phases (s per step, share)"):
    if needle not in run.stdout:
        failures.append(f"stdout lacks '{needle}'")
figures = json.load(open(out_json))
for key in ("particle_steps_per_s", "core_share", "bytes_per_particle", "bytes_per_particle_by_part",
            "phase_seconds_per_step", "analysis_seconds", "vtk_snapshot_seconds"):
    if key not in figures:
        failures.append(f"JSON lacks '{key}'")
if not failures and not 0 < figures["core_share"] <= 1.5:
    failures.append(f"core share {figures['core_share']}")
if not failures:
    parts = figures["bytes_per_particle_by_part"]
    total = sum(parts.values())
    if not math.isclose(total, figures["bytes_per_particle"], rel_tol=1e-9):
        failures.append(f"parts add up to {total}, total {figures['bytes_per_particle']}")
    for name in ("particles", "neighbor_list", "spring_carry"):
        if not parts.get(name, 0) > 0:
            failures.append(f"part '{name}' is {parts.get(name)}")
    # The planned decomposition (RCB on counts): balanced, and the ghosts a
    # rank sees grow as its share shrinks.
    ranks = figures.get("planned_ranks", {})
    if set(ranks) != {"2", "8", "64", "512"}:
        failures.append(f"planned ranks {sorted(ranks)}")
    elif not all(ranks[k]["imbalance"] < 1.05 for k in ranks) or \
            not ranks["2"]["ghosts_mean"] / 1000 < ranks["64"]["ghosts_mean"] / (2000 / 64):
        failures.append(f"planned ranks: {ranks}")
    if "planned ranks" not in run.stdout:
        failures.append("stdout lacks 'planned ranks'")
    # Particle arrays alone: id, type, radius, 1/m, 1/I, five Vec3 and the wall-set index.
    if not 4 + 2 + 3 * 8 + 5 * 24 + 4 <= parts["particles"] < 400:
        failures.append(f"particle arrays {parts['particles']} bytes a bead")
# The other laws on the same settled bed: it says which, and runs.
for law, says in (("hertz_mindlin+rolling", "constant rolling torque"), ("hertz_mindlin+epsd", "EPSD")):
    hertz = subprocess.run([exe, "bench", "-n", "2000", "-s", "3", "-t", "1", "--cache", os.path.join(work, "cache"),
                            "--law", law], capture_output=True, text=True)
    if hertz.returncode != 0 or "particle-steps/s" not in hertz.stdout or says not in hertz.stderr:
        failures.append(f"--law {law}: exit {hertz.returncode}, {hertz.stderr.strip()}")
# The bidisperse bed (1.5 and 3 mm, settled once and cached): two sizes in it.
bi = subprocess.run([exe, "bench", "-n", "2000", "-s", "3", "-t", "1", "--cache", os.path.join(work, "cache"),
                     "--bidisperse", "--json", os.path.join(work, "bi.json")], capture_output=True, text=True)
if bi.returncode != 0 or "particle-steps/s" not in bi.stdout:
    failures.append(f"--bidisperse: exit {bi.returncode}, {bi.stderr.strip()}")
if not any(n.startswith("bed_1to2_2000") for n in os.listdir(os.path.join(work, "cache"))):
    failures.append("--bidisperse: no settled bed cached")
# Refused at once, before the mixer is built (a fresh cache would fill it for minutes).
mixer_bi = subprocess.run([exe, "bench", "--case", "mixer", "--bidisperse", "--cache", os.path.join(work, "no-mixer")],
                          capture_output=True, text=True, timeout=60)
if mixer_bi.returncode != 2 or "bidisperse" not in mixer_bi.stderr:
    failures.append(f"--case mixer --bidisperse: exit {mixer_bi.returncode}, {mixer_bi.stderr.strip()}")
wrong = subprocess.run([exe, "bench", "--law", "jkr"], capture_output=True, text=True)
if wrong.returncode == 0:
    failures.append("--law jkr accepted")
for f in failures:
    print(f)
sys.exit(1 if failures else 0)
