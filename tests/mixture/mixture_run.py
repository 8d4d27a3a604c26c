#!/usr/bin/python3
"""A mixture run end to end: two groups of two materials ([[material]],
[[interaction]], [[particles]] placed bottom and top) through `blendem run`
and `blendem report`. mixing.csv has a row per component with its volume
share p and segregation index (−1 for the bottom group at t = 0, exactly:
the groups are placed in layers); the snapshots carry each bead's type
(format version 2); the report draws the components and colours the beads
by group.

usage: mixture_run.py BLENDEM_EXE WORK_DIR
"""
import csv
import json
import os
import struct
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from cli_cases import Checks, paddle_box_walls  # noqa: E402

exe, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
case = os.path.join(work, "mixture.toml")
with open(case, "w") as f:
    f.write("""name = "mixture"
[simulation]
duration = "0.04 s"
[[material]]
name = "glass"
[[material]]
name = "steel"
density = "7800 kg/m3"
restitution = 0.6
[[interaction]]
materials = ["glass", "steel"]
friction = 0.5
[placement]
region_min = ["1 mm", "1 mm", "1 mm"]
region_max = ["29 mm", "45 mm", "29 mm"]
spacing = "2.1 mm"
[[particles]]
name = "fine glass"
material = "glass"
count = 1200
diameter = "1.5 mm"
start = "bottom"
[[particles]]
name = "coarse steel"
material = "steel"
count = 600
diameter = "1.9 mm"
start = "top"
[analysis]
interval = "0.02 s"
ratios = [27]
[output]
snapshot_interval = "0.02 s"
""" + paddle_box_walls(30, 50, 4, 5, 1.5, 300))
out = os.path.join(work, "mixture_run")
subprocess.run([exe, "run", case, "--out", out, "--force", "--quiet", "--threads", "2"], check=True)
check = Checks()

rows = list(csv.DictReader(open(os.path.join(out, "mixing.csv"))))
header = open(os.path.join(out, "mixing.csv")).readline().strip().split(",")
check(header[-2:] == ["fraction", "segregation"], f"mixing.csv ends with fraction, segregation: {header}")
fine = [r for r in rows if r["axis"] == "fine glass"]
coarse = [r for r in rows if r["axis"] == "coarse steel"]
check(len(fine) == 3 and len(coarse) == 3, f"a row per component at t = 0, 0.02, 0.04: {len(fine)}, {len(coarse)}")
p = 1200 * 1.5**3 / (1200 * 1.5**3 + 600 * 1.9**3)
for r in fine:
    check(abs(float(r["fraction"]) - p) < 1e-7, f"the fine glass's volume share {r['fraction']} is {p:.8f}")
for a, b in zip(fine, coarse):
    check(abs(float(a["fraction"]) + float(b["fraction"]) - 1) < 1e-12, "the two shares sum to 1")
    # With two components, one's cells are the other's complement: the same σ², the same M.
    check(abs(float(a["lacey"]) - float(b["lacey"])) < 1e-9 or a["lacey"] == b["lacey"] == "nan",
          f"M of a binary mixture's two components agree: {a['lacey']} {b['lacey']}")
check(float(fine[0]["segregation"]) == -1.0, f"the bottom group starts at S = −1: {fine[0]['segregation']}")
check(float(coarse[0]["segregation"]) == 1.0, f"the top group starts at S = +1: {coarse[0]['segregation']}")
check(all(r["fraction"] == "" for r in rows if r["axis"] in ("x", "y", "z", "mean")), "median rows leave p empty")

# summary.json repeats mixing.csv's last rows, the components' among them.
summary = json.load(open(os.path.join(out, "summary.json")))
last = summary.get("mixing", {})
named = {r["axis"]: r for r in last.get("rows", [])}
check(last.get("time_s") == 0.04 and set(named) >= {"x", "y", "z", "mean", "fine glass", "coarse steel"},
      f"summary.json's mixing holds the last rows: {sorted(named)}")
