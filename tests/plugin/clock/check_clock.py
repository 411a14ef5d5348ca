#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene tests of fix sorter/clock (its example: spheres in free fall, written to a restart
file and read back after `clear`).

restart    the time after read_restart is the time before it, 1000 x 1e-5 s + 1000 x 2e-5 s
           = 0.03 s (not the step times the time step, 0.04 s, nor LIGGGHTS' 0); 1000 more
           steps of 2e-5 s end at 0.05 s, where every sphere is where free fall from rest puts
           it: z = z0 - g t^2 / 2 with z0 one of the start lattice's layers (0.05, 0.07 m),
           vz = -g t; on one rank and on two.
bad_input  extra arguments stop with an error that names the style and the mistake"""
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
import scene_runner as sr  # noqa: E402

EXAMPLE = os.path.join(HERE, "..", "..", "..", "liggghts-plugin", "examples", "clock")
G, LAYERS = 9.81, (0.05, 0.07)


def check_restart(run_dir, screen):
    stamps = {when: (int(step), float(t)) for when, step, t in
              re.findall(r"sorter/clock example: (before the restart|after the restart|at the end): step (\d+), t = (\S+) s",
                         screen)}
    sr.check(len(stamps) == 3, "expected the example's three time stamps, got %s" % stamps)
    for when, (step, t) in (("before the restart", (2000, 0.03)), ("after the restart", (2000, 0.03)),
                            ("at the end", (3000, 0.05))):
        sr.check(stamps[when][0] == step and abs(stamps[when][1] - t) < 1e-12,
                 "%s: step %d, t = %.17g s; expected step %d, t = %g s" % (when, stamps[when][0], stamps[when][1], step, t))
    with open(os.path.join(run_dir, "final.dump")) as f:
        rows = [line.split() for line in f.read().split("ITEM: ATOMS id z vz")[1].strip().splitlines()]
    t = 0.05
    sr.check(len(rows) == 16, "expected 16 spheres, found %d" % len(rows))
    for sphere, z, vz in ((int(a), float(b), float(c)) for a, b, c in rows):
        z0 = z + 0.5 * G * t * t
        sr.check(min(abs(z0 - layer) for layer in LAYERS) < 1e-7 and abs(vz + G * t) < 1e-7,
                 "sphere %d: z = %g m, vz = %g m/s; free fall from a layer at rest gives z0 - %g m, %g m/s"
                 % (sphere, z, vz, 0.5 * G * t * t, -G * t))
    print("t = 0.03 s across the restart, 0.05 s at the end; 16 spheres in free fall to 1e-7")


def check_bad_input(args):
    sr.check_bad_arguments(args, os.path.join(HERE, "..", "predict"), "in.bad_arguments", "sorter/clock",
                           (("extra", "unknown keyword 'extra'"),), variables={"style": "sorter/clock"})


def check_example(args):
    # Atom IDs follow the ranks' share of the lattice, so runs on 1 and 2 ranks are compared
    # with free fall, not with each other.
    check_restart(*sr.run_scene(args, EXAMPLE, "in.clock", "np%d" % args.np, np=args.np))


if __name__ == "__main__":
    sr.run_scenes(__doc__, {"restart": check_example, "bad_input": check_bad_input})
