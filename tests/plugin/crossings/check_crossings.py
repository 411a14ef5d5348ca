#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene tests of fix sorter/crossings against independent values.

belt_spheres  spheres thrown off a conveyor (the example of the style): the crossing of x = 0.075 must follow from the
              recorded belt-end crossing by free flight, t = t0 + 0.075 / vx0 (within 1e-4 s)
free_flight   spinning clumps under gravity: the centre of mass moves on an exact parabola, so
              between the planes x = 0 and 0.03: dt = 0.03 / vx, vz2 - vz1 = -g dt,
              z2 - z1 = vz1 dt - g dt^2 / 2 (within 3e-9, the CSV's 9 decimals; the spheres'
              mean would miss by millimetres)
belt_clumps   clumps thrown off a conveyor: every body crosses both planes once; sorter/predict
              (ideal CV) predicts each at the belt end from its recorded crossing; sorter/separation
              has one row per clump (no sphere of a clump as a body of its own), all in accept,
              with the mass of its template (density x volume of the union of its spheres,
              evaluated here by the lens formula; LIGGGHTS integrates by Monte Carlo: 1 %)
bad_input     wrong arguments, or a scene without an atom map, stop with an error that names
              the style and the mistake
With --np 2 the scene also runs on one rank, and both CSV files must hold the same rows."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import scene_runner as sr  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "..", "..", "..", "liggghts-plugin", "examples", "crossings")
BELT = os.path.join(EXAMPLE, "belt.stl")
G = 9.81
# scene: directory, input, other files, number of bodies, planes
SCENES = {
    "belt_spheres": (EXAMPLE, "in.crossings", ("belt.stl",), 48, (0.0, 0.075)),
    "belt_clumps": (HERE, "in.belt_clumps", (BELT,), 12, (0.0, 0.075)),
    "free_flight": (HERE, "in.free_flight", (), 8, (0.0, 0.03)),
}


def crossings_by_body(rows, planes):
    bodies = {}
    for row in rows:
        sr.check(row["dim"] == "x" and row["plane"] in planes, "unexpected plane in row %s" % row)
        bodies.setdefault(int(row["id"]), {}).setdefault(row["plane"], []).append(row)
    return bodies


def check_each_body_crosses_once(bodies, count, planes):
    sr.check(len(bodies) == count, "%d bodies crossed, expected %d" % (len(bodies), count))
    for tag, by_plane in bodies.items():
        for plane in planes:
            hits = by_plane.get(plane, [])
            sr.check(len(hits) == 1 and hits[0]["direction"] == 1,
                     "body %d: %d crossings of x = %g, expected one in +x" % (tag, len(hits), plane))


def check_ballistic_from_belt_end(bodies):
    worst = 0.0
    for tag, by_plane in sorted(bodies.items()):
        end, bar = by_plane[0.0][0], by_plane[0.075][0]
        predicted = end["t"] + 0.075 / end["vx"]
        error = bar["t"] - predicted
        worst = max(worst, abs(error))
        sr.check(abs(error) < 1e-4, "body %d reaches x = 0.075 at %.9f s, free flight from the belt end "
                 "says %.9f s (error %.2e s)" % (tag, bar["t"], predicted, error))
    print("largest deviation from free flight off the belt end: %.3e s (limit 1e-4 s)" % worst)


def check_parabola(bodies):
    worst = 0.0
    for tag, by_plane in sorted(bodies.items()):
        a, b = by_plane[0.0][0], by_plane[0.03][0]
        tau = b["t"] - a["t"]
        errors = {
            "t": tau - 0.03 / a["vx"],
            "vx": b["vx"] - a["vx"],
            "vz": b["vz"] - (a["vz"] - G * tau),
            "y": b["y"] - (a["y"] + a["vy"] * tau),
            "z": b["z"] - (a["z"] + a["vz"] * tau - 0.5 * G * tau * tau),
        }
        for what, error in errors.items():
            worst = max(worst, abs(error))
            sr.check(abs(error) < 3e-9, "body %d: %s off the parabola by %.3e" % (tag, what, error))
    print("largest deviation from the parabola: %.3e (limit 3e-9)" % worst)


BAD_ARGUMENTS = (
    ("y", "expects at least one plane coordinate after the dimension"),
    ("w 0.0 file a.csv", "expects the dimension x, y or z, got 'w'"),
    ("x 0.0 file", "file expects a file name, got nothing"),
    ("x 0.0", "expects the keyword 'file FILE'"),
    ("x 0.0 file a.csv flush 0", "flush expects a number of steps >= 1"),
    ("x 0.0 file a.csv flush often", "flush expects an integer, got 'often'"),
    ("x 0.0 file a.csv reject_types 3", "reject_types: atom type '3' is not in 1..1"),
    ("x 0.0 file a.csv reject_types", "reject_types expects at least one atom type (integer), got nothing"),
    ("x 0.0 file a.csv colour 2", "unknown keyword 'colour'"),
    ("x 0.0 file no/such/dir/a.csv", "cannot write no/such/dir/a.csv: No such file or directory"),
)


