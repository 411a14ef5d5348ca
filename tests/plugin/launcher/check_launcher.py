#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Tests of the sorter-liggghts launcher against Debian's liggghts.

help         `sorter-liggghts -h` is `liggghts -h` with our fix styles added to the fix style list
             (and nothing else changed), with the same exit status; `--help` prints the same, exits
             with 0 and writes no file
options      -in, -var, -echo, -log and -screen act as in liggghts: same log and screen files
clear        a sorter style works again after `clear` (two passes through one script)
screen_none  `-screen none` and `-sc none` run fix insert/pack to the end, on one and two ranks, with
             nothing on the terminal and the whole log written (LIGGGHTS 3.8 alone crashes)
version      with a libliggghts of another version the launcher stops with one clear message"""
import glob
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import scene_runner as sr  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
PLUGIN_SOURCES = os.path.join(HERE, "..", "..", "..", "liggghts-plugin", "src")


def our_styles():
    """The style names declared by FixStyle(...) in the plugin's fix_sorter_*.h headers."""
    names = []
    for header in sorted(glob.glob(os.path.join(PLUGIN_SOURCES, "fix_sorter_*.h"))):
        with open(header) as f:
            names += re.findall(r"^FixStyle\(([^,]+),", f.read(), flags=re.M)
    sr.check("sorter/crossings" in names, "no FixStyle(sorter/crossings, ...) in %s" % PLUGIN_SOURCES)
    return names


def run(command, cwd, env=None):
    return subprocess.run(command, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          encoding="utf-8", errors="replace", timeout=120)


