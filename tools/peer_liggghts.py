#!/usr/bin/python3
"""Runs the peer, LIGGGHTS, on blendem's own settled bed, so that issue 6's
"the best peer on the same machine" is measured on the machine of the day.

The bed is the one `blendem bench -n N` settles and caches (it is made first
if the cache lacks it): its positions, velocities and spins go into a
LIGGGHTS data file, and LIGGGHTS steps it with the same law (linear spring
with tangential history, `hooke/stiffness`: Table 1's k = 1000 N/m for both
the normal and the tangential spring, μ = 0.3, the damping of e = 0.9), the
same five walls, gravity, Δt = 1e-5 s and skin 0.15 mm, on 1 and on 2 MPI
ranks, `rounds` times each, alternating. It prints each run's
particle-steps/s (LIGGGHTS' own loop time) and the medians.

LIGGGHTS is not one of blendem's dependencies: Debian 12 has it as a package
(`apt-get install liggghts`, 3.8.0, with Open MPI), which this tool does not
install.

usage: tools/peer_liggghts.py [-n 100000] [--steps 400] [--rounds 3]
                              [--blendem build/blendem] [--cache DIR]
"""
import argparse
import math
import os
import shutil
import statistics
import struct
import subprocess
import sys
import tempfile

DIAMETER = 1.5e-3  # m, Table 1
DENSITY = 2500.0  # kg/m³
STIFFNESS = 1000.0  # N/m
RESTITUTION = 0.9
FRICTION = 0.3
SPACING = 1.65e-3  # m, the lattice of reference_bed.cpp
HEIGHT = 82.5e-3  # m, the lattice's top; the box is 1.5 times as tall
LAYERS = 50  # lattice layers in HEIGHT

INPUT = """# blendem's settled bed (issue 6): Table 1 beads, linear spring with
# tangential history, five walls, gravity along -y.
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
processors * 1 *
read_data {data}
neighbor {skin} bin
neigh_modify delay 0
fix m1 all property/global kn peratomtypepair 1 {k}
fix m2 all property/global kt peratomtypepair 1 {k}
fix m3 all property/global gamman peratomtypepair 1 {gamma}
fix m4 all property/global gammat peratomtypepair 1 {gamma}
fix m5 all property/global coefficientFriction peratomtypepair 1 {mu}
pair_style gran model hooke/stiffness tangential history
pair_coeff * *
timestep 1e-5
fix grav all gravity 9.81 vector 0 -1 0
fix w1 all wall/gran model hooke/stiffness tangential history primitive type 1 yplane 0.0
fix w2 all wall/gran model hooke/stiffness tangential history primitive type 1 xplane 0.0
fix w3 all wall/gran model hooke/stiffness tangential history primitive type 1 xplane {side}
fix w4 all wall/gran model hooke/stiffness tangential history primitive type 1 zplane 0.0
fix w5 all wall/gran model hooke/stiffness tangential history primitive type 1 zplane {side}
fix integr all nve/sphere
thermo 1000
run 10
run {steps}
"""


def fail(message):
    print("peer_liggghts: " + message, file=sys.stderr)
    sys.exit(1)


def read_snapshot(path):
    """blendem's snapshot (io/snapshot.cpp): header, then by particle id the
    ids, positions, velocities, spins and radii."""
    data = open(path, "rb").read()
    if len(data) < 40 or data[:8] != b"BLNDSNAP":
        fail(f"{path}: not a blendem snapshot")
    n = struct.unpack_from("<Q", data, 16)[0]
    if len(data) != 40 + 84 * n:
        fail(f"{path}: not a blendem snapshot of this version (size {len(data)} for {n} beads)")
    off = 40 + 4 * n
    pos = struct.unpack_from(f"<{3 * n}d", data, off)
    vel = struct.unpack_from(f"<{3 * n}d", data, off + 24 * n)
    spin = struct.unpack_from(f"<{3 * n}d", data, off + 48 * n)
    radius = struct.unpack_from(f"<{n}d", data, off + 72 * n)
    return n, pos, vel, spin, radius