def check_bad_input(args):
    sr.check_bad_arguments(args, HERE, "in.bad_arguments", "sorter/crossings", BAD_ARGUMENTS)
    _, screen = sr.run_scene(args, HERE, "in.no_atom_map", "no_atom_map", expect_failure=True)
    sr.check("ERROR: Fix sorter/crossings: needs an atom map" in screen, "a scene without an atom map was not refused")
    print("no atom map -> refused")


def lens_volume(r1, r2, d):
    """Volume of the intersection of two spheres of radii r1, r2 whose centres are d apart."""
    if d >= r1 + r2:
        return 0.0
    return math.pi * (r1 + r2 - d) ** 2 * (d * d + 2 * d * (r1 + r2) - 3 * (r1 - r2) ** 2) / (12 * d)


def union_volume(spheres):
    """Union of spheres (x, y, z, r) of which only neighbours overlap, and no three at once."""
    ball = sum(4.0 / 3.0 * math.pi * r ** 3 for *_, r in spheres)
    overlaps = 0.0
    for i in range(len(spheres)):
        for j in range(i + 1, len(spheres)):
            d = math.dist(spheres[i][:3], spheres[j][:3])
            overlaps += lens_volume(spheres[i][3], spheres[j][3], d)
    return ball - overlaps


# The templates of in.belt_clumps: atom type -> spheres (x, y, z, r); density 1000.
CLUMP_TEMPLATES = {
    1: [(0.0, 0.0, 0.0, 0.0015), (0.002, 0.0, 0.0, 0.0015), (0.0035, 0.0015, 0.0, 0.0015)],
    2: [(0.0, 0.0, 0.0, 0.0025), (0.003, 0.0, 0.0, 0.0012)],
}


def check_clump_records(run_dir, bodies):
    separation = sr.read_csv(os.path.join(run_dir, "separation.csv"))
    sr.check(sorted(int(r["id"]) for r in separation) == sorted(bodies) and all(r["clump"] == 1 for r in separation),
             "separation rows %s, expected one per clump %s" %
             ([(r["id"], r["clump"]) for r in separation], sorted(bodies)))
    for r in separation:
        expected = 1000.0 * union_volume(CLUMP_TEMPLATES[int(r["type"])])
        sr.check(abs(r["mass"] / expected - 1.0) < 0.01, "clump %d: mass %.6g, the template's is %.6g" %
                 (r["id"], r["mass"], expected))
        sr.check(r["compartment"] == "accept", "clump %d in %s, expected accept" % (r["id"], r["compartment"]))
    predictions = sr.read_csv(os.path.join(run_dir, "predictions.csv"))
    sr.check(sorted(int(p["id"]) for p in predictions) == sorted(bodies), "not one prediction per clump")
    for p in predictions:
        end = bodies[int(p["id"])][0.0][0]
        t_bar = end["t"] + 0.075 / end["vx"]
        sr.check(abs(p["t_bar"] - t_bar) < 2e-9 and abs(p["t_exit"] - end["t"]) < 1e-12,
                 "clump %d: predicted %.9f, ideal CV from its belt-end crossing %.9f" % (p["id"], p["t_bar"], t_bar))
    print("clumps: masses within 1 %% of the templates' (%s), all in accept, one ideal-CV prediction each" %
          ", ".join("type %d %.4g kg" % (t, 1000.0 * union_volume(s)) for t, s in CLUMP_TEMPLATES.items()))


def check_scene(args):
    scene_dir, input_name, files, count, planes = SCENES[args.scene]
    run_dir, _ = sr.run_scene(args, scene_dir, input_name, "np%d" % args.np, np=args.np, files=files)
    csv_path = os.path.join(run_dir, "crossings.csv")
    bodies = crossings_by_body(sr.read_csv(csv_path), planes)
    check_each_body_crosses_once(bodies, count, planes)
    if args.scene == "belt_spheres":
        check_ballistic_from_belt_end(bodies)
    if args.scene == "free_flight":
        check_parabola(bodies)
    outputs = ("crossings.csv",)
    if args.scene == "belt_clumps":
        check_clump_records(run_dir, bodies)
        outputs += ("predictions.csv", "separation.csv")
    if args.np > 1:
        sr.compare_with_serial(args, run_dir, outputs, lambda: sr.run_scene(
            args, scene_dir, input_name, "np1", np=1, files=files)[0])


if __name__ == "__main__":
    sr.run_scenes(__doc__, dict({name: check_scene for name in SCENES}, bad_input=check_bad_input))
