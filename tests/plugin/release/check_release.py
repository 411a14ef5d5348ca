#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene tests of fix sorter/departures and fix sorter/release (their example: a belt stage and a
flight stage of the same clumps).

stages     every body that passed x = 0.01 in the belt stage is released once in the flight stage,
           at its departure step; its crossing of x = 0.075 there is the belt stage's (time,
           position, velocity within 1e-9), and so is every sphere of it in the dumps after its
           release (within 1e-9 m): it entered in its recorded orientation and spin (the bodies
           leave the belt spinning at tens of rad/s in random orientations, so a wrong orientation or
           spin would move spheres by millimetres). With --np 2: the same files as on one rank.
bad_input  wrong arguments and records stop with an error that names the style, file and line"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import scene_runner as sr  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "..", "..", "..", "liggghts-plugin", "examples", "release")
OUTPUTS = ("departures.csv", "belt-crossings.csv", "flight-crossings.csv", "release.csv")
TOLERANCE = 1e-9


def read_dump(path):
    """{step: {body: [(x, y, z) of its spheres in atom-id order]}} of a custom dump id mol type x y z."""
    frames, step = {}, None
    with open(path) as f:
        lines = iter(f.read().splitlines())
    for line in lines:
        if line.startswith("ITEM: TIMESTEP"):
            step = int(next(lines))
            frames[step] = {}
        elif line.startswith("ITEM: ATOMS"):
            continue
        elif line.startswith("ITEM:"):
            continue
        elif step is not None and len(line.split()) == 6:
            atom, body, _, x, y, z = line.split()
            frames[step].setdefault(int(body), []).append((int(atom), float(x), float(y), float(z)))
    return {s: {b: [p[1:] for p in sorted(spheres)] for b, spheres in bodies.items()} for s, bodies in frames.items()}


def check_stages(run_dir):
    departures = {int(r["id"]): r for r in sr.read_csv(os.path.join(run_dir, "departures.csv"))}
    released = sr.read_csv(os.path.join(run_dir, "release.csv"))
    source = {int(r["id"]): int(r["source_id"]) for r in released}
    sr.check(len(departures) >= 10, "only %d bodies departed: the scene changed" % len(departures))
    sr.check(sorted(source.values()) == sorted(departures), "released %s, departed %s" %
             (sorted(source.values()), sorted(departures)))
    for r in released:
        sr.check(r["step"] == departures[int(r["source_id"])]["step"], "body %d released at step %d, departed at %d" %
                 (r["source_id"], r["step"], departures[int(r["source_id"])]["step"]))
    spin = max(math.sqrt(d["omegax"] ** 2 + d["omegay"] ** 2 + d["omegaz"] ** 2) for d in departures.values())
    turned = max(1.0 - abs(d["quatw"]) for d in departures.values())
    sr.check(spin > 10.0 and turned > 0.1, "the bodies depart without spin (%.1f rad/s) or turned (%.2f)" %
             (spin, turned))

    belt = {int(r["id"]): r for r in sr.read_csv(os.path.join(run_dir, "belt-crossings.csv")) if r["direction"] == 1}
    flight = {int(r["id"]): r for r in sr.read_csv(os.path.join(run_dir, "flight-crossings.csv"))
              if r["direction"] == 1}
    sr.check(sorted(source[b] for b in flight) == sorted(belt), "the stages' bodies crossing x = 0.075 differ")
    worst = 0.0
    for body, f in flight.items():
        b = belt[source[body]]
        for column in ("t", "x", "y", "z", "vx", "vy", "vz"):
            worst = max(worst, abs(f[column] - b[column]))
            sr.check(abs(f[column] - b[column]) <= TOLERANCE, "body %d at x = 0.075: %s %.12g in the flight stage, "
                     "%.12g in the belt stage" % (source[body], column, f[column], b[column]))

    belt_dump = read_dump(os.path.join(run_dir, "belt-spheres.dump"))
    flight_dump = read_dump(os.path.join(run_dir, "flight-spheres.dump"))
    compared = 0
    for step, bodies in flight_dump.items():
        for body, spheres in bodies.items():
            original = belt_dump[step][source[body]]
            sr.check(len(original) == len(spheres), "body %d: %d spheres, %d in the belt stage" %
                     (source[body], len(spheres), len(original)))
            for p, q in zip(spheres, original):
                distance = math.dist(p, q)
                worst = max(worst, distance)
                sr.check(distance <= TOLERANCE, "body %d at step %d: a sphere %.3e m from where it is in the belt "
                         "stage" % (source[body], step, distance))
            compared += 1
    sr.check(compared >= 20, "only %d body snapshots to compare" % compared)
    print("%d bodies released; %d snapshots of their spheres and every crossing of x = 0.075 agree within %.1e"
          " (largest difference %.1e); fastest spin at departure %.1f rad/s" %
          (len(source), compared, TOLERANCE, worst, spin))


