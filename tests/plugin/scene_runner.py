# SPDX-License-Identifier: GPL-3.0-or-later
"""Runs small LIGGGHTS scenes through sorter-liggghts for the plugin's scene tests."""
import argparse
import csv
import math
import os
import shutil
import subprocess
import sys

LIMIT_FILE_SIZE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "limit_file_size.py")


def arguments(description):
    """The options every scene test takes (CTest passes them)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--launcher", required=True, help="path of sorter-liggghts")
    parser.add_argument("--mpiexec", default="mpiexec", help="MPI launcher for runs on several ranks")
    parser.add_argument("--workdir", required=True, help="directory for the runs (recreated)")
    parser.add_argument("--serial-dir", help="with --np > 1: the run on one rank to compare with (else rerun here)")
    return parser


def run_scenes(description, scenes):
    """The entry point of a check script: runs the scene named by --scene, one of `scenes`
    ({name: function(args)}), on --np ranks, and prints PASS when it returns."""
    parser = arguments(description)
    parser.add_argument("--scene", choices=sorted(scenes), required=True)
    parser.add_argument("--np", type=int, default=1)
    args = parser.parse_args()
    scenes[args.scene](args)
    print("PASS")


def run_scene(args, scene_dir, input_name, run_name, np=1, files=(), variables=None, expect_failure=False,
              file_size_limit=None, fresh=True):
    """Copies the input and `files` (relative to scene_dir, or absolute) into workdir/run_name and runs
    the launcher there; with file_size_limit, no file it writes can grow beyond that many bytes
    (limit_file_size.py: a full disk). The directory is made anew, unless not fresh (a run that
    continues the one before it there).
    Returns (run directory, combined screen output). Fails the test if the run fails (or succeeds
    when expect_failure)."""
    run_dir = os.path.join(args.workdir, run_name)
    if fresh:
        shutil.rmtree(run_dir, ignore_errors=True)
    os.makedirs(run_dir, exist_ok=True)
    for name in (input_name,) + tuple(files):
        shutil.copy(os.path.join(scene_dir, name), run_dir)
    command = ["nice", args.launcher, "-in", input_name, "-log", "log.liggghts"]
    for name, value in (variables or {}).items():
        command += ["-var", name] + ([str(v) for v in value] if isinstance(value, (list, tuple)) else [str(value)])
    env = dict(os.environ)
    if file_size_limit is not None:
        # Only the launcher's ranks are limited, so always through mpiexec (on one rank, MPI's helper
        # would be the launcher's child). Their shared-memory segments are files too: TCP needs none.
        command = command[:1] + [sys.executable, LIMIT_FILE_SIZE, str(file_size_limit)] + command[1:]
        env.update(OMPI_MCA_btl="self,tcp")
    if np > 1 or file_size_limit is not None:
        command = ["nice", args.mpiexec, "-np", str(np)] + (["--allow-run-as-root"] if os.geteuid() == 0 else []) + command[1:]
        # No mpi_yield_when_idle: Open MPI yields by itself when there are more ranks than cores,
        # and a rank that yields while it waits for the other at every step gives its core to
        # other work for a time slice each time (a 1 s test took 230 s beside two simulation runs).
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
    # errors="replace": LIGGGHTS-PUBLIC 3.8.0 adds a "tip of the day" to one error in ten, from freed
    # memory in Debian's build (Error::all), so the screen output is not always valid UTF-8.
    result = subprocess.run(command, cwd=run_dir, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            encoding="utf-8", errors="replace", timeout=300)
    failed = result.returncode != 0
    if failed != expect_failure:
        sys.stdout.write(result.stdout[-4000:])
        fail("%s: %s exited with %d" % (run_name, " ".join(command), result.returncode))
    return run_dir, result.stdout


def compare_with_serial(args, run_dir, outputs, rerun):
    """Checks that the files `outputs` of this run on args.np ranks hold the same rows as on one rank:
    the run of --serial-dir, or rerun() -> directory of a serial run."""
    serial_dir = args.serial_dir or rerun()
    for name in outputs:
        serial, parallel = sorted_lines(os.path.join(serial_dir, name)), sorted_lines(os.path.join(run_dir, name))
        differing = [(a, b) for a, b in zip(serial, parallel) if a != b]
        check(len(serial) == len(parallel) and not differing, "%s: np1 and np%d differ: %d vs %d lines, first %s" %
              (name, args.np, len(serial), len(parallel), differing[:1]))
    print("np1 and np%d: the same rows in %s" % (args.np, ", ".join(outputs)))


def check_bad_arguments(args, scene_dir, input_name, style, cases, files=(), variables=None):
    """Runs input_name once per (arguments, expected) of `cases` with -var arguments "..."; each run
    must fail with exactly one ERROR line that contains "Fix <style>: <expected>"."""
    for i, (arguments, expected) in enumerate(cases):
        _, screen = run_scene(args, scene_dir, input_name, "bad%d" % i, files=files,
                              variables=dict(variables or {}, arguments=arguments), expect_failure=True)
        errors = [line for line in screen.splitlines() if line.startswith("ERROR")]
        check(len(errors) == 1 and ("Fix %s: %s" % (style, expected)) in errors[0],
              "'%s': expected the error '%s', got %s" % (arguments, expected, errors))
        print("%-50s -> %s" % (arguments, errors[0]))


def write_files(directory, texts):
    """Writes {name: text} into directory (made if need be); returns the paths, for run_scene's files."""
    os.makedirs(directory, exist_ok=True)
    paths = []
    for name, text in texts.items():
        with open(os.path.join(directory, name), "w") as f:
            f.write(text)
        paths.append(os.path.join(directory, name))
    return paths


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


def centroid_error_problems(errors, sd, sd_tolerance, what):
    """(mean, SD, messages) of a sample of centroid errors (x and y components pooled) against
    N(0, sd): a message for fewer than 80 components, a mean beyond 4 of its standard errors,
    or an SD outside sd (1 -+ sd_tolerance)."""
    n = len(errors)
    if n < 80:
        return None, None, ["%s: only %d error components to test" % (what, n)]
    mean, sample_sd = sum(errors) / n, math.sqrt(sum(e * e for e in errors) / n)
    problems = []
    if not abs(mean) < 4 * sd / math.sqrt(n):
        problems.append("%s: mean centroid error %.3g m, expected 0" % (what, mean))
    if not (1 - sd_tolerance) * sd < sample_sd < (1 + sd_tolerance) * sd:
        problems.append("%s: centroid error SD %.3g m, expected %g" % (what, sample_sd, sd))
    return mean, sample_sd, problems


def check(condition, message):
    if not condition:
        fail(message)


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)