def write_data(path, n, pos, vel, spin, radius, side, top):
    with open(path, "w") as f:
        f.write(f"blendem's settled bed\n\n{n} atoms\n1 atom types\n\n")
        f.write(f"0 {side:.9g} xlo xhi\n0 {top:.9g} ylo yhi\n0 {side:.9g} zlo zhi\n\nAtoms\n\n")
        for k in range(n):
            f.write(f"{k + 1} 1 {2 * radius[k]:.9g} {DENSITY:g} {pos[3 * k]:.12g} {pos[3 * k + 1]:.12g} "
                    f"{pos[3 * k + 2]:.12g}\n")
        f.write("\nVelocities\n\n")
        for k in range(n):
            f.write(f"{k + 1} {vel[3 * k]:.9g} {vel[3 * k + 1]:.9g} {vel[3 * k + 2]:.9g} "
                    f"{spin[3 * k]:.9g} {spin[3 * k + 1]:.9g} {spin[3 * k + 2]:.9g}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-n", "--particles", type=int, default=100000, help="beads (default 100000)")
    ap.add_argument("--steps", type=int, default=400, help="timed steps a run (default 400)")
    ap.add_argument("--rounds", type=int, default=3, help="runs on each rank count (default 3)")
    ap.add_argument("--blendem", default="build/blendem", help="makes the settled bed if the cache lacks it")
    ap.add_argument("--cache", default=os.environ.get("BLENDEM_CACHE", os.path.expanduser("~/.cache/blendem")),
                    help="blendem's cache folder (default $BLENDEM_CACHE or ~/.cache/blendem)")
    args = ap.parse_args()
    for tool in ("liggghts", "mpirun"):
        if shutil.which(tool) is None:
            fail(f"{tool} not found: on Debian 12, apt-get install liggghts (it brings Open MPI)")
    if args.particles < 100 or args.steps < 1 or args.rounds < 1:
        fail("--particles must be at least 100, --steps and --rounds at least 1")
    snap = os.path.join(args.cache, f"bed_{args.particles}_v2.snap")
    if not os.path.exists(snap):
        print(f"making the settled bed with {args.blendem} bench (once)", file=sys.stderr)
        subprocess.run([args.blendem, "bench", "-n", str(args.particles), "-s", "1", "--cache", args.cache],
                       check=True, stdout=subprocess.DEVNULL)
    n, pos, vel, spin, radius = read_snapshot(snap)
    # reference_bed.cpp's box: the lattice's columns plus half a diameter.
    per_side = math.ceil(math.sqrt(n / LAYERS))
    side = per_side * SPACING + 0.5 * DIAMETER
    mass = DENSITY * math.pi / 6 * DIAMETER**3
    log_e = math.log(RESTITUTION)
    zeta = -log_e / math.sqrt(math.pi**2 + log_e**2)
    # hooke/stiffness without absolute damping: force = gamma · m_eff · v.
    gamma = 2 * zeta * math.sqrt(STIFFNESS / (0.5 * mass))
    with tempfile.TemporaryDirectory(prefix="peer_liggghts_") as work:
        data = os.path.join(work, "bed.data")
        write_data(data, n, pos, vel, spin, radius, side, 1.5 * HEIGHT)
        deck = os.path.join(work, "in.bed")
        with open(deck, "w") as f:
            f.write(INPUT.format(data=data, skin=0.1 * DIAMETER, k=STIFFNESS, gamma=f"{gamma:.6g}", mu=FRICTION,
                                 side=f"{side:.9g}", steps=args.steps))
        figures = {1: [], 2: []}
        for r in range(args.rounds):
            for ranks in (2, 1):
                out = subprocess.run(["mpirun", "--allow-run-as-root", "-np", str(ranks), "liggghts", "-in", deck,
                                      "-log", "none", "-nocite"], cwd=work, capture_output=True, text=True)
                loops = [l for l in out.stdout.splitlines() if l.startswith("Loop time of")]
                if out.returncode != 0 or len(loops) < 2:
                    fail(f"liggghts failed on {ranks} ranks:\n" + (out.stdout + out.stderr)[-2000:])
                seconds = float(loops[-1].split()[3])
                figures[ranks].append(n * args.steps / seconds)
                print(f"round {r + 1}, {ranks} rank(s): {figures[ranks][-1] / 1e6:.2f} x 10^6 particle-steps/s")
    for ranks in (1, 2):
        runs = " ".join(f"{x / 1e6:.2f}" for x in figures[ranks])
        print(f"LIGGGHTS, {n} beads, {ranks} rank(s): median {statistics.median(figures[ranks]) / 1e6:.2f} x 10^6 "
              f"particle-steps/s ({runs})")


if __name__ == "__main__":
    main()
