#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
r"""Cost of the record fixes sorter/crossings, sorter/predict and sorter/separation (a benchmark,
not a test).

Runs in.bench in three variants, interleaved and repeated (the machine is shared and noisy):
  0 no sorter fix, 1 sorter/crossings, 2 crossings + ideal-CV predictions + separation record.
Reports per variant the median loop time (wall clock, LIGGGHTS' "Loop time") and the median CPU
time of the timed steps (user + system from the kernel, less that of the same run with 0 steps:
steadier than wall time on a loaded machine; serial runs only), their ratios to variant 0, and the
number of crossings recorded (the work done).

  liggghts-plugin/bench/records/run_bench.py --launcher build/liggghts-plugin/sorter-liggghts \
      [--bodies spheres|clumps] [--np 2] [--steps 5000] [--repeats 3]
"""
import argparse
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
BELT = os.path.join(HERE, "..", "..", "examples", "crossings", "belt.stl")
NAMES = {0: "no sorter fix", 1: "sorter/crossings", 2: "crossings + predict + separation"}


def run(args, variant, repeat, steps):
    run_dir = os.path.join(args.workdir, "v%d_r%d_s%d" % (variant, repeat, steps))
    shutil.rmtree(run_dir, ignore_errors=True)
    os.makedirs(run_dir)
    shutil.copy(os.path.join(HERE, "in.bench"), run_dir)
    shutil.copy(BELT, run_dir)
    command = [args.launcher, "-in", "in.bench", "-log", "none", "-var", "variant", str(variant),
               "-var", "steps", str(steps), "-var", "clumps", "1" if args.bodies == "clumps" else "0"]
    env = dict(os.environ)
    if args.np > 1:
        command = [args.mpiexec, "-np", str(args.np), "--allow-run-as-root"] + command
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run(["nice"] + command, cwd=run_dir, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         timeout=3600)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    text = out.stdout.decode("utf-8", errors="replace")
    if out.returncode != 0:
        sys.exit("run failed (%s):\n%s" % (" ".join(command), text[-3000:]))
    loop = float(re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs", text)[-1])
    crossings = 0
    if variant >= 1 and steps > 0:
        with open(os.path.join(run_dir, "crossings.csv")) as f:
            crossings = sum(1 for _ in f) - 1
    return loop, cpu, crossings


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--launcher", required=True)
    parser.add_argument("--mpiexec", default="mpiexec")
    parser.add_argument("--np", type=int, default=1)
    parser.add_argument("--bodies", choices=("spheres", "clumps"), default="spheres")
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--workdir", default="bench_records")
    args = parser.parse_args()

    loops = {v: [] for v in NAMES}
    cpus = {v: [] for v in NAMES}
    crossings = {}
    for repeat in range(args.repeats):
        for variant in NAMES:
            _, setup_cpu, _ = run(args, variant, repeat, 0)
            loop, cpu, crossings[variant] = run(args, variant, repeat, args.steps)
            loops[variant].append(loop)
            cpus[variant].append(cpu - setup_cpu)
    print("%s, %d steps, %d rank(s), %d repeats interleaved; medians (all runs in brackets):" %
          (args.bodies, args.steps, args.np, args.repeats))
    print("| variant | loop time [s] | ratio | CPU time of the steps [s] | ratio | crossings recorded |")
    print("| --- | --- | --- | --- | --- | --- |")
    for variant, name in NAMES.items():
        loop, cpu = statistics.median(loops[variant]), statistics.median(cpus[variant])
        print("| %s | %.3f (%s) | %.3f | %.3f (%s) | %.3f | %d |" % (
            name, loop, ", ".join("%.3f" % t for t in loops[variant]), loop / statistics.median(loops[0]),
            cpu, ", ".join("%.3f" % t for t in cpus[variant]), cpu / statistics.median(cpus[0]), crossings[variant]))


if __name__ == "__main__":
    main()
