#!/usr/bin/python3
"""`blendem study` end to end on a tiny matrix: every case runs (two at a time),
the summary and the cross-case report are written, a second call skips the
finished cases, a case stopped part-way is resumed, and a bad matrix key is
refused before anything runs.

usage: study_runner.py BLENDEM_EXE WORK_DIR
"""
import csv
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from cli_cases import Checks, tiny_paddle_case  # noqa: E402

exe, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
with open(os.path.join(work, "base.toml"), "w") as f:
    f.write(tiny_paddle_case(0.03, 0.01))
study = os.path.join(work, "study.toml")
with open(study, "w") as f:
    f.write("""name = "tiny_study"
parallel = 2
threads = 1
base = "base.toml"
[matrix]
"body.rotation.speed" = ["100 rpm"]
""")
check = Checks()


# A key inside an array of tables cannot be set by the matrix: refused at once.
bad = subprocess.run([exe, "study", study, "--out", os.path.join(work, "bad")], capture_output=True, text=True)
check(bad.returncode == 2, f"a matrix key through [[body]] is refused with exit 2, got {bad.returncode}")
check("matrix.body.rotation.speed" in bad.stderr, f"the error names the key: {bad.stderr.strip()}")

with open(study, "w") as f:
    f.write("""name = "tiny_study"
parallel = 2
threads = 1
base = "base.toml"
[matrix]
"particles.count" = [1000, 1500]
"simulation.duration" = ["0.02 s", "0.03 s"]
""")
out = os.path.join(work, "out")
first = subprocess.run([exe, "study", study, "--out", out], capture_output=True, text=True)
print(first.stdout, first.stderr)
check(first.returncode == 0, f"the study finishes, exit {first.returncode}")
names = [f"tiny_count{n}_duration{d}s" for n in (1000, 1500) for d in ("0.02", "0.03")]
for n in names:
    check(os.path.exists(os.path.join(out, n, "summary.json")), f"{n} ran")
    check(os.path.exists(os.path.join(out, n, "report.html")), f"{n} has its report")
rows = list(csv.DictReader(open(os.path.join(out, "summary.csv"))))
check([r["case"] for r in rows] == names, f"summary.csv lists the four cases in order: {[r['case'] for r in rows]}")
for r in rows:
    check(r["status"] == "finished", f"{r['case']} finished")
    expected = "1000" if "count1000" in r["case"] else "1500"
    check(r["particles"] == expected, f"{r['case']} ran {expected} beads, got {r['particles']}")
    m = float(r["M_mean"]) if r["M_mean"] not in ("", "nan") else float("nan")
    check(0 <= m <= 1.2, f"{r['case']}: a mixing index, got {r['M_mean']}")
for fig in ("study_lacey_time", "study_lacey_rotations", "study_surface_profiles"):
    for ext in ("png", "svg"):
        check(os.path.exists(os.path.join(out, "report", f"{fig}.{ext}")), f"{fig}.{ext} written")
html = open(os.path.join(out, "report.html")).read()
for n in names:
    check(f'href="{n}/report.html"' in html, f"the study page links {n}")

# Again: nothing to do.
stamp = os.path.getmtime(os.path.join(out, names[0], "summary.json"))
second = subprocess.run([exe, "study", study, "--out", out], capture_output=True, text=True)
check(second.returncode == 0, "the second call succeeds")
check(second.stdout.count("finished (skipped)") == 4, f"the second call skips all four: {second.stdout}")
check(os.path.getmtime(os.path.join(out, names[0], "summary.json")) == stamp, "a finished case is not run again")

# A case stopped part-way (as by a signal) is resumed, not restarted.
stopped = os.path.join(out, names[3])
shutil.rmtree(stopped)
subprocess.run([exe, "run", os.path.join(out, "cases", names[3] + ".toml"), "--out", stopped, "--quiet",
                "--threads", "1", "--stop-at-step", "1000"], capture_output=True)
third = subprocess.run([exe, "study", study, "--out", out], capture_output=True, text=True)
check(third.returncode == 0, f"the third call succeeds: {third.stderr}")
check(f"{names[3]:<40} resume" in third.stdout, f"the stopped case is resumed: {third.stdout}")
check("resuming" in open(os.path.join(stopped, "run.log")).read(), "its run.log shows the resume")

# Ctrl-C (SIGINT to the study alone: the cases run in their own process
# group) stops every running case with a checkpoint; the same command resumes.
long_study = os.path.join(work, "long.toml")
with open(long_study, "w") as f:
    f.write("""name = "long_study"
parallel = 2
threads = 1
base = "base.toml"
[matrix]
"particles.count" = [1000, 1200]
"simulation.duration" = ["0.6 s"]
""")
long_out = os.path.join(work, "long_out")
proc = subprocess.Popen([exe, "study", long_study, "--out", long_out], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                        text=True)
# Stopped once both cases are stepping (each has written series rows past
# its first), not after a time: on a busy machine they start later.
def stepping(folder):
    try:
        with open(os.path.join(folder, "series.csv")) as f:
            return sum(1 for _ in f) >= 4
    except OSError:
        return False


waited = 0.0
while proc.poll() is None and waited < 1200:
    folders = [os.path.join(long_out, d) for d in os.listdir(long_out)] if os.path.isdir(long_out) else []
    if sum(stepping(d) for d in folders) >= 2:
        break
    time.sleep(0.05)
    waited += 0.05
check(proc.poll() is None, "the long study is still running when both cases step")
proc.send_signal(signal.SIGINT)
stdout, stderr = proc.communicate(timeout=1200)
check(proc.returncode == 3, f"an interrupted study exits with 3, got {proc.returncode}: {stdout} {stderr}")
check(stdout.count("interrupted after") == 2, f"both running cases stop with a checkpoint: {stdout}")
resumed = subprocess.run([exe, "study", long_study, "--out", long_out], capture_output=True, text=True, timeout=1200)
check(resumed.returncode == 0, f"the same command finishes the study: {resumed.stdout} {resumed.stderr}")
check(resumed.stdout.count(" resume\n") == 2, f"both cases resume: {resumed.stdout}")

check.finish("study runner: all checks passed")
