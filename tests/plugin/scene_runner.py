# SPDX-License-Identifier: GPL-3.0-or-later
"""Runs small LIGGGHTS scenes through sorter-liggghts for the plugin's scene tests."""
import argparse
import csv
import os
import shutil
import subprocess
import sys


def arguments(description):
    """The options every scene test takes (CTest passes them)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--launcher", required=True, help="path of sorter-liggghts")
    parser.add_argument("--mpiexec", default="mpiexec", help="MPI launcher for runs on several ranks")
    parser.add_argument("--workdir", required=True, help="directory for the runs (recreated)")
    return parser


def run_scene(args, scene_dir, input_name, run_name, np=1, files=(), variables=None, expect_failure=False):
    """Copies the input and `files` from scene_dir into workdir/run_name and runs the launcher there.
    Returns (run directory, combined screen output). Fails the test if the run fails (or succeeds
    when expect_failure)."""
    run_dir = os.path.join(args.workdir, run_name)
    shutil.rmtree(run_dir, ignore_errors=True)
    os.makedirs(run_dir)
    for name in (input_name,) + tuple(files):
        shutil.copy(os.path.join(scene_dir, name), run_dir)
    command = ["nice", args.launcher, "-in", input_name, "-log", "log.liggghts"]
    for name, value in (variables or {}).items():
        command += ["-var", name] + ([str(v) for v in value] if isinstance(value, (list, tuple)) else [str(value)])
    env = dict(os.environ)
    if np > 1:
        command = ["nice", args.mpiexec, "-np", str(np)] + (["--allow-run-as-root"] if os.geteuid() == 0 else []) + command[1:]
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
    result = subprocess.run(command, cwd=run_dir, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            universal_newlines=True, timeout=300)
    failed = result.returncode != 0
    if failed != expect_failure:
        sys.stdout.write(result.stdout[-4000:])
        fail("%s: %s exited with %d" % (run_name, " ".join(command), result.returncode))
    return run_dir, result.stdout


def read_csv(path):
    """Rows of a CSV file as dicts; values that are numbers become floats."""
    def value(text):
        try:
            return float(text)
        except ValueError:
            return text
    with open(path, newline="") as f:
        return [{k: value(v) for k, v in row.items()} for row in csv.DictReader(f)]


def sorted_lines(path):
    with open(path) as f:
        lines = f.read().splitlines()
    return [lines[0]] + sorted(lines[1:])


def check(condition, message):
    if not condition:
        fail(message)


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)
