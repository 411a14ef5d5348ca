#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene tests of fix sorter/separation (its example: a small sort with sorter/predict and
sorter/nozzlebar, in an analytic jet field of four Gaussian round jets at 60 m/s).

sorting    every sphere has one row with its colour (red = type 2), its mass (rho pi d^3 / 6),
           the compartment given by the side of the splitter plane x = 0.157 on which it fell
           through z = -0.08, and whether a valve was opened for it; the red spheres are ejected
           into the reject compartment, the blue ones land in accept; the crossing columns equal
           the ground-truth record of sorter/crossings; the nozzle bar received every opening the
           predictor scheduled (one per red sphere) and none late (thermo f_predict[2], f_jet[3],
           f_jet[4]). With --np 2: the same files as on one rank.
bad_input  wrong arguments stop with an error that names the style and the mistake"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(HERE, "..", "nozzlebar"))
import jet_fields  # noqa: E402
import scene_runner as sr  # noqa: E402

EXAMPLE = os.path.join(HERE, "..", "..", "..", "liggghts-plugin", "examples", "separation")
SPLITTER_X, CATCH_Z, DIAMETER, DENSITY, BODIES = 0.157, -0.08, 0.004, 1000.0, 48
OUTPUTS = ("separation.csv", "predictions.csv", "crossings.csv")


def run_sort(args, name, np):
    field = os.path.join(args.workdir, "round_jet_60.jet")
    if not os.path.exists(field):
        os.makedirs(args.workdir, exist_ok=True)
        jet_fields.round_jet(field, exit_speed=60.0)
    run_dir, _ = sr.run_scene(args, EXAMPLE, "in.separation", name, np=np, files=("belt.stl", field),
                              variables={"field": os.path.basename(field), "splitter_x": SPLITTER_X})
    return run_dir


# The example's thermo_style (LIGGGHTS shortens the names in the log's header line).
THERMO_COLUMNS = ("step", "atoms", "f_predict[1]", "f_predict[2]", "f_jet[3]", "f_jet[4]")


def last_thermo(run_dir):
    """The last thermo row of the run as {column: value}."""
    with open(os.path.join(run_dir, "log.liggghts"), errors="replace") as f:
        lines = f.read().splitlines()
    header = max(i for i, line in enumerate(lines) if line.split()[:2] == ["Step", "Atoms"])
    rows = []
    for line in lines[header + 1:]:
        if line.startswith("Loop time"):
            break
        rows.append(line.split())
    sr.check(len(rows[-1]) == len(THERMO_COLUMNS), "unexpected thermo row %s" % rows[-1])
    return dict(zip(THERMO_COLUMNS, map(float, rows[-1])))