check(abs(named.get("fine glass", {}).get("fraction", 0) - p) < 1e-7 and "segregation" in named.get("fine glass", {}),
      "with each component's share and segregation index")

# The last snapshot: version 2, a type per bead, 1200 of type 0 and 600 of type 1.
snaps = sorted(os.listdir(os.path.join(out, "snapshots")))
data = open(os.path.join(out, "snapshots", snaps[-1]), "rb").read()
version, n = struct.unpack_from("<I", data, 8)[0], struct.unpack_from("<Q", data, 16)[0]
check(version == 2 and len(data) == 40 + 86 * n, f"snapshot version {version}, {len(data)} bytes for {n} beads")
types = struct.unpack_from(f"<{n}H", data, 40 + 84 * n)
check(types.count(0) == 1200 and types.count(1) == 600, "the snapshot's types are the groups'")
radius = struct.unpack_from(f"<{n}d", data, 40 + 76 * n)
check(all(abs(radius[i] - (0.75e-3 if types[i] == 0 else 0.95e-3)) < 1e-15 for i in range(n)),
      "each bead has its group's radius")

subprocess.run([exe, "report", out], check=True, stdout=subprocess.DEVNULL)
page = open(os.path.join(out, "report.html")).read()
check("The mixture&#39;s components" in page or "The mixture's components" in page, "the report has the section")
check(os.path.exists(os.path.join(out, "report", "components.png")), "the components' figure is drawn")
check("black: fine glass, white: coarse steel" in page, "the pictures colour beads by group")
# The first snapshot (t = 0, the paddle where a new run starts it) as
# fill.bed of the same case: each bead keeps its radius and type; a bed of
# other counts per group is refused in one line.
data = open(os.path.join(out, "snapshots", snaps[0]), "rb").read()
text = open(case).read().replace('name = "mixture"', 'name = "mixture_from_bed"')
text += f'[fill]\nsettle = false\nbed = "{os.path.join(out, "snapshots", snaps[0])}"\n'
text = text.replace('duration = "0.04 s"', 'duration = "1e-5 s"')
with open(os.path.join(work, "from_bed.toml"), "w") as f:
    f.write(text)
again = os.path.join(work, "from_bed_run")
subprocess.run([exe, "run", os.path.join(work, "from_bed.toml"), "--out", again, "--force", "--quiet"], check=True,
               stdout=subprocess.DEVNULL)
first = open(os.path.join(again, "snapshots", sorted(os.listdir(os.path.join(again, "snapshots")))[0]), "rb").read()
check(struct.unpack_from(f"<{n}d", first, 40 + 76 * n) == radius, "the bed's radii are kept")
check(struct.unpack_from(f"<{n}H", first, 40 + 84 * n) == types, "the bed's types are kept")
check(struct.unpack_from(f"<{3 * n}d", first, 40 + 4 * n) == struct.unpack_from(f"<{3 * n}d", data, 40 + 4 * n),
      "the bed's positions are kept")
with open(os.path.join(work, "bad_bed.toml"), "w") as f:
    f.write(text.replace("count = 600", "count = 500").replace("count = 1200", "count = 1300"))
bad = subprocess.run([exe, "run", os.path.join(work, "bad_bed.toml"), "--out", os.path.join(work, "bad_bed_run"),
                      "--force", "--quiet"], capture_output=True, text=True)
check(bad.returncode == 2 and "beads of group 'fine glass'; the case has 1300" in bad.stderr and
      bad.stderr.count("\n") == 1, f"a bed of other group counts is refused: {bad.stderr.strip()}")

# The README's two-material example is a valid case.
readme = open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "README.md")).read()
section = readme[readme.index("## A mixture: two materials"):]
example = section[section.index("```toml\n") + 8:section.index("```\n\n")]
with open(os.path.join(work, "readme_mixture.toml"), "w") as f:
    f.write(example + '[simulation]\nduration = "1 ms"\n')
