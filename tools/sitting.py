#!/usr/bin/python3
"""Measures issue 6's table in one sitting: each benchmark row `rounds` times
with `blendem bench --json`, on two threads and then on one (pinned to CPU 0),
and prints the medians against the targets as a Markdown table for
BENCHMARKS.md. With --old, a second binary runs the same rows on two threads
in the first `--old-rounds` rounds, interleaved, so that the two compare in
the same spell of a shared machine.

Before and after, it checks that the host gives both CPUs whole: two busy
loops side by side should take as long as one alone. A machine whose second
CPU is partly taken by the host shows it there (and not in `bench`'s core
share, which counts the guest's own time only).

usage: tools/sitting.py [--blendem build/blendem] [--rounds 5] [--old BIN]
                        [--old-rounds 3] [--mixer-run RUN_DIR] [--rows ROWS]
                        [--json OUT.json]
e.g.   tools/sitting.py --mixer-run out/case_1-3_short --old /tmp/blendem_old
"""
import argparse
import json
import multiprocessing
import os
import statistics
import subprocess
import sys
import tempfile
import time

# (name, bench arguments, threads-2 throughput target in particle-steps/s)
ROWS = {
    "bed100k": (["-n", "100000", "-s", "200"], 20e6),
    "bed1M": (["-n", "1000000", "-s", "20"], 20e6),
    "mixer": (["--case", "mixer", "-s", "60"], 15e6),
}
TARGET_SPEEDUP = 1.8
TARGET_SECONDS_1M = 0.05
TARGET_BYTES = 500
TARGET_ANALYSIS_S = 0.050
TARGET_VTK_S = 0.5


def spin(_):
    start = time.perf_counter()
    x = 0
    for k in range(20_000_000):
        x += k
    return time.perf_counter() - start


def host_check():
    """Seconds of one busy loop alone (the faster of two), and of two side by side."""
    alone = min(spin(0), spin(0))
    with multiprocessing.Pool(2) as pool:
        pair = pool.map(spin, [0, 1])
    return alone, pair


def describe_host(label, alone, pair):
    worst = max(pair) / alone
    verdict = "both CPUs whole" if worst < 1.15 else "the host takes part of a CPU: figures are not the machine's"
    return f"{label}: one busy loop {alone:.2f} s, two side by side {pair[0]:.2f} / {pair[1]:.2f} s ({verdict})"


def bench(exe, args, threads):
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        out = f.name
    try:
        cmd = [exe, "bench", *args, "-t", str(threads), "--json", out]
        pin = (lambda: os.sched_setaffinity(0, {0})) if threads == 1 else None
        done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, preexec_fn=pin)
        if done.returncode != 0:
            sys.exit(f"sitting.py: {' '.join(cmd)} failed: {done.stderr.strip().splitlines()[-1:]}")
        with open(out) as f:
            return json.load(f)
    finally:
        os.unlink(out)


def median(runs, key):
    return statistics.median(r[key] for r in runs)


