#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Benchmark (not a test): CPU time the DEM ranks burn while rank 0 waits for the tracker.

Runs the lock-step sphere scene of check_camera.py on N ranks against camera_test_responder,
once answering at once and once holding every answer back by HOLD seconds, and reports the
extra CPU seconds per second of waiting (user + sys of all ranks, from getrusage of the
children). Ideally 0: waiting ranks should leave the cores to the tracker. Give --baseline
ANOTHER_LAUNCHER (e.g. built from an older commit) to measure both in the same run.

  bench_wait_cpu.py --launcher build/liggghts-plugin/sorter-liggghts \
      --responder build/tests/plugin/camera/camera_test_responder --work /tmp/bench \
      [--baseline OTHER_LAUNCHER] [--np 2] [--hold 0.4] [--repeat 3]
"""
import argparse
import os
import pathlib
import resource
import shutil
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import check_camera  # noqa: E402  (the scene)


def run(args, launcher, hold):
    folder = pathlib.Path(args.work) / f"hold_{hold}"
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    (folder / "in.scene").write_text(check_camera.sphere_scene("exchange", "mode lockstep timeout 60"))
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    responder = subprocess.Popen([args.responder, str(folder / "exchange"), str(folder / "responder.log"),
                                  "--hold", str(hold)])
    try:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        started = time.monotonic()
        subprocess.run([args.mpiexec, "-np", str(args.np), launcher, "-in", "in.scene", "-log", "none"],
                       cwd=folder, env=env, stdout=subprocess.DEVNULL, check=True)
        wall = time.monotonic() - started
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    finally:
        if responder.wait(timeout=30) != 0:
            sys.exit("responder failed")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--launcher", required=True)
    parser.add_argument("--responder", required=True)
    parser.add_argument("--mpiexec", default="mpirun")
    parser.add_argument("--work", required=True)
    parser.add_argument("--np", type=int, default=2)
    parser.add_argument("--hold", type=float, default=0.4)
    parser.add_argument("--baseline", help="another launcher to measure side by side")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    args.responder = os.path.abspath(args.responder)
    launchers = {"launcher": os.path.abspath(args.launcher)}
    if args.baseline:
        launchers["baseline"] = os.path.abspath(args.baseline)
    frames = check_camera.expected_frame_count()
    waiting = frames * args.hold
    for attempt in range(args.repeat):  # alternating, so that machine noise hits both alike
        for name, launcher in launchers.items():
            quick_cpu, quick_wall = run(args, launcher, 0.0)
            slow_cpu, slow_wall = run(args, launcher, args.hold)
            print(f"{name} ({args.np} ranks, {frames} frames): answered at once {quick_cpu:.2f} CPU s in "
                  f"{quick_wall:.2f} s; held {args.hold} s each {slow_cpu:.2f} CPU s in {slow_wall:.2f} s; "
                  f"extra CPU per second of waiting {(slow_cpu - quick_cpu) / waiting:.3f}")


if __name__ == "__main__":
    main()