def fresh_dir(args, name):
    path = os.path.join(args.workdir, name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def fix_style_names(help_text):
    block = help_text.split("* Fix styles\n\n", 1)[1].split("\n\n", 1)[0]
    return block.split()


def test_help(args):
    work = fresh_dir(args, "help")
    ours = run([args.launcher, "-h"], work)
    native = run([args.liggghts, "-h"], work)
    sr.check(ours.returncode == native.returncode,
             "exit status %d, liggghts -h gives %d" % (ours.returncode, native.returncode))
    ours_names, native_names = fix_style_names(ours.stdout), fix_style_names(native.stdout)
    styles = our_styles()
    for style in styles:
        sr.check(style in ours_names, "%s missing from the fix styles of -h" % style)
    sr.check([n for n in ours_names if n not in styles] == native_names,
             "the native fix styles differ from liggghts -h")
    outside = lambda text: re.sub(r"\* Fix styles\n\n.*?\n\n", "", text, flags=re.S)
    sr.check(outside(ours.stdout) == outside(native.stdout), "-h differs from liggghts -h outside the fix styles")
    print("-h: %d native fix styles and %s, exit status %d as liggghts" %
          (len(native_names), ", ".join(styles), ours.returncode))
    quiet = fresh_dir(args, "help_long")
    long_help = run([args.launcher, "--help"], quiet)
    sr.check(long_help.returncode == 0, "--help exited with %d" % long_help.returncode)
    sr.check(long_help.stdout == ours.stdout, "--help prints other than -h:\n%s" % long_help.stdout)
    sr.check(os.listdir(quiet) == [], "--help wrote %s" % os.listdir(quiet))
    print("--help: the text of -h, exit status 0, no file written")


def test_options(args):
    outputs = {}
    for name, program in (("ours", args.launcher), ("native", args.liggghts)):
        work = fresh_dir(args, "options_" + name)
        shutil.copy(os.path.join(HERE, "in.options"), work)
        result = run([program, "-in", "in.options", "-var", "greeting", "hello", "-var", "count", "3",
                      "-echo", "screen", "-log", "my.log", "-screen", "my.screen"], work)
        sr.check(result.returncode == 0, "%s -in ... exited with %d:\n%s" % (program, result.returncode, result.stdout))
        sr.check(result.stdout == "", "%s wrote to the terminal despite -screen: %r" % (program, result.stdout))
        files = {}
        for f in ("my.log", "my.screen"):
            with open(os.path.join(work, f)) as handle:
                files[f] = handle.read()
        outputs[name] = files
    for f in ("my.log", "my.screen"):
        sr.check("greeting=hello count=3" in outputs["ours"][f], "%s lacks the printed -var values" % f)
        sr.check(outputs["ours"][f] == outputs["native"][f], "%s differs from liggghts':\n%s\n---\n%s" %
                 (f, outputs["ours"][f], outputs["native"][f]))
    sr.check('print           "greeting=${greeting}' in outputs["ours"]["my.screen"], "-echo screen did not echo")
    print("-in/-var/-echo/-log/-screen: log and screen files identical to liggghts'")


def test_clear(args):
    run_dir, screen = sr.run_scene(args, HERE, "in.clear", "clear", variables={"pass": ["1", "2"]})
    sr.check("Invalid fix style" not in screen, "a sorter style was unknown after clear")
    for p in (1, 2):
        rows = sr.read_csv(os.path.join(run_dir, "crossings_%d.csv" % p))
        # One sphere at x = -0.005 moving at 1 m/s crosses x = 0 at t = 0.005 s (inside the 10 ms run).
        sr.check(len(rows) == 1 and abs(rows[0]["t"] - 0.005) < 1e-9,
                 "pass %d: expected one crossing at t = 0.005 s, got %s" % (p, rows))
    print("clear: sorter/crossings recorded the same crossing before and after clear")


def test_screen_none(args):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    mpi = [args.mpiexec, "-np", "2"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
    for name, prefix, option in (("np1", [], "-screen"), ("np1_sc", [], "-sc"), ("np2", mpi, "-screen")):
        work = fresh_dir(args, "screen_none_" + name)
        shutil.copy(os.path.join(HERE, "in.insert_pack"), work)
        command = prefix + [args.launcher, "-in", "in.insert_pack", option, "none", "-log", "log.liggghts"]
        result = run(command, work, env=env)
        sr.check(result.returncode == 0, "%s exited with %d:\n%s" % (" ".join(command), result.returncode, result.stdout))
        sr.check(result.stdout == "", "%s wrote to the terminal: %r" % (" ".join(command), result.stdout))
        with open(os.path.join(work, "log.liggghts")) as f:
            log = f.read()
        sr.check("Loop time of" in log and log.endswith("\nend of input\n"),
                 "%s: the log is incomplete:\n%s" % (" ".join(command), log[-2000:]))
        print("%s: exit status 0, silent, the log complete" % " ".join(command[len(prefix):]))


def test_version(args):
    work = fresh_dir(args, "version")
    library = os.path.realpath(args.library)
    other = os.path.join(work, re.sub(r"\.so\.[0-9.]+$", ".so.3.7.0", os.path.basename(library)))
    shutil.copy(library, other)
    os.symlink(os.path.basename(other), os.path.join(work, "libliggghts.so.3"))
    env = dict(os.environ, LD_LIBRARY_PATH=work)
    result = run([args.launcher, "-log", "none"], work, env=env)
    sr.check(result.returncode != 0, "the launcher ran with a LIGGGHTS 3.7.0 library")
    message = result.stdout.strip()
    sr.check(re.search(r"built for LIGGGHTS 3\.8\.0 but runs with LIGGGHTS 3\.7\.0", message) is not None and
             "rebuild" in message and message.count("\n") == 0,
             "unclear message for a library of another version: %r" % message)
    print("another version: " + message)


def main():
    parser = sr.arguments(__doc__)
    parser.add_argument("--liggghts", default="/usr/bin/liggghts", help="Debian's liggghts, for comparison")
    parser.add_argument("--library", help="the libliggghts the launcher was linked with")
    tests = {"help": test_help, "options": test_options, "clear": test_clear, "screen_none": test_screen_none,
             "version": test_version}
    parser.add_argument("--test", choices=sorted(tests), required=True)
    args = parser.parse_args()
    tests[args.test](args)
    print("PASS")


if __name__ == "__main__":
    main()
