#!/usr/bin/python3
"""Reads a run's VTK output back with VTK's own readers (Debian's python3-vtk9)
and checks it against blendem's binary snapshots and labels: counts, ids,
labels, velocities, radii, and a turning body placed at its angle.

usage: read_back.py BLENDEM_EXE WORK_DIR
"""
import math
import os
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from cli_cases import Checks, paddle_box_walls  # noqa: E402

exe, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
case = os.path.join(work, "vtk_case.toml")
with open(case, "w") as f:
    f.write("""name = "vtk_read_back"
[simulation]
duration = "0.02 s"
[particles]
count = 500
region_min = ["1 mm", "1 mm", "1 mm"]
region_max = ["19 mm", "30 mm", "19 mm"]
spacing = "1.7 mm"
[fill]
settle = false
[output]
snapshot_interval = "0.01 s"
""" + paddle_box_walls(20, 40, 3, 4, 1, 600))
out = os.path.join(work, "vtk_run")
subprocess.run([exe, "run", case, "--out", out, "--force", "--quiet", "--threads", "1"], check=True)

check = Checks()


def read_snapshot(path):
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"BLNDSNAP"
    n, time, step = struct.unpack_from("<QdQ", data, 16)
    off = 40
    ids = np.frombuffer(data, "<u4", n, off); off += 4 * n
    pos = np.frombuffer(data, "<f8", 3 * n, off).reshape(n, 3); off += 24 * n
    vel = np.frombuffer(data, "<f8", 3 * n, off).reshape(n, 3); off += 24 * n
    omega = np.frombuffer(data, "<f8", 3 * n, off).reshape(n, 3); off += 24 * n
    radius = np.frombuffer(data, "<f8", n, off)
    return time, step, ids, pos, vel, omega, radius


with open(os.path.join(out, "labels.bin"), "rb") as f:
    raw = f.read()
labels = np.frombuffer(raw[-500:], np.uint8)  # one byte per id, after the header

pvd = ET.parse(os.path.join(out, "series.pvd")).getroot()
entries = pvd.find("Collection").findall("DataSet")
times = sorted({float(e.get("timestep")) for e in entries})
check(len(times) == 3, f"three snapshot times in series.pvd, got {times}")
check(len(entries) == 9, f"particles + box + paddle per time, got {len(entries)} entries")

paddle0 = None
for e in entries:
    path = os.path.join(out, "vtk", e.get("file"))
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    check(reader.GetErrorCode() == 0, f"{path} reads without error")
    poly = reader.GetOutput()
    t = float(e.get("timestep"))
    if e.get("name") == "particles":
        step = round(t / 1e-5)
        _, sstep, ids, pos, vel, omega, radius = read_snapshot(
            os.path.join(out, "snapshots", f"snapshot_{step:09d}.bin"))
        check(sstep == step, f"snapshot step {sstep} == {step}")
        check(poly.GetNumberOfPoints() == 500, f"500 points at t={t}, got {poly.GetNumberOfPoints()}")
        check(poly.GetNumberOfVerts() == 500, f"500 vertex cells at t={t}")
        pd = poly.GetPointData()
        vid = vtk_to_numpy(pd.GetArray("id"))
        check(sorted(vid.tolist()) == list(range(500)), "ids are 0..499")
        order = np.argsort(vid)
        pts = vtk_to_numpy(poly.GetPoints().GetData())[order]
        check(np.abs(pts - pos).max() < 1e-7, f"positions match the snapshot at t={t}")
        v = vtk_to_numpy(pd.GetArray("velocity"))[order]
        check(np.abs(v - vel).max() < 1e-6 * max(1.0, np.abs(vel).max()), f"velocities match at t={t}")
        w = vtk_to_numpy(pd.GetArray("angular_velocity"))[order]
        check(np.abs(w - omega).max() < 1e-5 * max(1.0, np.abs(omega).max()), f"angular velocities match at t={t}")
        r = vtk_to_numpy(pd.GetArray("radius"))[order]
        check(np.abs(r - radius).max() < 1e-9, "radii match")
        dia = vtk_to_numpy(pd.GetArray("diameter"))[order]
        check(np.abs(dia - 2 * radius).max() < 1e-9, "diameters are twice the radii")
        check((vtk_to_numpy(pd.GetArray("material")) == 0).all(), "every bead of material 0")
        for a, name in enumerate(("label_x", "label_y", "label_z")):
            lab = vtk_to_numpy(pd.GetArray(name))[order]
            check(np.array_equal(lab, (labels >> a) & 1), f"{name} equals labels.bin")
            check(lab.sum() == 250, f"{name}: half the beads are 1")
    elif e.get("name") == "paddle":
        pts = vtk_to_numpy(poly.GetPoints().GetData()).astype(np.float64)
        check(poly.GetNumberOfPolys() > 0, "the paddle has triangles")
        if t == 0:
            paddle0 = pts
        else:
            # 600 rpm about +y through (10, 3, 10) mm: rotated by ω·t.
            angle = 600 * 2 * math.pi / 60 * t
            c, s = math.cos(angle), math.sin(angle)
            rot = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
            centre = np.array([10e-3, 3e-3, 10e-3])
            expected = (paddle0 - centre) @ rot.T + centre
            check(np.abs(pts - expected).max() < 1e-6, f"the paddle is at its angle {angle:.3f} rad at t={t}")
    elif e.get("name") == "box":
        b = poly.GetBounds()
        check(abs(b[3] - 0.04) < 1e-7 and abs(b[0]) < 1e-7, f"the box spans its case bounds, got {b}")

check.finish("VTK read-back: all checks passed")
