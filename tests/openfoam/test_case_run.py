#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Run openfoam-case/ on one mesh in a scratch copy and compare its export with the
committed jet field.

  test_case_run.py --work DIR --mesh quick --np 2 --l2-tolerance 0.30 --axis-tolerance 0.10

Passes when Allrun succeeds (so the export found the case converged: residuals and
steady probes), the new field and the committed one both read as sorter-jet-field 1 on
the same grid, and the new field lies within the stated tolerances of the committed one:
relative L2 difference over the box, and the velocity of the cube on the jet axis 20 mm
in front of the valve (where particles meet the jet).
"""
import argparse
import os
import shutil
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
CASE = os.path.normpath(os.path.join(HERE, "..", "..", "openfoam-case"))
sys.path.insert(0, os.path.join(CASE, "tools"))
import jet_field_file  # noqa: E402

COMMITTED = os.path.join(CASE, "jet-field", "valve_1.2bar_2mm.jet")


def axis_velocity(field, s):
    """U_s at a = b = 0, distance s: the mean of the cubes whose closure holds the axis."""
    k = int(np.floor((s - field.origin[2]) / field.spacing))
    ranges = []
    for axis in (0, 1):
        x = -field.origin[axis] / field.spacing
        ranges.append(slice(int(round(x)) - 1, int(round(x)) + 1) if abs(x - round(x)) < 1e-9
                      else slice(int(np.floor(x)), int(np.floor(x)) + 1))
    return float(field.velocity[ranges[0], ranges[1], k, 2].mean())


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--work", required=True, help="scratch directory (replaced)")
    parser.add_argument("--mesh", default="quick")
    parser.add_argument("--np", default="1")
    parser.add_argument("--l2-tolerance", type=float, required=True)
    parser.add_argument("--axis-tolerance", type=float, required=True)
    args = parser.parse_args()

    work = os.path.abspath(args.work)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for item in ("0", "constant", "system", "tools", "Allrun", "Allclean"):
        source = os.path.join(CASE, item)
        if os.path.isdir(source):
            shutil.copytree(source, os.path.join(work, item), ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(source, work)
    start = time.time()
    result = subprocess.run(["./Allrun", "-mesh", args.mesh, "-np", args.np], cwd=work)
    wall = time.time() - start
    if result.returncode != 0:
        print("FAIL: Allrun -mesh %s -np %s exited with %d (logs in %s)" % (args.mesh, args.np, result.returncode, work))
        return 1
    name = "valve_1.2bar_2mm.jet" if args.mesh == "fine" else "valve_1.2bar_2mm_%s.jet" % args.mesh
    try:
        new = jet_field_file.read(os.path.join(work, "jet-field", name))
        committed = jet_field_file.read(COMMITTED)
        l2 = jet_field_file.relative_l2(new, committed)
    except jet_field_file.JetFieldError as err:
        print("FAIL: %s" % err)
        return 1
    u_new, u_ref = axis_velocity(new, 0.02), axis_velocity(committed, 0.02)
    axis_error = abs(u_new / u_ref - 1)
    print("Allrun -mesh %s -np %s: %.0f s wall; %d cubes kept (committed %d)"
          % (args.mesh, args.np, wall, new.listed.sum(), committed.listed.sum()))
    print("relative L2 difference to the committed field: %.4f (tolerance %.4f)" % (l2, args.l2_tolerance))
    print("axis velocity at 20 mm: %.2f m/s, committed %.2f m/s, relative difference %.4f (tolerance %.4f)"
          % (u_new, u_ref, axis_error, args.axis_tolerance))
    ok = l2 <= args.l2_tolerance and axis_error <= args.axis_tolerance
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
