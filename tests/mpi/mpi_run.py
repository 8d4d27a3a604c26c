#!/usr/bin/python3
"""`mpirun -np N blendem run CASE` (a build with MPI): the same files as one
process (the paddle box, and the small mixer of cases/default.toml), the series and indices to the bar of ARCHITECTURE.md ("Across MPI
ranks"): every row's kinetic energy within 1e-6 of one process's, the contacts
counted alike, the loads within 1e-4 of their column's largest, the Lacey
indices within 1e-9; stopped at 2 ranks and resumed at 1 and at 3, the same;
for a fixed rank count bitwise the same on 1 and 2 threads; SIGTERM to the
job checkpoints; bench runs across the ranks; study refuses in one line.

usage: mpi_run.py BLENDEM_EXE WORK_DIR
"""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from cli_cases import Checks, tiny_paddle_case  # noqa: E402

exe, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
check = Checks()
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
case = os.path.join(work, "tiny.toml")
with open(case, "w") as f:
    f.write(tiny_paddle_case(0.015, 0.005))  # 1500 beads, 1500 steps: the ranks' runs stay within round-off grown


def blendem(*args, ranks=None, timeout=300):
    argv = ([shutil.which("mpirun") or "mpirun", "-np", str(ranks)] if ranks else []) + [exe, *args]
    return subprocess.run(argv, env=env, capture_output=True, text=True, timeout=timeout)


def table(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def same_run(ref, got, what):
    """got's series, indices and surface against ref's, to the bar."""
    h, a = table(os.path.join(ref, "series.csv"))
    h2, b = table(os.path.join(got, "series.csv"))
    check(h == h2 and len(a) == len(b), f"{what}: series.csv has {len(b)} rows of {h2[:3]}…, one process {len(a)}")
    if h != h2 or len(a) != len(b):
        return
    for k, name in enumerate(h):
        x = [float(r[k]) for r in a]
        y = [float(r[k]) for r in b]
        scale = max(abs(v) for v in x) or 1.0
        if name in ("contacts", "wall_contacts", "leaks"):
            check(x == y, f"{what}: {name} {y} against {x}")
        elif name == "kinetic_energy_J":
            worst = max(abs(p - q) / max(abs(p), 1e-300) for p, q in zip(x, y))
            check(worst < 1e-6, f"{what}: kinetic energy off by {worst:.3g} of one process's")
        elif name != "time_s":
            worst = max(abs(p - q) for p, q in zip(x, y)) / scale
            check(worst < 1e-4, f"{what}: {name} off by {worst:.3g} of its largest")
        else:
            check(x == y, f"{what}: the rows' times differ")
    h, a = table(os.path.join(ref, "mixing.csv"))
    _, b = table(os.path.join(got, "mixing.csv"))
    lacey = h.index("lacey")
    check(len(a) == len(b) and all(abs(float(p[lacey]) - float(q[lacey])) < 1e-9 for p, q in zip(a, b)),
          f"{what}: mixing.csv's Lacey indices differ from one process's")
    check(sorted(os.listdir(os.path.join(ref, "snapshots"))) == sorted(os.listdir(os.path.join(got, "snapshots"))),
          f"{what}: other snapshots")


one = os.path.join(work, "one")
r = blendem("run", case, "--out", one, "--threads", "1", "--quiet")
check(r.returncode == 0, f"one process: exit {r.returncode}: {r.stderr[-400:]}")
for ranks in (1, 2, 3, 4):
    out = os.path.join(work, f"ranks{ranks}")
    r = blendem("run", case, "--out", out, "--threads", "1", "--quiet", ranks=ranks)
    check(r.returncode == 0, f"{ranks} ranks: exit {r.returncode}: {r.stderr[-600:]}")
    if r.returncode != 0:
        continue
    check(sorted(os.listdir(out)) == sorted(os.listdir(one)), f"{ranks} ranks: files {sorted(os.listdir(out))}")
    summary = json.load(open(os.path.join(out, "summary.json")))
    check(summary["status"] == "finished" and summary["ranks"] == ranks and summary["particles"] == 1500,
          f"{ranks} ranks: summary {summary['status']}, {summary.get('ranks')} ranks")
    # One progress line, one report: rank 0 alone writes.
    check(r.stdout.count("outputs in") == 1, f"{ranks} ranks: the closing lines {r.stdout.count('outputs in')} times")
    same_run(one, out, f"{ranks} ranks")
    # The summary's records of the steps come from the ranks' own: the deepest
    # overlap (one rank's run is one process's, bit for bit), the phases' times.
    ref = json.load(open(os.path.join(one, "summary.json")))
    deep, ref_deep = summary.get("deepest_overlap", {}), ref.get("deepest_overlap", {})
    check("fraction" in ref_deep and "fraction" in deep and deep["fraction"] > 0,
          f"{ranks} ranks: the summary's deepest overlap {deep}")
    if ranks == 1:
        check(deep == ref_deep, f"1 rank: the deepest overlap {deep} against one process's {ref_deep}")
    check(summary["phase_seconds"]["particle-particle forces"] > 0.1 * ref["phase_seconds"]["particle-particle forces"],
          f"{ranks} ranks: the summary's phase times {summary['phase_seconds']} against {ref['phase_seconds']}")

# The small mixer (cases/default.toml: 10 000 beads in the reference ribbon
# mixer, its blade an SDF grid), 200 steps: 1 process against 2 and 3 ranks.
source = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "cases", "default.toml")
mixer_case = os.path.join(work, "mixer.toml")
with open(source) as f:
    text = f.read()
