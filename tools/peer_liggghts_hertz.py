#!/usr/bin/python3
"""blendem's Hertz–Mindlin against LIGGGHTS's (`model hertz tangential
history`), bead by bead, on a polydisperse bed.

A box of beads of a normal size distribution (2 ± 0.2 mm, cut at 1.6 and
2.4 mm; E = 5 MPa, ν = 0.25, e = 0.5, μ = 0.3, walls of the same material) is
dropped from its lattice and piles up for --pile seconds in blendem. That
bed, its velocities and spins set to zero (so that the first step of either
code starts with no tangential spring to build), is the start of both runs:
blendem from it as fill.bed, LIGGGHTS from a data file of the same beads
(the box as six wall/gran planes), each for --steps steps of 1e-5 s with
gravity. Compared after each of --at steps: every bead's contact force and
torque (blendem's from its checkpoint, float64; LIGGGHTS's dumped at 17
digits, its gravity m·g taken off), as the largest difference over the
largest force, the beads' kinetic energy, and the walls' vertical force on
the beads (the bed's load on the box).

blendem's tangential formulation is by default LAMMPS's, not LIGGGHTS 3.x's;
with --tangential liggghts the blendem runs take the case option
`tangential = "liggghts"` (LIGGGHTS's three choices, docs/CONTACT_LAWS.md),
which agrees to round-off (BENCHMARKS.md).

LIGGGHTS is not one of blendem's dependencies: Debian 12 has it as a package
(`apt-get install liggghts`, 3.8.0), which this tool does not install.

usage: tools/peer_liggghts_hertz.py [--blendem build/blendem] [--beads 2000]
                                    [--pile 0.08] [--at 1,10,100,1000] [--keep DIR]
                                    [--friction MU] [--tangential lammps|liggghts]
"""
import argparse
import math
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile

E, NU, E_REST, MU, RHO = 5e6, 0.25, 0.5, 0.3, 2500.0
BOX = (0.03, 0.06, 0.03)  # m
DT = 1e-5

CASE = """name = "{name}"
[simulation]
time_step = "1e-5 s"
duration = {duration!r}
[material]
density = {rho}
contact_law = "hertz_mindlin"
tangential = "{tangential}"
youngs_modulus = {E}
poisson_ratio = {NU}
restitution = {e}
friction = {mu}
wall_restitution = {e}
wall_friction = {mu}
[particles]
count = {n}
region_min = [0.0013, 0.0013, 0.0013]
region_max = [0.0287, 0.0587, 0.0287]
seed = 7
[particles.size]
distribution = "normal"
mean = "2 mm"
std = "0.2 mm"
min = "1.6 mm"
max = "2.4 mm"
[output]
series_interval = {duration!r}
snapshot_interval = {snapshot!r}
vtk = false
[analysis]
interval = 0
[[body]]
name = "box"
container = true
  [[body.shape]]
  type = "box_interior"
  min = [0, 0, 0]
  max = [{bx}, {by}, {bz}]
"""

DECK = """atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data bed.data
neighbor 0.0002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype {E}
fix m2 all property/global poissonsRatio peratomtype {NU}
fix m3 all property/global coefficientRestitution peratomtypepair 1 {e}
fix m4 all property/global coefficientFriction peratomtypepair 1 {mu}
pair_style gran model hertz tangential history
pair_coeff * *
timestep {dt}
fix grav all gravity 9.81 vector 0 -1 0
fix w1 all wall/gran model hertz tangential history primitive type 1 xplane 0.0 store_force yes
fix w2 all wall/gran model hertz tangential history primitive type 1 xplane {bx} store_force yes
fix w3 all wall/gran model hertz tangential history primitive type 1 yplane 0.0 store_force yes
fix w4 all wall/gran model hertz tangential history primitive type 1 yplane {by} store_force yes
fix w5 all wall/gran model hertz tangential history primitive type 1 zplane 0.0 store_force yes
fix w6 all wall/gran model hertz tangential history primitive type 1 zplane {bz} store_force yes
fix integr all nve/sphere
compute ke all ke
compute rke all erotate/sphere
compute w1 all reduce sum f_force_w1[2]
compute w2 all reduce sum f_force_w2[2]
compute w3 all reduce sum f_force_w3[2]
compute w4 all reduce sum f_force_w4[2]
compute w5 all reduce sum f_force_w5[2]
compute w6 all reduce sum f_force_w6[2]
variable load equal c_w1+c_w2+c_w3+c_w4+c_w5+c_w6
thermo_style custom step c_ke c_rke v_load
thermo_modify format float %.17g
{runs}
"""