checked = subprocess.run([exe, "check", os.path.join(work, "readme_mixture.toml")], capture_output=True, text=True)
check(checked.returncode == 0 and "bead groups        2" in checked.stdout,
      f"the README's mixture example checks: {checked.stderr.strip()}")
# The shipped mixture cases are valid.
cases = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "cases")
for name in ("segregation/size.toml", "segregation/density.toml", "drum/drum.toml", "drum/drum_epsd.toml"):
    checked = subprocess.run([exe, "check", os.path.join(cases, name)], capture_output=True, text=True)
    check(checked.returncode == 0 and "bead groups        2" in checked.stdout,
          f"cases/{name} checks: {checked.stderr.strip()[-300:]}")

# A study of the mixture at two speeds: its page sets the components side by side.
with open(os.path.join(work, "mixture_study.toml"), "w") as f:
    f.write('name = "mixture_study"\nbase = "mixture.toml"\nthreads = 2\n[matrix]\n'
            '"simulation.duration" = ["0.02 s", "0.04 s"]\n')
study = subprocess.run([exe, "study", os.path.join(work, "mixture_study.toml"), "--out", os.path.join(work, "study")],
                       capture_output=True, text=True)
check(study.returncode == 0, f"the mixture study runs: {study.stderr[-500:]}")
check(os.path.exists(os.path.join(work, "study", "report", "study_components.png")),
      "the study's page draws every case's components")
# The mixture with Hertz–Mindlin and the EPSD rolling spring–dashpot: `check`
# names the law, the run ends, and its checkpoint (format 4) holds the
# rolling springs (history width 6).
text = open(case).read().replace('name = "mixture"', 'name = "mixture_epsd"')
text = text.replace('duration = "0.04 s"', 'duration = "0.01 s"')
text = text.replace('[[material]]\nname = "glass"\n',
                    '[contact]\ncontact_law = "hertz_mindlin"\nrolling_resistance = "epsd"\nrolling_damping = 0.2\n'
                    '[[material]]\nname = "glass"\nyoungs_modulus = "5 MPa"\nrolling_friction = 0.1\n')
text = text.replace('density = "7800 kg/m3"\n', 'density = "7800 kg/m3"\nyoungs_modulus = "5 MPa"\nrolling_friction = 0.2\n')
with open(os.path.join(work, "epsd.toml"), "w") as f:
    f.write(text)
checked = subprocess.run([exe, "check", os.path.join(work, "epsd.toml")], capture_output=True, text=True)
check(checked.returncode == 0 and "EPSD spring–dashpot" in checked.stdout and "η_r = 0.2" in checked.stdout
      and "μ_r = 0.15" in checked.stdout, f"check names EPSD and the pair's mean μ_r: {checked.stderr.strip()}")
with open(os.path.join(work, "epsd_liggghts.toml"), "w") as f:
    f.write(text.replace('rolling_damping = 0.2\n', 'rolling_damping = 0.2\ntangential = "liggghts"\n'))
checked = subprocess.run([exe, "check", os.path.join(work, "epsd_liggghts.toml")], capture_output=True, text=True)
check(checked.returncode == 0 and "tangential         LIGGGHTS 3.x's: lever R − δ/2" in checked.stdout,
      f"check names LIGGGHTS's tangential choices: {checked.stderr.strip()}")
epsd_out = os.path.join(work, "epsd_run")
ran = subprocess.run([exe, "run", os.path.join(work, "epsd.toml"), "--out", epsd_out, "--force", "--quiet"],
                     capture_output=True, text=True)
check(ran.returncode == 0, f"the EPSD mixture runs: {ran.stderr.strip()[-300:]}")
if ran.returncode == 0:
    data = open(os.path.join(epsd_out, "checkpoint.bin"), "rb").read()
    check(struct.unpack_from("<I", data, 8)[0] == 4, "its checkpoint is of format 4")
check.finish("mixture run: components in mixing.csv, typed snapshots, the report's section, EPSD")