check('duration = "2 s"' in text, "cases/default.toml still runs 2 s (this test shortens it)")
with open(mixer_case, "w") as f:
    f.write(text.replace('duration = "2 s"', 'duration = "0.02 s"'))
mixer_one = os.path.join(work, "mixer_one")
r = blendem("run", mixer_case, "--out", mixer_one, "--threads", "1", "--quiet")
check(r.returncode == 0, f"the small mixer in one process: exit {r.returncode}: {r.stderr[-400:]}")
for ranks in (2, 3):
    out = os.path.join(work, f"mixer_ranks{ranks}")
    r = blendem("run", mixer_case, "--out", out, "--threads", "1", "--quiet", ranks=ranks)
    check(r.returncode == 0, f"the small mixer on {ranks} ranks: exit {r.returncode}: {r.stderr[-400:]}")
    if r.returncode == 0:
        same_run(mixer_one, out, f"the small mixer on {ranks} ranks")

# For a fixed rank count, bitwise the same on any thread count.
threads2 = os.path.join(work, "ranks2_threads2")
r = blendem("run", case, "--out", threads2, "--threads", "2", "--quiet", ranks=2)
check(r.returncode == 0, f"2 ranks × 2 threads: exit {r.returncode}: {r.stderr[-300:]}")
for name in ("series.csv", "mixing.csv", "surface.csv"):
    same = r.returncode == 0 and open(os.path.join(threads2, name)).read() == open(os.path.join(work, "ranks2", name)).read()
    check(same, f"2 ranks: {name} differs between 1 and 2 threads a rank")

# Stopped at 2 ranks, resumed at 1 and at 3: each the same run.
stopped = os.path.join(work, "stopped")
r = blendem("run", case, "--out", stopped, "--threads", "1", "--quiet", "--stop-at-step", "700", ranks=2)
check(os.path.exists(os.path.join(stopped, "checkpoint.bin")) and
      json.load(open(os.path.join(stopped, "summary.json")))["status"] == "interrupted",
      f"stopped at 2 ranks: no checkpoint ({r.stderr[-300:]})")
for ranks in (None, 3):
    again = os.path.join(work, f"resumed{ranks or 1}")
    shutil.copytree(stopped, again)
    r = blendem("run", "--resume", again, "--threads", "1", "--quiet", ranks=ranks)
    check(r.returncode == 0, f"resumed at {ranks or 1} rank(s): exit {r.returncode}: {r.stderr[-400:]}")
    if r.returncode == 0:
        same_run(one, again, f"stopped at 2 ranks, resumed at {ranks or 1}")

# SIGTERM to the job (as Slurm sends it): rank 0 checkpoints, and the run resumes.
long_case = os.path.join(work, "long.toml")
with open(long_case, "w") as f:
    f.write(tiny_paddle_case(5.0, 0.5))
