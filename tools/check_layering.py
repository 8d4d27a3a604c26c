#!/usr/bin/python3
"""Checks that the rooms of src/blendem/ include only downwards.

ARCHITECTURE.md's room table lists the rooms from the bottom up: a room may
include its own headers and those of the rooms in the rows above its own
(which sit below it in the house). This script reads every #include
"blendem/ROOM/..." of src/blendem/ and fails when

  - a room includes a room listed after it (an upward arrow),
  - a room of src/blendem/ is missing from the table, or the table names a
    room that is not there,
  - a row's "knows of" column is not exactly the rooms that the room's files
    include (so the table stays true as the code changes).

usage: check_layering.py [REPO_ROOT]   (default: the repository this file is in)
Exit 0 when the house holds, 1 with one line per problem otherwise.
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"blendem/([a-z_]+)/[^"]+"', re.M)
ROW = re.compile(r"^\|\s*`([a-z_]+)/`\s*\|(.*)\|\s*(.*?)\s*\|\s*$")


def read_table(architecture):
    """The table's rooms in order, each with the set its "knows of" names."""
    rows = []
    with open(architecture, encoding="utf-8") as f:
        for line in f:
            m = ROW.match(line.rstrip("\n"))
            if m:
                knows = m.group(3)
                named = set() if knows.strip() in ("nothing", "") else set(re.findall(r"[a-z_]+", knows))
                rows.append((m.group(1), named))
    return rows


def includes_by_room(src):
    """For each room of src/blendem/: {included room: first file that includes it}."""
    found = {}
    for room in sorted(os.listdir(src)):
        path = os.path.join(src, room)
        if not os.path.isdir(path):
            continue
        found[room] = {}
        for folder, _, files in os.walk(path):
            for name in sorted(files):
                if not name.endswith((".hpp", ".cpp", ".hpp.in", ".h")):
                    continue
                file = os.path.join(folder, name)
                with open(file, encoding="utf-8") as f:
                    for other in INCLUDE.findall(f.read()):
                        found[room].setdefault(other, os.path.relpath(file, os.path.dirname(src)))
    return found


def check(root):
    architecture = os.path.join(root, "ARCHITECTURE.md")
    src = os.path.join(root, "src", "blendem")
    rows = read_table(architecture)
    if not rows:
        return [f"{architecture}: no room table (rows like | `core/` | ... | ... |)"]
    order = {room: k for k, (room, _) in enumerate(rows)}
    actual = includes_by_room(src)
    problems = []
    for room in actual:
        if room not in order:
            problems.append(f"src/blendem/{room}/ is not in ARCHITECTURE.md's room table")
    for room, _ in rows:
        if room not in actual:
            problems.append(f"ARCHITECTURE.md names the room {room}/, which src/blendem/ does not have")
    for room, named in rows:
        if room not in actual:
            continue
        used = {other for other in actual[room] if other != room}
        for other in sorted(used):
            if other in order and order[other] > order[room]:
                problems.append(f"{actual[room][other]}: {room}/ includes {other}/, a room above it "
                                f"(ARCHITECTURE.md lists {other}/ after {room}/)")
        if used != named:
            missing, extra = sorted(used - named), sorted(named - used)
            what = []
            if missing:
                what.append("it includes " + ", ".join(missing) + " too")
            if extra:
                what.append("it does not include " + ", ".join(extra))
            problems.append(f"ARCHITECTURE.md: the row of {room}/ says it knows of "
                            f"{', '.join(sorted(named)) or 'nothing'}, but {'; '.join(what)}")
    return problems


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        return 1
    print(f"layering holds: {len(read_table(os.path.join(root, 'ARCHITECTURE.md')))} rooms, every include points down")
    return 0


if __name__ == "__main__":
    sys.exit(main())
