#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Cost of fix sorter/nozzlebar in a sorter-like scene (a benchmark, not a test).

Runs in.bench in three variants, interleaved and repeated (the machine is shared and noisy):
  0 the scene without the nozzle bar, 1 with the bar and all valves closed, 2 with all 16 open
during the timed segment; with --fields, variant 0 and variant 2 once per jet field instead (the
drag's cost against the field's cell size, side by side). Each run first builds the particle stream (identical in all variants
up to the still-air drag inside the bar's box), then times `timed_steps` steps. Reports, per
variant, the shortest wall-clock loop time of the timed segment and the least CPU time of the whole
run over the repeats, their ratios to variant 0, and the time the fix itself measured inside its
force evaluations (MPI_Wtime) as a share of the timed loop.

  liggghts-plugin/bench/nozzlebar/run_bench.py --launcher build/liggghts-plugin/sorter-liggghts
  liggghts-plugin/bench/nozzlebar/run_bench.py --launcher ... --fields 2mm=F2.jet 1mm=F1.jet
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


def write_plate(path, x0, x1):
    """A horizontal rectangle x0..x1 by the belt width at z = 0, as ASCII STL."""
    with open(path, "w") as f:
        f.write("solid plate\n")
        for tri in (((x0, -0.09, 0), (x1, -0.09, 0), (x1, 0.09, 0)), ((x0, -0.09, 0), (x1, 0.09, 0), (x0, 0.09, 0))):
            f.write(" facet normal 0 0 1\n  outer loop\n")
            for v in tri:
                f.write("   vertex %g %g %g\n" % v)
            f.write("  endloop\n endfacet\n")
        f.write("endsolid plate\n")


def run(args, work, variant, field, tag):
    run_dir = os.path.join(work, tag)
    shutil.rmtree(run_dir, ignore_errors=True)
    os.makedirs(run_dir)
    for name in ("in.bench",):
        shutil.copy(os.path.join(HERE, name), run_dir)
    for name in ("belt.stl", "tray.stl", "all_open.txt"):
        shutil.copy(os.path.join(work, name), run_dir)
    shutil.copy(field, os.path.join(run_dir, "bar.jet"))
    schedule = "schedule all_open.txt" if variant == 2 else ""
    command = ["nice", args.launcher, "-in", "in.bench", "-log", "log.liggghts", "-var", "variant", str(variant),
               "-var", "rate", str(args.rate), "-var", "bed", str(args.bed),
               "-var", "prep_steps", str(args.prep_steps), "-var", "timed_steps", str(args.timed_steps),
               "-var", "field", "bar.jet", "-var", "schedule", schedule]
    with open(os.path.join(run_dir, "screen.txt"), "wb") as screen:
        process = subprocess.Popen(command, cwd=run_dir, stdout=screen, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(process.pid, 0)
    with open(os.path.join(run_dir, "screen.txt"), "rb") as screen:
        text = screen.read().decode("utf-8", errors="replace")
    if status != 0:
        sys.exit("run failed (%s):\n%s" % (" ".join(command), text[-3000:]))
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", text)
    loop, steps, atoms = loops[-1]
    # CPU time of the whole run (building the stream and the timed segment): unlike wall-clock
    # time it does not grow when other jobs take the cores.
    result = {"loop": float(loop), "atoms": int(atoms), "cpu": usage.ru_utime + usage.ru_stime}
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
    parser.add_argument("--rate", type=float, default=700.0,
                        help="bodies per second onto the belt (700: the paper's 1840 peppercorns in about 2.6 s)")
    parser.add_argument("--bed", type=int, default=1500, help="bodies resting upstream (the rest of the batch)")
    parser.add_argument("--fields", nargs="+", metavar="LABEL=FILE",
                        help="jet fields to compare with all valves open (default: the three variants on a "
                             "synthetic 2 mm round jet)")
    args = parser.parse_args()
    fields = []
    for item in args.fields or []:
        label, _, path = item.partition("=")
        if not label or not os.path.isfile(path):
            parser.error("--fields expects LABEL=FILE with an existing jet field file, got '%s'" % item)
        fields.append((label, os.path.abspath(path)))
    args.launcher = os.path.abspath(args.launcher)
    work = os.path.abspath(args.workdir)
    os.makedirs(work, exist_ok=True)
    write_plate(os.path.join(work, "belt.stl"), -0.15, 0.0)
    write_plate(os.path.join(work, "tray.stl"), -0.35, -0.18)
    jet_fields.round_jet(os.path.join(work, "bar.jet"))
    # (name, variant, field): the configurations, each run once per repeat, interleaved
    configs = ([(name, variant, os.path.join(work, "bar.jet")) for variant, name in NAMES.items()] if not fields else
               [(NAMES[0], 0, os.path.join(work, "bar.jet"))] + [("%s, %s" % (NAMES[2], label), 2, path)
                                                                for label, path in fields])
    t_open = args.prep_steps * 1e-5
    with open(os.path.join(work, "all_open.txt"), "w") as f:
        f.write("# every valve open during the timed segment\n")
        for valve in range(16):
            f.write("%d %.9g 1000\n" % (valve, t_open))

    results = {name: [] for name, _, _ in configs}
    for repeat in range(args.repeats):
        for k, (name, variant, field) in enumerate(configs):
            r = run(args, work, variant, field, "c%d_r%d" % (k, repeat))
            results[name].append(r)
            print("repeat %d, %s: loop %.3f s, run CPU %.2f s, %d atoms%s" % (
                repeat, name, r["loop"], r["cpu"], r["atoms"],
                ", fix %.4f s, %d bodies in the field" % (r["fix"], r["in_field"]) if variant else ""))
            sys.stdout.flush()
    base_loop = min(r["loop"] for r in results[NAMES[0]])
    base_cpu = min(r["cpu"] for r in results[NAMES[0]])
    first_fix = next((min(r["fix"] for r in results[name]) for name, variant, _ in configs if variant), None)
    print("\nrate %g bodies/s, bed %d, %d + %d steps, %d repeats (minimum over repeats)" % (
        args.rate, args.bed, args.prep_steps, args.timed_steps, args.repeats))
    print("| variant | atoms | timed loop [s] | ratio | whole-run CPU [s] | ratio | fix's own time [s] | ratio | "
          "fix's own time / timed loop |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for name, variant, _ in configs:
        loop = min(r["loop"] for r in results[name])
        cpu = min(r["cpu"] for r in results[name])
        fix = min(r["fix"] for r in results[name]) if variant else None
        print("| %s | %d | %.3f | %.3f | %.2f | %.3f | %s | %s | %s |" % (
            name, results[name][0]["atoms"], loop, loop / base_loop, cpu, cpu / base_cpu,
            "-" if fix is None else "%.4f" % fix, "-" if fix is None else "%.2f" % (fix / first_fix),
            "-" if fix is None else "%.2f %%" % (100 * min(r["fix"] / r["loop"] for r in results[name]))))


if __name__ == "__main__":
    main()