def check_example(args):
    run_dir, _ = sr.run_scene(args, EXAMPLE, "in.release", "np%d" % args.np, np=args.np, files=("belt.stl",))
    check_stages(run_dir)
    if args.np > 1:
        sr.compare_with_serial(args, run_dir, OUTPUTS, lambda: sr.run_scene(
            args, EXAMPLE, "in.release", "np1", files=("belt.stl",))[0])


GOOD = ("id,step,t,clump_type,type,color,mass,x,y,z,vx,vy,vz,omegax,omegay,omegaz,angmomx,angmomy,angmomz,"
        "quatw,quati,quatj,quatk\n")
ROW = "%d,%d,%s,1,2,1,7.1488329999999986e-05,0.01,0,0,1,0,0,0,0,0,0,0,0,1,0,0,0\n"
RECORDS = {
    "good.csv": GOOD + ROW % (1, 100, "0.001"),
    "header.csv": "id,step,t\n" + ROW % (1, 100, "0.001"),
    "short.csv": GOOD + "1,100,0.001,1,2\n",
    "nan.csv": GOOD + (ROW % (1, 100, "0.001")).replace(",0.01,", ",nan,"),
    "order.csv": GOOD + ROW % (1, 100, "0.001") + ROW % (2, 90, "0.0009"),
    "clock.csv": GOOD + ROW % (1, 100, "0.001") + ROW % (2, 200, "0.003"),
    "type.csv": GOOD + (ROW % (1, 100, "0.001")).replace(",1,2,1,7.14", ",7,2,1,7.14"),
    "empty.csv": GOOD,
    "outside.csv": GOOD + (ROW % (1, 100, "0.001")).replace(",0.01,0,0,1,", ",0.2,0,0,1,"),
}
BAD = (
    ({}, "", "expects the keyword 'file FILE'"),
    ({}, "file missing.csv", "missing.csv: cannot read (No such file or directory)"),
    ({}, "file header.csv", "header.csv:1: expected the header of fix sorter/departures"),
    ({}, "file short.csv", "short.csv:2: 5 fields, expected 23"),
    ({}, "file nan.csv", "nan.csv:2: column 8: expected a finite number, got 'nan'"),
    ({}, "file order.csv", "order.csv:3: step 90 comes after step 100: expected rows in step order"),
    ({}, "file clock.csv", "body 2 departed at step 200, t = 0.003000 s, which is t = 0.002000 s"),
    ({}, "file empty.csv", "empty.csv: no departure in the record"),
    ({}, "file good.csv speed 3", "unknown keyword 'speed'"),
    ({}, "file outside.csv", "1 of the 1 bodies that departed at step 100 lie in no subdomain of this run"),
    ({"run": 1}, "file good.csv", "must be defined before the first run"),
    ({"bodies": 0}, "file good.csv", "releases multi-sphere bodies; define fix multisphere"),
    ({}, "file type.csv", "body 1 is of clump type 7, and no particletemplate/multisphere of this run has that type"),
)
BAD_DEPARTURES = (
    ({}, "file d.csv", "expects the plane 'x X', got 'file'"),
    ({}, "x 0.01", "expects the keyword 'file FILE'"),
    ({}, "x fast file d.csv", "x (the departure plane) expects a number, got 'fast'"),
    ({"bodies": 0}, "x 0.01 file d.csv", "records multi-sphere bodies; this scene has no fix multisphere"),
)


def check_bad_input(args):
    files = sr.write_files(os.path.join(args.workdir, "records"), RECORDS)
    for style, cases in (("sorter/release", BAD), ("sorter/departures", BAD_DEPARTURES)):
        for variables, arguments, expected in cases:
            sr.check_bad_arguments(args, HERE, "in.bad_arguments", style, [(arguments, expected)], files=files,
                                   variables=dict(variables, style=style))


if __name__ == "__main__":
    sr.run_scenes(__doc__, {"stages": check_example, "bad_input": check_bad_input})