def fail(message):
    print("peer_liggghts_hertz: " + message, file=sys.stderr)
    sys.exit(1)


def read_snapshot(path):
    data = open(path, "rb").read()
    n = struct.unpack_from("<Q", data, 16)[0]
    off = 40 + 4 * n
    pos = struct.unpack_from(f"<{3 * n}d", data, off)
    radius = struct.unpack_from(f"<{n}d", data, off + 72 * n)
    return n, pos, radius


def write_snapshot(path, n, pos, radius):
    with open(path, "wb") as f:
        f.write(b"BLNDSNAP" + struct.pack("<IIQdQ", 1, 0, n, 0.0, 0))
        f.write(struct.pack(f"<{n}I", *range(n)))
        f.write(struct.pack(f"<{3 * n}d", *pos))
        f.write(struct.pack(f"<{6 * n}d", *([0.0] * 6 * n)))  # velocities and spins: at rest
        f.write(struct.pack(f"<{n}d", *radius))


def read_checkpoint_forces(path):
    """id, force and torque by id from checkpoint.bin (docs/FORMATS.md)."""
    d = open(path, "rb").read()
    if d[:8] != b"BLNDCKPT":
        fail(f"{path}: not a checkpoint")
    record = struct.unpack_from("<Q", d, 40)[0]
    at = 64 + record + 8 + 8 + 8  # payload: time, step, rebuilds

    def array(fmt, width):
        nonlocal at
        count = struct.unpack_from("<Q", d, at)[0]
        at += 8
        size = struct.calcsize("<" + fmt)
        values = struct.unpack_from(f"<{count * width}{fmt}", d, at)
        at += count * width * size
        return values

    ids = array("I", 1)
    for fmt in ("H",):
        array(fmt, 1)  # type
    for _ in range(3):
        array("d", 1)  # radius, inverse mass, inverse inertia
    for _ in range(3):
        array("d", 3)  # position, velocity, spin
    force, torque = array("d", 3), array("d", 3)
    out = {}
    for k, i in enumerate(ids):
        out[i] = (force[3 * k:3 * k + 3], torque[3 * k:3 * k + 3])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--blendem", default="build/blendem")
    ap.add_argument("--beads", type=int, default=2000)
    ap.add_argument("--pile", type=float, default=0.08, help="s of falling and piling before the comparison")
    ap.add_argument("--at", default="1,10,100,1000", help="steps at which to compare")
    ap.add_argument("--keep", help="keep the work folder here")
    ap.add_argument("--friction", type=float, default=MU, help=f"μ of every contact (default {MU})")
    ap.add_argument("--tangential", choices=["lammps", "liggghts"], default="lammps",
                    help="blendem's tangential formulation in the compared runs (the pile is always lammps)")
    args = ap.parse_args()
    args.blendem = os.path.abspath(args.blendem)  # the runs start in the work folder
    if shutil.which("liggghts") is None:
        fail("liggghts not found: on Debian 12, apt-get install liggghts")
    steps = sorted(int(s) for s in args.at.split(","))
    work = args.keep or tempfile.mkdtemp(prefix="peer_hertz_")
    os.makedirs(work, exist_ok=True)
    values = dict(rho=RHO, E=E, NU=NU, e=E_REST, mu=args.friction, n=args.beads, bx=BOX[0], by=BOX[1], bz=BOX[2],
                  tangential="lammps")
    # The pile.
    with open(os.path.join(work, "pile.toml"), "w") as f:
        f.write(CASE.format(name="pile", duration=f"{args.pile} s", snapshot=f"{args.pile} s", **values))
    values["tangential"] = args.tangential
    subprocess.run([args.blendem, "run", "pile.toml", "--out", "pile", "--force", "--quiet", "--threads", "1"],
                   cwd=work, check=True,
                   stdout=subprocess.DEVNULL)
    snaps = sorted(os.listdir(os.path.join(work, "pile", "snapshots")))
    n, pos, radius = read_snapshot(os.path.join(work, "pile", "snapshots", snaps[-1]))
    write_snapshot(os.path.join(work, "start.bin"), n, pos, radius)
    # blendem from the pile at rest, a run to each comparison step (its checkpoint at the end).
    ours = {}
    for s in steps:
        name = f"from_{s}"
        with open(os.path.join(work, name + ".toml"), "w") as f:
            f.write(CASE.format(name=name, duration=f"{s * DT:.10g} s", snapshot="0 s", **values) +
                    '[fill]\nsettle = false\nbed = "start.bin"\n')
        subprocess.run([args.blendem, "run", name + ".toml", "--out", name, "--force", "--quiet", "--threads", "1"],
                       cwd=work, check=True, stdout=subprocess.DEVNULL)
        ours[s] = read_checkpoint_forces(os.path.join(work, name, "checkpoint.bin"))
    # LIGGGHTS from the same beads.
    with open(os.path.join(work, "bed.data"), "w") as f:
        f.write(f"blendem's pile\n\n{n} atoms\n1 atom types\n\n")
        f.write(f"0 {BOX[0]} xlo xhi\n0 {BOX[1]} ylo yhi\n0 {BOX[2]} zlo zhi\n\nAtoms\n\n")
        for k in range(n):
            f.write(f"{k + 1} 1 {2 * radius[k]!r} {RHO!r} {pos[3 * k]!r} {pos[3 * k + 1]!r} {pos[3 * k + 2]!r}\n")
    # One LIGGGHTS run from the data file for each comparison step: a second
    # `run` would begin with a setup that recomputes the forces at full-step
    # velocities without advancing the springs, and so step differently.
    energies, loads = [], []
    for s in steps:
        deck = os.path.join(work, f"in.hertz_{s}")
        dump = (f'write_dump all custom forces_{s}.txt id fx fy fz tqx tqy tqz modify sort id '
                f'format "%d{" %.17g" * 6}"')
        with open(deck, "w") as f:
            f.write(DECK.format(dt=DT, runs=f"run {s}\n{dump}", **values))
        out = subprocess.run(["liggghts", "-in", deck, "-log", "none", "-nocite"], cwd=work, capture_output=True,
                             text=True)
        if out.returncode != 0:
            fail("liggghts failed:\n" + (out.stdout + out.stderr)[-3000:])
        # The kinetic energy (translation + rotation) and the walls' vertical force on the beads at the end.
        lines = out.stdout.splitlines()
        for k, line in enumerate(lines):
            if line.startswith("Loop time of"):
                last = lines[k - 1].split()
                energies.append(float(last[1]) + float(last[2]))
                loads.append(float(last[3]))
    print(f"{n} beads of 1.6–2.4 mm, piled for {args.pile} s, then from rest; Hertz–Mindlin E = {E:g} Pa, "
          f"ν = {NU}, e = {E_REST}, μ = {args.friction}")
    print("steps  beads  largest |F| (N)  max |ΔF|/max|F|  median |ΔF|/|F|  max |ΔT|/max|T|  "
          "kinetic energy (J): blendem, LIGGGHTS  the walls' vertical load (N): blendem, LIGGGHTS")
    for s in steps:
        rows = [l.split() for l in open(os.path.join(work, f"forces_{s}.txt")).read().splitlines()[9:]]
        worst_f = worst_t = largest_f = largest_t = 0.0
        relative = []
        for r in rows:
            i = int(r[0]) - 1
            mass = RHO * math.pi / 6 * (2 * radius[i]) ** 3
            f_l = (float(r[1]), float(r[2]) + mass * 9.81, float(r[3]))  # without LIGGGHTS's gravity
            t_l = tuple(float(x) for x in r[4:7])
            f_b, t_b = ours[s][i]
            df = math.dist(f_l, f_b)
            worst_f, largest_f = max(worst_f, df), max(largest_f, math.hypot(*f_b))
            worst_t, largest_t = max(worst_t, math.dist(t_l, t_b)), max(largest_t, math.hypot(*t_b))
            if math.hypot(*f_b) > 0:
                relative.append(df / math.hypot(*f_b))
        relative.sort()
        series = open(os.path.join(work, f"from_{s}", "series.csv")).read().splitlines()
        head = series[0].split(",")
        ke = float(series[-1].split(",")[head.index("kinetic_energy_J")])
        # blendem's is the beads' force on the box; LIGGGHTS's the walls' on the beads.
        load = -float(series[-1].split(",")[head.index("box_force_y_N")])
        print(f"{s:5d}  {len(rows):5d}  {largest_f:15.6g}  {worst_f / largest_f:16.3g}  "
              f"{relative[len(relative) // 2]:16.3g}  {worst_t / max(largest_t, 1e-300):15.3g}  "
              f"{ke:.6g}, {energies[steps.index(s)]:.6g}  {load:.6g}, {loads[steps.index(s)]:.6g}")
    if not args.keep:
        shutil.rmtree(work)
    else:
        print(f"work folder: {work}")


if __name__ == "__main__":
    main()
