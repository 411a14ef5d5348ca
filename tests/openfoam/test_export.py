#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Unit tests of openfoam-case/tools/export_jet_field.py on meshes made by blockMesh.

The expected cube averages come from the analytic field (a linear field's cube average is
its value at the cube centre) or from overlap lengths computed by hand, one axis at a
time, for a uniform mesh whose cells do not line up with the cubes.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(HERE, "..", "..", "openfoam-case", "tools")
EXPORT = os.path.join(TOOLS, "export_jet_field.py")
sys.path.insert(0, TOOLS)
import jet_field_file  # noqa: E402

FOAM_HEADER = """FoamFile
{
    version 2.0;
    format ascii;
    class %s;
    object %s;
}
"""
CONTROL_DICT = """application simpleFoam; startFrom startTime; startTime 0; stopAt endTime; endTime 1;
deltaT 1; writeControl timeStep; writeInterval 1; writeFormat ascii; writePrecision 17;
"""


def write_case(case, lower, upper, cells, time="1"):
    """A one-block box mesh [lower, upper] m with cells (nx, ny, nz), made by blockMesh."""
    os.makedirs(os.path.join(case, "system"))
    os.makedirs(os.path.join(case, "constant"))
    with open(os.path.join(case, "system", "controlDict"), "w") as out:
        out.write(FOAM_HEADER % ("dictionary", "controlDict") + CONTROL_DICT)
    (x0, y0, z0), (x1, y1, z1) = lower, upper
    corners = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
               (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    with open(os.path.join(case, "system", "blockMeshDict"), "w") as out:
        out.write(FOAM_HEADER % ("dictionary", "blockMeshDict"))
        out.write("scale 1;\nvertices (%s);\n" % " ".join("(%.17g %.17g %.17g)" % c for c in corners))
        out.write("blocks (hex (0 1 2 3 4 5 6 7) (%d %d %d) simpleGrading (1 1 1));\n" % tuple(cells))
        out.write("boundary (walls { type wall; faces ((0 3 2 1) (4 5 6 7) (0 1 5 4) (2 3 7 6) (0 4 7 3) (1 2 6 5)); });\n")
    env = dict(os.environ, WM_PROJECT_DIR=os.environ.get("WM_PROJECT_DIR", "/usr/share/openfoam"))
    subprocess.run(["blockMesh", "-case", case], check=True, stdout=subprocess.DEVNULL, env=env)
    os.makedirs(os.path.join(case, time))


def cell_edges(lower, upper, cells):
    return [np.linspace(lower[a], upper[a], cells[a] + 1) for a in range(3)]


def write_velocity(case, time, values):
    with open(os.path.join(case, time, "U"), "w") as out:
        out.write(FOAM_HEADER % ("volVectorField", "U"))
        out.write("dimensions [0 1 -1 0 0 0 0];\ninternalField nonuniform List<vector>\n%d\n(\n" % len(values))
        out.write("\n".join("(%.17g %.17g %.17g)" % tuple(v) for v in values))
        out.write("\n);\nboundaryField { walls { type noSlip; } }\n")


def write_history(case, iterations, residual, probe_values):
    """solverInfo and centreline probe files as simpleFoam's function objects write them."""
    info = os.path.join(case, "postProcessing", "solverInfo", "0")
    probes = os.path.join(case, "postProcessing", "centreline", "0")
    os.makedirs(info)
    os.makedirs(probes)
    with open(os.path.join(info, "solverInfo.dat"), "w") as out:
        out.write("# Solver information\n# Time U_solver Ux_initial Ux_final Ux_iters Uy_initial Uy_final Uy_iters "
                  "Uz_initial Uz_final Uz_iters U_converged p_solver p_initial p_final p_iters p_converged\n")
        for it in range(1, iterations + 1):
            out.write("%d smoothSolver %g 0 1 %g 0 1 %g 0 1 false GAMG %g 0 1 false\n"
                      % (it, residual, residual, residual, residual))
    with open(os.path.join(probes, "U"), "w") as out:
        out.write("# Probe 0 (0 0 0.01)\n#  Probe 0\n#  Time\n")
        for it in range(1, iterations + 1):
            out.write("%d (0 0 %.9g)\n" % (it, probe_values(it)))


def run_export(case, output, *options):
    return subprocess.run(["/usr/bin/python3", EXPORT, case, "-o", output, *options],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def cell_centres(edges):
    """Cell centres in blockMesh's order for one block: x fastest, then y, then z."""
    mids = [0.5 * (e[1:] + e[:-1]) for e in edges]
    z, y, x = np.meshgrid(mids[2], mids[1], mids[0], indexing="ij")
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()])


