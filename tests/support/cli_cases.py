"""Shared pieces of the Python command-line tests: the walls of a small case
(a box with a paddle turning about +y through its middle) and a check() that
collects failures instead of stopping at the first."""

import sys


def paddle_box_walls(side_mm, height_mm, paddle_y_mm, margin_mm, radius_mm, rpm):
    """[[body]] tables: a container box side × height × side (mm) and a capsule
    paddle along x at height paddle_y, margin_mm from the box's sides,
    turning at rpm about the vertical axis through the box's middle."""
    mid = side_mm / 2
    return f"""[[body]]
name = "box"
container = true
  [[body.shape]]
  type = "box_interior"
  min = [0, 0, 0]
  max = ["{side_mm:g} mm", "{height_mm:g} mm", "{side_mm:g} mm"]
[[body]]
name = "paddle"
  [[body.shape]]
  type = "capsule"
  a = ["{margin_mm:g} mm", "{paddle_y_mm:g} mm", "{mid:g} mm"]
  b = ["{side_mm - margin_mm:g} mm", "{paddle_y_mm:g} mm", "{mid:g} mm"]
  radius = "{radius_mm:g} mm"
  [body.rotation]
  axis_point = ["{mid:g} mm", "{paddle_y_mm:g} mm", "{mid:g} mm"]
  axis = [0, 1, 0]
  speed = "{rpm:g} rpm"
"""


def tiny_paddle_case(duration_s, interval_s):
    """A case of 1500 Table 1 beads packed in the paddle box, unsettled, the
    paddle at 300 rpm: `duration_s` long, indices and snapshots every
    `interval_s`, no VTK (the study tests' base case)."""
    return f"""name = "tiny"
[simulation]
duration = "{duration_s:g} s"
[particles]
count = 1500
region_min = ["1 mm", "1 mm", "1 mm"]
region_max = ["24 mm", "30 mm", "24 mm"]
lattice = "fcc"
spacing = "1.6 mm"
jitter = "0.02 mm"
[fill]
settle = false
[analysis]
interval = "{interval_s:g} s"
ratios = [27]
[output]
snapshot_interval = "{interval_s:g} s"
vtk = false
""" + paddle_box_walls(25, 40, 4, 4, 1.5, 300)


class Checks:
    def __init__(self):
        self.failures = []

    def __call__(self, ok, what):
        if not ok:
            self.failures.append(what)
            print("FAIL:", what)

    def finish(self, passed_message):
        if self.failures:
            print(f"{len(self.failures)} checks failed")
            sys.exit(1)
        print(passed_message)
