#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Cost of fix sorter/nozzlebar in a sorter-like scene (a benchmark, not a test).

Runs in.bench in three variants, interleaved and repeated (the machine is shared and noisy):
  0 the scene without the nozzle bar, 1 with the bar and all valves closed, 2 with all 16 open
during the timed segment. Each run first builds the particle stream (identical in all variants
up to the still-air drag inside the bar's box), then times `timed_steps` steps. Reports, per
variant, the median loop time of the timed segment, its ratio to variant 0, and the time the fix
itself measured inside its force evaluations (MPI_Wtime) as a share of the loop time.

  liggghts-plugin/bench/nozzlebar/run_bench.py --launcher build/liggghts-plugin/sorter-liggghts
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "tests", "plugin", "nozzlebar"))
import jet_fields  # noqa: E402

NAMES = {0: "no nozzle bar", 1: "bar, all valves closed", 2: "bar, all 16 valves open"}


def write_belt(path):
    with open(path, "w") as f:
        f.write("solid belt\n")
        for tri in (((-0.15, -0.09, 0), (0, -0.09, 0), (0, 0.09, 0)), ((-0.15, -0.09, 0), (0, 0.09, 0), (-0.15, 0.09, 0))):
            f.write(" facet normal 0 0 1\n  outer loop\n")
            for v in tri:
                f.write("   vertex %g %g %g\n" % v)
            f.write("  endloop\n endfacet\n")
        f.write("endsolid belt\n")


def run(args, work, variant, repeat):
    run_dir = os.path.join(work, "v%d_r%d" % (variant, repeat))
    shutil.rmtree(run_dir, ignore_errors=True)
    os.makedirs(run_dir)
    for name in ("in.bench",):
        shutil.copy(os.path.join(HERE, name), run_dir)
    for name in ("belt.stl", "bar.jet", "all_open.txt"):
        shutil.copy(os.path.join(work, name), run_dir)
    schedule = "schedule all_open.txt" if variant == 2 else ""
    command = ["nice", args.launcher, "-in", "in.bench", "-log", "log.liggghts", "-var", "variant", str(variant),
               "-var", "prep_steps", str(args.prep_steps), "-var", "timed_steps", str(args.timed_steps),
               "-var", "field", "bar.jet", "-var", "schedule", schedule]
    out = subprocess.run(command, cwd=run_dir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=3600)
    text = out.stdout.decode("utf-8", errors="replace")
    if out.returncode != 0:
        sys.exit("run failed (%s):\n%s" % (" ".join(command), text[-3000:]))
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", text)
    loop, steps, atoms = loops[-1]
    result = {"loop": float(loop), "atoms": int(atoms)}
    if variant > 0:
        before = float(re.search(r"JET_SECONDS_BEFORE ([0-9.eE+-]+)", text).group(1))
        after = float(re.search(r"JET_SECONDS_AFTER ([0-9.eE+-]+)", text).group(1))
        result["fix"] = after - before
        result["in_field"] = float(re.search(r"JET_BODIES_IN_FIELD ([0-9.eE+-]+)", text).group(1))
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--launcher", required=True)
    parser.add_argument("--workdir", default="/tmp/nozzlebar-bench")
    parser.add_argument("--prep-steps", type=int, default=20000, help="steps to build the stream (0.2 s)")
    parser.add_argument("--timed-steps", type=int, default=5000, help="timed steps (50 ms)")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    args.launcher = os.path.abspath(args.launcher)
    work = os.path.abspath(args.workdir)
    os.makedirs(work, exist_ok=True)
    write_belt(os.path.join(work, "belt.stl"))
    jet_fields.round_jet(os.path.join(work, "bar.jet"))
    t_open = args.prep_steps * 1e-5
    with open(os.path.join(work, "all_open.txt"), "w") as f:
        f.write("# every valve open during the timed segment\n")
        for valve in range(16):
            f.write("%d %.9g 1000\n" % (valve, t_open))

    results = {v: [] for v in NAMES}
    for repeat in range(args.repeats):
        for variant in NAMES:
            r = run(args, work, variant, repeat)
            results[variant].append(r)
            print("repeat %d variant %d: loop %.3f s, %d atoms%s" % (
                repeat, variant, r["loop"], r["atoms"],
                ", fix %.4f s, %d bodies in the field" % (r["fix"], r["in_field"]) if variant else ""))
            sys.stdout.flush()
    base = statistics.median(r["loop"] for r in results[0])
    print("\n| variant | atoms | loop time [s] (median of %d) | ratio to no bar | fix's own time / loop time |" % args.repeats)
    print("| --- | --- | --- | --- | --- |")
    for variant, name in NAMES.items():
        loop = statistics.median(r["loop"] for r in results[variant])
        own = "-" if variant == 0 else "%.2f %%" % (100 * statistics.median(r["fix"] / r["loop"] for r in results[variant]))
        print("| %s | %d | %.3f | %.4f | %s |" % (name, results[variant][0]["atoms"], loop, loop / base, own))


if __name__ == "__main__":
    main()