def overlap_lengths(edges, origin, spacing, count):
    """overlap[c, i]: length that cell interval c shares with cube interval i (by hand)."""
    out = np.zeros((len(edges) - 1, count))
    for c in range(len(edges) - 1):
        for i in range(count):
            lo, hi = max(edges[c], origin + i * spacing), min(edges[c + 1], origin + (i + 1) * spacing)
            out[c, i] = max(0.0, hi - lo)
    return out


class ExportTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="sorter-export-test-")
        self.case = os.path.join(self.dir, "case")
        self.output = os.path.join(self.dir, "field.jet")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def export_ok(self, *options):
        result = run_export(self.case, self.output, *options)
        self.assertEqual(result.returncode, 0, result.stderr)
        return jet_field_file.read(self.output)

    def test_linear_field_on_aligned_cells_gives_the_value_at_the_cube_centre(self):
        lower, upper, cells = (-0.01, -0.006, 0.0), (0.01, 0.006, 0.012), (20, 6, 12)   # 1 x 2 x 1 mm cells
        write_case(self.case, lower, upper, cells)

        def field(p):
            return np.column_stack([3.0 + 400.0 * p[:, 0], -250.0 * p[:, 1] + 800.0 * p[:, 2],
                                    120.0 + 9000.0 * p[:, 2] - 3000.0 * p[:, 0]])
        # The cell value of a linear field is its cell average, and so its value at the centre.
        write_velocity(self.case, "1", field(cell_centres(cell_edges(lower, upper, cells))))
        jet = self.export_ok("--no-convergence-check", "--trim-fraction", "0", "--origin", *map(str, lower),
                             "--size", "10", "6", "6", "--flux-planes")
        self.assertEqual(jet.listed.sum(), 360)
        centres = np.array([[lower[a] + (idx[a] + 0.5) * 0.002 for a in range(3)] for idx in np.ndindex(10, 6, 6)])
        expected = field(centres).reshape(10, 6, 6, 3)
        np.testing.assert_allclose(jet.velocity, expected, rtol=1e-5, atol=1e-9)   # the file keeps 6 digits

    def test_cells_that_straddle_cubes_contribute_by_overlap_volume(self):
        # 7 x 5 x 9 cells of 2.857 x 2.4 x 1.333 mm: no cell face on a cube face except the box's.
        lower, upper, cells = (-0.01, -0.006, 0.0), (0.01, 0.006, 0.012), (7, 5, 9)
        write_case(self.case, lower, upper, cells)
        values = np.random.default_rng(5).uniform(-50.0, 400.0, size=(7 * 5 * 9, 3))
        write_velocity(self.case, "1", values)
        jet = self.export_ok("--no-convergence-check", "--trim-fraction", "0", "--origin", *map(str, lower),
                             "--size", "10", "6", "6", "--flux-planes")
        edges = cell_edges(lower, upper, cells)
        lx, ly, lz = (overlap_lengths(edges[a], lower[a], 0.002, n) for a, n in zip(range(3), (10, 6, 6)))
        per_cell = values.reshape(9, 5, 7, 3)            # z, y, x (blockMesh order)
        expected = np.einsum("zyxc,xi,yj,zk->ijkc", per_cell, lx, ly, lz) / 0.002 ** 3
        np.testing.assert_allclose(jet.velocity, expected, rtol=2e-5, atol=1e-3)
        # The box's velocity integral is kept: sum over cubes = sum over cells of u V.
        np.testing.assert_allclose(jet.velocity.sum(axis=(0, 1, 2)) * 0.002 ** 3,
                                   (values * (20e-3 / 7 * 12e-3 / 5 * 12e-3 / 9)).sum(axis=0), rtol=1e-5)

    def test_trimming_keeps_cubes_at_or_above_the_fraction_of_their_layer_maximum(self):
        lower, upper, cells = (-0.01, -0.006, 0.0), (0.01, 0.006, 0.012), (10, 6, 6)    # one cell per cube
        write_case(self.case, lower, upper, cells)
        centres = cell_centres(cell_edges(lower, upper, cells))
        speed = 100.0 * np.exp(-(centres[:, 0] ** 2 + centres[:, 1] ** 2) / 0.004 ** 2)
        write_velocity(self.case, "1", np.column_stack([0 * speed, 0 * speed, speed]))
        jet = self.export_ok("--no-convergence-check", "--trim-fraction", "0.1", "--origin", *map(str, lower),
                             "--size", "10", "6", "6", "--flux-planes")
        expected = (speed >= 0.1 * speed.max()).reshape(6, 6, 10).transpose(2, 1, 0)
        np.testing.assert_array_equal(jet.listed, expected)
        self.assertTrue(0 < expected.sum() < expected.size)

    def test_converged_history_is_accepted_and_recorded(self):
        write_case(self.case, (-0.01, -0.006, 0.0), (0.01, 0.006, 0.012), (10, 6, 6), time="400")
        write_velocity(self.case, "400", np.tile([0.0, 0.0, 10.0], (360, 1)))
        write_history(self.case, 400, 2e-5, lambda it: 200.0 + 50.0 * np.exp(-it / 20.0))
        jet = self.export_ok("--origin", "-0.01", "-0.006", "0", "--size", "10", "6", "6", "--flux-planes")
        self.assertTrue(any("final initial residuals: U 2e-05, p 2e-05" in c for c in jet.comments), jet.comments)
        # The case by its directory's name, not this machine's path (the field is committed).
        self.assertIn("case: case", jet.comments)

    def assert_refused(self, message, *options):
        with open(self.output, "w") as out:
            out.write("earlier field\n")
        result = run_export(self.case, self.output, *options)
        self.assertEqual(result.returncode, 1)
        self.assertIn(message, result.stderr)
        self.assertIn("no jet field written", result.stderr)
        with open(self.output) as stream:
            self.assertEqual(stream.read(), "earlier field\n")   # nothing overwritten
        self.assertFalse(os.path.exists(self.output + ".partial"))

    def test_missing_time_directory_is_refused(self):
        write_case(self.case, (-0.01, -0.006, 0.0), (0.01, 0.006, 0.012), (10, 6, 6))
        os.rmdir(os.path.join(self.case, "1"))
        self.assert_refused("no time directory with a solution")
        self.assert_refused("time directory 250 does not exist", "--time", "250")

    def test_unconverged_residuals_are_refused(self):
        write_case(self.case, (-0.01, -0.006, 0.0), (0.01, 0.006, 0.012), (10, 6, 6), time="400")
        write_velocity(self.case, "400", np.tile([0.0, 0.0, 10.0], (360, 1)))
        write_history(self.case, 400, 3e-3, lambda it: 200.0)
        self.assert_refused("did not converge: final initial residual p 0.003 > 0.0001, U 0.003 > 0.0001")

    def test_drifting_probes_are_refused(self):
        write_case(self.case, (-0.01, -0.006, 0.0), (0.01, 0.006, 0.012), (10, 6, 6), time="400")
        write_velocity(self.case, "400", np.tile([0.0, 0.0, 10.0], (360, 1)))
        write_history(self.case, 400, 1e-6, lambda it: 200.0 + 0.1 * it)   # still rising 10 % per 100 iterations
        self.assert_refused("the centreline velocity changed by")

    def test_box_outside_the_mesh_is_refused(self):
        write_case(self.case, (-0.01, -0.006, 0.0), (0.01, 0.006, 0.012), (10, 6, 6))
        write_velocity(self.case, "1", np.zeros((360, 3)))
        self.assert_refused("is not inside the mesh", "--no-convergence-check", "--origin", "-0.01", "-0.006", "0",
                            "--size", "10", "6", "7")

    def test_nan_in_the_solution_is_refused(self):
        write_case(self.case, (-0.01, -0.006, 0.0), (0.01, 0.006, 0.012), (10, 6, 6))
        values = np.zeros((360, 3))
        write_velocity(self.case, "1", values)
        path = os.path.join(self.case, "1", "U")
        with open(path) as stream:
            text = stream.read().replace("(0 0 0)", "(0 nan 0)", 1)
        with open(path, "w") as out:
            out.write(text)
        self.assert_refused("NaN or Inf", "--no-convergence-check")


if __name__ == "__main__":
    unittest.main(verbosity=2)
