#!/usr/bin/python3
"""`blendem report` end to end: a short run, its report, and the page opened in
headless Chromium (Debian's chromium), which must render every figure without
a console message. Also checks the figure files (PNG and SVG) and the tables.

usage: report_page.py BLENDEM_EXE WORK_DIR
"""
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from cli_cases import Checks, paddle_box_walls  # noqa: E402

exe, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
case = os.path.join(work, "report_case.toml")
with open(case, "w") as f:
    f.write("""name = "report_page"
[simulation]
duration = "0.06 s"
[particles]
count = 3000
region_min = ["1 mm", "1 mm", "1 mm"]
region_max = ["29 mm", "39 mm", "29 mm"]
spacing = "1.7 mm"
[fill]
max_time = "1 s"
rest_speed = "20 mm/s"
[analysis]
interval = "0.02 s"
ratios = [27, 247]
[output]
snapshot_interval = "0.03 s"
vtk = false
""" + paddle_box_walls(30, 50, 4, 5, 1.5, 300))
out = os.path.join(work, "report_run")
subprocess.run([exe, "run", case, "--out", out, "--force", "--quiet", "--threads", "1"], check=True)
subprocess.run([exe, "report", out], check=True)

check = Checks()


html_path = os.path.join(out, "report.html")
html = open(html_path, encoding="utf-8").read()
check("src=\"http" not in html and "href=\"http" not in html, "no external references")
for heading in ("Mixing", "Surface velocity", "Torque and power", "Mixing states", "Performance", "The case file"):
    check(f">{heading}" in html, f"section '{heading}' present")
figures = ["lacey_time", "lacey_rotations", "lacey_ratios", "indices", "surface_profiles", "surface_field",
           "torque_power"]
for name in figures:
    for ext in ("png", "svg"):
        p = os.path.join(out, "report", f"{name}.{ext}")
        check(os.path.exists(p) and os.path.getsize(p) > 1000, f"{p} written")
states = [f for f in os.listdir(os.path.join(out, "report")) if f.startswith("state_")]
check(len(states) == 3, f"three mixing-state pictures (snapshots at 0, 0.03, 0.06 s), got {states}")
embedded = len(re.findall(r'<img [^>]*src="data:image/png;base64,', html))
check(embedded == len(figures) + 3, f"{len(figures) + 3} embedded pictures, got {embedded}")

# Pictures at chosen times: the snapshot nearest each.
chosen = os.path.join(out, "chosen.html")
subprocess.run([exe, "report", out, "--html", chosen, "--picture-times", "0.029"], check=True)
chosen_html = open(chosen, encoding="utf-8").read()
count = len(re.findall(r'<img [^>]*src="data:image/png;base64,', chosen_html))
check(count == len(figures) + 1, f"--picture-times 0.029 draws one picture, got {count - len(figures)}")
check("t = 0.030 s" in chosen_html, "the nearest snapshot (0.03 s) is the one drawn")

chromium = shutil.which("chromium") or "/usr/bin/chromium"
profile = os.path.join(work, "chromium-profile")
run = subprocess.run([chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
                      f"--user-data-dir={profile}", "--enable-logging=stderr", "--v=0", "--dump-dom",
                      "file://" + os.path.abspath(html_path)],
                     capture_output=True, text=True, timeout=1200)
check(run.returncode == 0, f"chromium exit code {run.returncode}")
body = re.search(r"<body([^>]*)>", run.stdout)
check(body is not None, "the page rendered a body")
if body:
    attrs = dict(re.findall(r'(data-[\w-]+)="([^"]*)"', body.group(1)))
    check(attrs.get("data-figures") == str(embedded), f"every picture reached the browser: {attrs}")
    check(attrs.get("data-broken-figures") == "0", f"no broken picture: {attrs}")
console = [l for l in run.stderr.splitlines() if ":CONSOLE" in l]
check(not console, f"no console messages: {console}")

# A run shorter than the surface field's averaging window (cases/reference.toml,
# 0.01 s): the report is written and says why the profiles are missing (gnuplot
# once refused the empty plot and the report failed).
short = os.path.join(work, "reference_run")
subprocess.run([exe, "run", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "cases",
                                         "reference.toml"), "--out", short, "--force", "--quiet", "--threads", "1"],
               check=True)
rep = subprocess.run([exe, "report", short], capture_output=True, text=True)
check(rep.returncode == 0, f"the short run's report: exit {rep.returncode}, {rep.stderr.strip()}")
if rep.returncode == 0:
    check("No segment on the two lines" in open(os.path.join(short, "report.html"), encoding="utf-8").read(),
          "the short run's report says why it has no surface profiles")

check.finish("report page: all checks passed")
