#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Cost of fix sorter/nozzlebar per body in the field, two builds side by side (a benchmark, not a test).

Runs in.field, 1092 plain 4 mm spheres on a lattice inside the 16-valve bar's field, with each
launcher in turn, interleaved and repeated, with the valves closed (still air; the bodies rise at
1 m/s) and all 16 open (the jets blow part of them out of the field). Reports per build and case
the least over the repeats of the fix's own time (vector element 10, wall clock) per step and per
body in the field at the end, and the ratio of the builds: the cost of what changed between them,
e.g. the drag's integration over a step (docs/benchmarks.md, "Drag update").

With --callgrind each run goes through valgrind's callgrind instead, counting the instructions
executed inside the fix's force evaluations: slow (50 times), but exact and blind to the other jobs
of a shared machine, where the wall-clock times of single runs vary by a factor of two.

  liggghts-plugin/bench/drag/run_field.py --launcher build/liggghts-plugin/sorter-liggghts \\
      --baseline OLD/sorter-liggghts [--callgrind --steps 300 --repeats 1]
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "tests", "plugin", "nozzlebar"))
import jet_fields  # noqa: E402

CASES = {0: "closed (still air)", 1: "all 16 open"}


def run(args, launcher, run_dir, valves_open):
    """The fix's cost in this run (seconds, or instructions with --callgrind) and the bodies in the field."""
    shutil.rmtree(run_dir, ignore_errors=True)
    os.makedirs(run_dir)
    shutil.copy(os.path.join(HERE, "in.field"), run_dir)
    for f in ("round_jet.jet", "all_open.txt"):
        shutil.copy(os.path.join(args.workdir, f), run_dir)
    command = ["nice", launcher, "-in", "in.field", "-log", "none", "-var", "steps", str(args.steps),
               "-var", "schedule", "schedule all_open.txt" if valves_open else ""]
    if args.callgrind:
        command[1:1] = ["valgrind", "--tool=callgrind", "--callgrind-out-file=callgrind.out",
                        "--toggle-collect=LAMMPS_NS::FixSorterNozzlebar::apply_drag(double)"]
    result = subprocess.run(command, cwd=run_dir, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit("run failed (%s):\n%s" % (" ".join(command), (result.stdout + result.stderr)[-3000:]))
    seconds, bodies = re.search(r"FIX_SECONDS ([0-9.eE+-]+) BODIES ([0-9.eE+-]+)", result.stdout).groups()
    if args.callgrind:
        return float(re.search(r"Collected : (\d+)", result.stderr).group(1)), float(bodies)
    return float(seconds), float(bodies)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--launcher", required=True, help="the build to measure")
    parser.add_argument("--baseline", required=True, help="the build to compare with")
    parser.add_argument("--workdir", default="/tmp/nozzlebar-field-bench")
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--callgrind", action="store_true", help="count instructions (valgrind) instead of timing")
    args = parser.parse_args()
    args.workdir = os.path.abspath(args.workdir)
    os.makedirs(args.workdir, exist_ok=True)
    jet_fields.round_jet(os.path.join(args.workdir, "round_jet.jet"))
    with open(os.path.join(args.workdir, "all_open.txt"), "w") as f:
        f.write("# every valve open from the start\n")
        for valve in range(16):
            f.write("%d 0 1000\n" % valve)
    builds = {"baseline": os.path.abspath(args.baseline), "measured": os.path.abspath(args.launcher)}
    unit, scale = ("instructions", 1.0) if args.callgrind else ("ns", 1e9)
    best = {}
    for repeat in range(args.repeats):
        for valves_open, case in CASES.items():
            for build, launcher in builds.items():
                run_dir = os.path.join(args.workdir, "%s_open%d_r%d" % (build, valves_open, repeat))
                cost, bodies = run(args, launcher, run_dir, valves_open)
                per_step = cost / args.steps
                best[(valves_open, build)] = min(best.get((valves_open, build), (per_step, bodies)), (per_step, bodies))
                print("repeat %d, %s, %s: %.4g %s per step, %d bodies in the field at the end" % (
                    repeat, case, build, scale * per_step, unit, bodies))
                sys.stdout.flush()
    print("\n%d steps, %d repeats (least over the repeats): the fix's own %s" % (
        args.steps, args.repeats, "instructions" if args.callgrind else "time"))
    print("| valves | bodies in the field at the end | baseline [%s per step] | measured | per body and step: "
          "baseline | measured | measured / baseline |\n| --- | --- | --- | --- | --- | --- | --- |" % unit)
    for valves_open, case in CASES.items():
        (b, bodies), (m, _) = best[(valves_open, "baseline")], best[(valves_open, "measured")]
        print("| %s | %d | %.4g | %.4g | %.4g | %.4g | %.3f |" % (case, bodies, scale * b, scale * m, scale * b / bodies,
                                                                 scale * m / bodies, m / b))


if __name__ == "__main__":
    main()
