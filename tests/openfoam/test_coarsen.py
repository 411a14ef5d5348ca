#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Unit tests of openfoam-case/tools/coarsen_jet_field.py against means computed by hand."""
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(HERE, "..", "..", "openfoam-case", "tools")
COARSEN = os.path.join(TOOLS, "coarsen_jet_field.py")
sys.path.insert(0, TOOLS)
import jet_field_file  # noqa: E402


def write_fine(path, size, velocity_of, skip=()):
    """A 1 mm field at origin (0, 0, 0) with u = velocity_of(i, j, k), cubes in `skip` left out."""
    cells = [(i, j, k) for k in range(size[2]) for j in range(size[1]) for i in range(size[0]) if (i, j, k) not in skip]
    lines = ["format sorter-jet-field 1", "spacing 0.001", "origin 0 0 0", "size %d %d %d" % size, "cells %d" % len(cells)]
    lines += ["%d %d %d %.9g %.9g %.9g" % ((i, j, k) + tuple(velocity_of(i, j, k))) for i, j, k in cells]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def run(*args):
    return subprocess.run(["/usr/bin/python3", COARSEN, *args], capture_output=True, text=True)


class Coarsen(unittest.TestCase):
    def test_a_linear_field_gives_its_value_at_each_coarse_centre(self):
        with tempfile.TemporaryDirectory() as tmp:
            fine, coarse = os.path.join(tmp, "fine.jet"), os.path.join(tmp, "coarse.jet")
            # u = (1 + i, 2 j, 10 + k): on a coarse cube of 2 fine ones from I = 2 c, the mean of i is 2 c + 0.5.
            write_fine(fine, (4, 6, 5), lambda i, j, k: (1 + i, 2 * j, 10 + k))
            r = run(fine, "--factor", "2", "-o", coarse, "--trim-fraction", "0")
            self.assertEqual(r.returncode, 0, r.stderr)
            field = jet_field_file.read(coarse)
            self.assertAlmostEqual(field.spacing, 0.002)
            self.assertEqual(field.size, (2, 3, 2))  # the fifth fine layer in s fills no coarse cube: dropped
            for (a, b, c) in np.ndindex(field.size):
                expected = (1 + 2 * a + 0.5, 2 * (2 * b + 0.5), 10 + 2 * c + 0.5)
                np.testing.assert_allclose(field.velocity[a, b, c], expected, rtol=1e-6)

    def test_trimmed_fine_cubes_count_as_air_and_the_coarse_field_is_trimmed_again(self):
        with tempfile.TemporaryDirectory() as tmp:
            fine, coarse = os.path.join(tmp, "fine.jet"), os.path.join(tmp, "coarse.jet")
            # A jet of 8 m/s in the cube block (0..1, 0..1, 0..1), one of its 8 fine cubes trimmed away;
            # elsewhere 0.1 m/s, below 5 % of the layer's largest coarse mean (7 m/s).
            def u(i, j, k):
                return (0.0, 0.0, 8.0 if i < 2 and j < 2 and k < 2 else 0.1)
            write_fine(fine, (4, 4, 2), u, skip={(1, 1, 1)})
            r = run(fine, "--factor", "2", "-o", coarse)
            self.assertEqual(r.returncode, 0, r.stderr)
            field = jet_field_file.read(coarse)
            self.assertAlmostEqual(field.velocity[0, 0, 0, 2], 7.0)  # (7 x 8 + 0) / 8
            self.assertTrue(field.listed[0, 0, 0])
            self.assertEqual(int(field.listed.sum()), 1)  # the 0.1 m/s cubes trimmed (0.1 < 0.05 x 7)

    def test_bad_input_is_refused_with_the_reason(self):
        with tempfile.TemporaryDirectory() as tmp:
            fine = os.path.join(tmp, "fine.jet")
            write_fine(fine, (1, 4, 4), lambda i, j, k: (0, 0, 1))
            r = run(fine, "--factor", "2", "-o", os.path.join(tmp, "c.jet"))
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("holds no coarse cube", r.stderr)
            self.assertNotEqual(run(fine, "--factor", "1", "-o", "x").returncode, 0)
            r = run(os.path.join(tmp, "missing.jet"), "--factor", "2", "-o", "x")
            self.assertIn("cannot read", r.stderr)


if __name__ == "__main__":
    unittest.main()