term = os.path.join(work, "term")
job = subprocess.Popen(["mpirun", "-np", "2", exe, "run", long_case, "--out", term, "--threads", "1", "--quiet"],
                       env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
deadline = time.time() + 60
while time.time() < deadline and not os.path.exists(os.path.join(term, "snapshots", "snapshot_000000000.bin")):
    time.sleep(0.2)
time.sleep(1)
job.send_signal(signal.SIGTERM)
_, err = job.communicate(timeout=120)
summary = json.load(open(os.path.join(term, "summary.json"))) if os.path.exists(os.path.join(term, "summary.json")) else {}
check(summary.get("status") == "interrupted" and os.path.exists(os.path.join(term, "checkpoint.bin")),
      f"SIGTERM to the job: summary {summary.get('status')}, {err[-300:]}")
check("stopped by signal 15" in err and "checkpoint written" in err, f"SIGTERM: the log says {err[-300:]}")

# A rank killed mid-run: mpirun ends the job, naming the rank and its signal;
# the last checkpoint resumes.
killed_case = os.path.join(work, "killed.toml")
with open(killed_case, "w") as f:
    f.write(tiny_paddle_case(0.4, 0.1).replace("[output]", '[output]\ncheckpoint_interval = "0.5 s"'))
killed = os.path.join(work, "killed")
job = subprocess.Popen(["mpirun", "-np", "2", exe, "run", killed_case, "--out", killed, "--threads", "1", "--quiet"],
                       env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
deadline = time.time() + 60
while time.time() < deadline and not os.path.exists(os.path.join(killed, "checkpoint.bin")):
    time.sleep(0.1)
time.sleep(0.3)
workers = subprocess.run(["pgrep", "-f", f"{exe} run {killed_case}"], capture_output=True, text=True).stdout.split()
if len(workers) >= 2:
    os.kill(int(sorted(workers, key=int)[-1]), signal.SIGKILL)  # the later-started one: rank 1
_, err = job.communicate(timeout=120)
check(job.returncode != 0 and "exited on signal 9" in err,
      f"a killed rank ends the job: exit {job.returncode}, {err[-400:]}")
# Rank 0 watches the ranks of its node: one line of its own naming the rank and the command that resumes.
said = [l for l in err.splitlines() if l.startswith("blendem: error")]
check(len(said) == 1 and said[0].startswith("blendem: error: rank 1 ") and f"blendem run --resume {killed}" in said[0],
      f"a killed rank: blendem's own line {said}")
check(os.path.exists(os.path.join(killed, "checkpoint.bin")), "a killed rank: the last checkpoint is kept")
r = blendem("run", "--resume", killed, "--threads", "1", "--quiet", ranks=2)
summary = json.load(open(os.path.join(killed, "summary.json"))) if os.path.exists(os.path.join(killed, "summary.json")) else {}
check(r.returncode == 0 and summary.get("status") == "finished",
      f"the killed run resumes from its checkpoint: exit {r.returncode}, {summary.get('status')}, {r.stderr[-400:]}")

# bench across ranks: each rank's beads, ghosts, bytes and MPI time; study refuses.
bench_json = os.path.join(work, "bench.json")
r = blendem("bench", "-n", "2000", "-s", "30", "-t", "1", "--cache", os.path.join(work, "cache"), "--json", bench_json,
            ranks=2)
check(r.returncode == 0 and "2 ranks × 1 threads" in r.stdout and r.stdout.count("    rank ") == 4,  # two tables
      f"bench under mpirun: exit {r.returncode}, {r.stdout[-400:]} {r.stderr[-300:]}")
if r.returncode == 0:
    b = json.load(open(bench_json))
    ranks_seen = b["per_rank"]
    check(b["ranks"] == 2 and len(ranks_seen) == 2 and sum(x["beads"] for x in ranks_seen) == b["particles"] and
          all(x["ghosts"] > 0 and x["bytes_sent_per_step"] > 0 and x["pairs_listed"] > 0 and
              x["phase_seconds_per_step"]["particle-particle forces"] > 0 for x in ranks_seen),
          f"bench under mpirun: the JSON {b}")
r = blendem("study", case, ranks=2)
lines = [l for l in r.stderr.splitlines() if l.startswith("blendem: error")]
check(r.returncode != 0 and len(lines) == 2 and "runs as one process" in lines[0],
      f"study under mpirun: exit {r.returncode}, {lines}")  # each rank says it, before any MPI
r = blendem("run", os.path.join(work, "missing.toml"), "--out", os.path.join(work, "none"), ranks=2)
lines = [l for l in r.stderr.splitlines() if l.startswith("blendem: error")]
check(r.returncode != 0 and len(lines) == 1 and "missing.toml" in lines[0] and not os.path.exists(os.path.join(work, "none")),
      f"a missing case under mpirun: exit {r.returncode}, {lines}")

# More ranks than beads: one line from rank 0, exit 2, nothing written.
few = os.path.join(work, "few.toml")
with open(few, "w") as f:
    f.write(tiny_paddle_case(0.01, 0.005).replace("count = 1500", "count = 2"))
r = blendem("run", few, "--out", os.path.join(work, "few"), ranks=3)
lines = [l for l in r.stderr.splitlines() if l.startswith("blendem: error")]
check(r.returncode != 0 and len(lines) == 1 and "cannot be split across 3 MPI ranks" in lines[0] and
      not os.path.exists(os.path.join(work, "few")), f"3 ranks for 2 beads: exit {r.returncode}, {lines}")

check.finish("mpi run: 1–4 ranks the same files and series as one process; stop at 2, resume at 1 and 3; SIGTERM checkpoints")
