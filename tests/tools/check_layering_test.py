#!/usr/bin/python3
"""tools/check_layering.py: passes on the tree as it is, and fails, naming the
file and the rooms, on a copy of the tree with an upward include, with a
room the table does not list, and with a table whose "knows of" is not true.

usage: check_layering_test.py REPO_ROOT WORK_DIR
"""
import os
import shutil
import subprocess
import sys

repo, work = sys.argv[1], sys.argv[2]
checker = os.path.join(repo, "tools", "check_layering.py")
failures = 0


def run(root):
    r = subprocess.run([sys.executable, checker, root], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def expect(name, root, code, *phrases):
    global failures
    got, out = run(root)
    missing = [p for p in phrases if p not in out]
    if got != code or missing:
        print(f"FAIL {name}: exit {got} (want {code}), missing {missing}:\n{out}")
        failures += 1
    else:
        print(f"ok   {name}")


def fresh_copy(name):
    root = os.path.join(work, name)
    shutil.rmtree(root, ignore_errors=True)
    os.makedirs(root)
    shutil.copy(os.path.join(repo, "ARCHITECTURE.md"), root)
    shutil.copytree(os.path.join(repo, "src"), os.path.join(root, "src"))
    return root


def append(root, rel, text):
    with open(os.path.join(root, rel), "a", encoding="utf-8") as f:
        f.write(text)


expect("the tree as it is", repo, 0, "layering holds")

root = fresh_copy("upward-core")
append(root, "src/blendem/core/vec3.hpp", '\n#include "blendem/integrate/state.hpp"\n')
expect("core/ including integrate/", root, 1, "blendem/core/vec3.hpp: core/ includes integrate/, a room above it")

root = fresh_copy("upward-walls")
append(root, "src/blendem/walls/body.cpp", '\n#include "blendem/particles/particle_store.hpp"\n')
expect("walls/ including particles/", root, 1, "blendem/walls/body.cpp: walls/ includes particles/, a room above it")

root = fresh_copy("unlisted-room")
os.makedirs(os.path.join(root, "src", "blendem", "gpu"))
append(root, "src/blendem/gpu/kernels.hpp", '#include "blendem/core/vec3.hpp"\n')
expect("a room the table does not list", root, 1, "src/blendem/gpu/ is not in ARCHITECTURE.md's room table")

root = fresh_copy("stale-table")
path = os.path.join(root, "ARCHITECTURE.md")
text = open(path, encoding="utf-8").read()
row = "report, study, walls |"
assert row in text, "the app row of the table ends with report, study, walls"
open(path, "w", encoding="utf-8").write(text.replace(row, "report, study |", 1))
expect("a knows-of cell that leaves a room out", root, 1, "the row of app/ says it knows of", "it includes walls too")

print(f"{5 - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