def mark(ok):
    return "✓" if ok else "✗"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--blendem", default="build/blendem", help="the binary to measure (default build/blendem)")
    ap.add_argument("--rounds", type=int, default=5, help="runs of each row and thread count (default 5)")
    ap.add_argument("--old", help="a second binary, run on two threads beside the first")
    ap.add_argument("--old-rounds", type=int, default=3, help="rounds in which --old runs (default 3)")
    ap.add_argument("--mixer-run", help="benchmark this run folder's mixer (bench --from-run) instead of --case mixer")
    ap.add_argument("--rows", default="bed100k,bed1M,mixer", help="which rows (default bed100k,bed1M,mixer)")
    ap.add_argument("--json", help="also write every run's figures here")
    a = ap.parse_args()
    rows = a.rows.split(",")
    for r in rows:
        if r not in ROWS:
            sys.exit(f"sitting.py: --rows: unknown row '{r}' (known: {', '.join(ROWS)})")
    for exe in [a.blendem] + ([a.old] if a.old else []):
        if not os.access(exe, os.X_OK):
            sys.exit(f"sitting.py: {exe}: not an executable (build first: make build)")
    if a.mixer_run and not os.path.isfile(os.path.join(a.mixer_run, "checkpoint.bin")):
        sys.exit(f"sitting.py: --mixer-run {a.mixer_run}: no checkpoint.bin there")
    args = {r: list(ROWS[r][0]) for r in rows}
    if a.mixer_run and "mixer" in args:
        args["mixer"] = ["--from-run", a.mixer_run, "-s", "60"]

    host_before = host_check()
    print(describe_host("host before", *host_before), flush=True)
    started = time.strftime("%Y-%m-%d %H:%M")
    runs = {(r, who, t): [] for r in rows for who in ("new", "old") for t in (1, 2)}
    for k in range(a.rounds):
        for r in rows:
            for t in (2, 1):
                fig = bench(a.blendem, args[r], t)
                runs[(r, "new", t)].append(fig)
                print(f"round {k + 1} {r} {t} thread{'s' if t > 1 else ''}: {fig['particle_steps_per_s'] / 1e6:.2f} "
                      f"x 10^6 particle-steps/s, core share {fig['core_share']:.2f}", flush=True)
            if a.old and k < a.old_rounds:
                fig = bench(a.old, args[r], 2)
                runs[(r, "old", 2)].append(fig)
                print(f"round {k + 1} {r} old, 2 threads: {fig['particle_steps_per_s'] / 1e6:.2f} x 10^6", flush=True)
    host_after = host_check()
    print(describe_host("host after", *host_after), flush=True)

    def rate(r, who="new", t=2):
        return median(runs[(r, who, t)], "particle_steps_per_s")

    def listed(r, who="new", t=2):
        return " ".join(f"{x['particle_steps_per_s'] / 1e6:.2f}" for x in runs[(r, who, t)])

    label = {"bed100k": "bed 100 000", "bed1M": "bed 10⁶", "mixer": "mixer 400 000"}
    print(f"\n{started}, {a.rounds} rounds, `{' '.join(sys.argv)}`\n")
    print("| row | median | the runs (10⁶/s) |" + (" old, same rounds |" if a.old else "") + " target |")
    print("| --- | --- | --- |" + (" --- |" if a.old else "") + " --- |")
    for r in rows:
        target = ROWS[r][1]
        value = f"**{rate(r) / 1e6:.1f} × 10⁶**"
        ok = rate(r) >= target
        goal = f"{target / 1e6:.0f} × 10⁶"
        if r == "bed1M":
            s = median(runs[(r, "new", 2)], "particles") / rate(r)
            value += f", {s:.3f} s a step"
            ok = ok and s <= TARGET_SECONDS_1M
            goal += f", {TARGET_SECONDS_1M} s"
        old = f" {rate(r, 'old') / 1e6:.1f} ({listed(r, 'old')}) |" if a.old and runs[(r, "old", 2)] else (" |" if a.old else "")
        print(f"| {label[r]}, 2 threads | {value} | {listed(r)} |{old} {goal} {mark(ok)} |")
    ones = " / ".join(f"{rate(r, t=1) / 1e6:.2f}" for r in rows)
    print(f"| 1 thread: {' / '.join(label[r] for r in rows)} | {ones} × 10⁶ | |" + (" |" if a.old else "") + " |")
    ups = [rate(r) / rate(r, t=1) for r in rows]
    print(f"| speed-up 1 → 2 | **{' / '.join(f'{u:.2f}' for u in ups)}** | |" + (" |" if a.old else "") +
          f" {TARGET_SPEEDUP} {mark(min(ups) >= TARGET_SPEEDUP)} |")
    if "bed1M" in rows:
        one_m = runs[("bed1M", "new", 2)]
        b, an, vtk = median(one_m, "bytes_per_particle"), median(one_m, "analysis_seconds"), median(one_m, "vtk_snapshot_seconds")
        pad = " |" if a.old else ""
        print(f"| bytes a bead, 10⁶ | {b:.0f} | |{pad} ≤ {TARGET_BYTES} {mark(b <= TARGET_BYTES)} |")
        print(f"| analysis of 10⁶ | {an * 1e3:.1f} ms | |{pad} ≤ {TARGET_ANALYSIS_S * 1e3:.0f} ms {mark(an <= TARGET_ANALYSIS_S)} |")
        print(f"| one VTK snapshot of 10⁶ | {vtk:.3f} s | |{pad} ≤ {TARGET_VTK_S} s {mark(vtk <= TARGET_VTK_S)} |")
    print("\nPhases, ms a step, medians, two threads:")
    for r in rows:
        phases = runs[(r, "new", 2)][0]["phase_seconds_per_step"].keys()
        parts = ", ".join(f"{p} {1e3 * statistics.median(x['phase_seconds_per_step'][p] for x in runs[(r, 'new', 2)]):.2f}"
                          for p in phases)
        print(f"- {label[r]}: {parts}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"started": started, "command": sys.argv, "host_before": host_before, "host_after": host_after,
                       "runs": [{"row": r, "binary": who, "threads": t, "figures": runs[(r, who, t)]}
                                for (r, who, t) in runs if runs[(r, who, t)]]}, f, indent=1)


if __name__ == "__main__":
    main()