def check_sort(run_dir):
    rows = sr.read_csv(os.path.join(run_dir, "separation.csv"))
    truth = sr.read_csv(os.path.join(run_dir, "crossings.csv"))
    predictions = {int(p["id"]): p for p in sr.read_csv(os.path.join(run_dir, "predictions.csv"))}
    sr.check(len(rows) == BODIES and len({r["id"] for r in rows}) == BODIES,
             "%d rows for %d spheres" % (len(rows), BODIES))
    mass = DENSITY * math.pi * DIAMETER ** 3 / 6.0
    reds = sum(1 for r in rows if r["type"] == 2)
    thermo = last_thermo(run_dir)
    sr.check(thermo["f_predict[2]"] == reds and thermo["f_jet[3]"] == reds and thermo["f_jet[4]"] == 0,
             "openings: %d red spheres, predictor scheduled %g, nozzle bar received %g, %g late" %
             (reds, thermo["f_predict[2]"], thermo["f_jet[3]"], thermo["f_jet[4]"]))
    counts = {}
    for r in rows:
        body = int(r["id"])
        what = "sphere %d" % body
        red = r["type"] == 2
        sr.check(r["color"] == (1 if red else 0), what + ": colour class %s for type %d" % (r["color"], r["type"]))
        sr.check(abs(r["mass"] - mass) < 1e-11 * mass, what + ": mass %.9g, expected %.9g" % (r["mass"], mass))
        sr.check(r["compartment"] in ("accept", "reject"), what + ": ended in '%s'" % r["compartment"])
        sr.check((r["compartment"] == "reject") == (r["x_catch"] > SPLITTER_X),
                 what + ": compartment %s but fell through z = %g at x = %.6f" % (r["compartment"], CATCH_Z, r["x_catch"]))
        sr.check(r["ejected"] == predictions[body]["scheduled"], what + ": ejected differs from the prediction record")
        sr.check(r["ejected"] == (1 if red else 0), what + ": ejected %d" % r["ejected"])
        sr.check(r["compartment"] == ("reject" if red else "accept"), what + ": %s sphere in %s" %
                 ("red" if red else "blue", r["compartment"]))
        for plane, t, y in ((0.0, "t_belt_end", "y_belt_end"), (0.075, "t_bar", "y_bar")):
            c = next(c for c in truth if c["id"] == body and c["plane"] == plane and c["direction"] == 1)
            sr.check(abs(r[t] - c["t"]) < 1e-12 and abs(r[y] - c["y"]) < 1e-12,
                     what + ": %s/%s differ from sorter/crossings" % (t, y))
        counts[(red, r["compartment"])] = counts.get((red, r["compartment"]), 0) + 1
    print("openings scheduled %d = received by the bar %d, late %d" %
          (thermo["f_predict[2]"], thermo["f_jet[3]"], thermo["f_jet[4]"]))
    print("red in reject %d, blue in accept %d; landing x: blue up to %.4f m, red from %.4f m (splitter %.3f m)" % (
        counts.get((True, "reject"), 0), counts.get((False, "accept"), 0),
        max(r["x_catch"] for r in rows if r["type"] == 1), min(r["x_catch"] for r in rows if r["type"] == 2),
        SPLITTER_X))


BAD_ARGUMENTS = (
    ("splitter 0.15 0 0 1 0 0 catch_z -0.08", "expects the keyword 'file FILE'"),
    ("file s.csv catch_z -0.08", "expects the keyword 'splitter PX PY PZ NX NY NZ'"),
    ("file s.csv splitter 0.15 0 0 1 0 0", "expects the keyword 'catch_z Z'"),
    ("file s.csv splitter 0.15 0 0 0 0 0 catch_z -0.08", "splitter expects a normal NX NY NZ of non-zero length"),
    ("file s.csv splitter 0.15 0 0 1 0 catch_z -0.08", "splitter (the normal NX NY NZ towards the reject side) "
                                                       "expects a number, got 'catch_z'"),
    ("file s.csv splitter 0.15 0 0 1 0 0 catch_z low", "catch_z expects a number, got 'low'"),
    ("file s.csv splitter 0.15 0 0 1 0 0 catch_z -0.08 predict gravity",
     "predict gravity is not the ID of a sorter/predict fix"),
    ("file s.csv splitter 0.15 0 0 1 0 0 catch_z -0.08 compartments 2", "unknown keyword 'compartments'"),
    ("file no/such/dir/s.csv splitter 0.15 0 0 1 0 0 catch_z -0.08",
     "cannot write no/such/dir/s.csv: No such file or directory"),
)


def check_bad_input(args):
    sr.check_bad_arguments(args, os.path.join(HERE, "..", "predict"), "in.bad_arguments", "sorter/separation",
                           BAD_ARGUMENTS, variables={"style": "sorter/separation"})


def check_sorting(args):
    run_dir = run_sort(args, "np%d" % args.np, args.np)
    check_sort(run_dir)
    if args.np > 1:
        sr.compare_with_serial(args, run_dir, OUTPUTS, lambda: run_sort(args, "np1", 1))


if __name__ == "__main__":
    sr.run_scenes(__doc__, {"sorting": check_sorting, "bad_input": check_bad_input})
