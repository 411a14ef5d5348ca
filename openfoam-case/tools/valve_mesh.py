#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Write system/blockMeshDict for one sorter valve and the air in front of it.

The case frame is the jet field's local frame (docs/jet-field-format.md), in mm:
x = a along the nozzle bar, y = b, z = s the jet axis; the origin is the centre
of the outlet group on the outlet plane (the face of the nozzle bar, z = 0).

Valve (all bores square, so that the mesh is a clean multi-block hex grid):
  inlet bore    6.6375 x 6.0 mm, z in [-14, -8]     (39.8 mm2, 3.1 x the outlet area)
  manifold     10.2375 x 6.0 mm, z in [-8, -4]      (feeds the four outlets)
  4 outlets       1.8 x 1.8 mm, z in [-4, 0]       (3.24 mm2 each, equivalent round d 2.03 mm)
                centres at x = +-1.40625, +-4.21875 mm (pitch 11.25/4 mm: the valve's
                11.25 mm of belt width), y = 0
  air          60 x 60 x 160 mm, z in [0, 160]     (the export box is 20 x 50 x 150 mm)

Every block is an axis-aligned box on one tensor-product set of break points, so each
cell is an axis-aligned box too; the export relies on that for exact overlap volumes.
"""
import argparse
import math
import sys

PITCH = 11.25 / 4.0          # outlet pitch [mm]
OUTLET = 1.8                 # outlet side [mm]
INLET_HALF_X = 1.5 * PITCH - OUTLET / 2   # inlet bore spans the gap between the outer outlets
MANIFOLD_HALF_X = 1.5 * PITCH + OUTLET / 2
HALF_Y_BORE = 3.0            # inlet bore and manifold half height [mm]
Z_INLET, Z_MANIFOLD, Z_OUTLET = -14.0, -8.0, -4.0
AIR = dict(x=30.0, y=30.0, z=160.0)

# Resolutions: cells across an outlet, and the far-field cell sizes [mm].
MESHES = {
    "coarse": dict(n_outlet=3, far_x=7.5, far_y=11.0, near_z=1.8, far_z=11.0),
    "quick": dict(n_outlet=4, far_x=6.0, far_y=9.0, near_z=1.4, far_z=9.0),
    "medium": dict(n_outlet=5, far_x=4.8, far_y=7.2, near_z=1.1, far_z=7.2),
    "fine": dict(n_outlet=6, far_x=4.0, far_y=6.0, near_z=0.9, far_z=6.0),
    "xfine": dict(n_outlet=8, far_x=3.0, far_y=4.4, near_z=0.7, far_z=4.5),
}


def graded(length, h_start, h_end):
    """Cells and blockMesh grading (last/first cell size) for a geometric spacing."""
    if abs(h_end - h_start) < 1e-9 * length:
        return max(1, round(length / h_start)), 1.0
    ratio = (length - h_start) / (length - h_end)
    n = max(1, round(1 + math.log(h_end / h_start) / math.log(ratio)))
    return n, h_end / h_start


def axis_intervals(mesh):
    """Per axis: list of (start, end, cells, grading), break points in increasing order."""
    h0 = OUTLET / mesh["n_outlet"]

    def uniform(x0, x1, h=h0):
        return (x0, x1) + graded(x1 - x0, h, h)

    def outward(x0, x1, h_far):   # fine at x0, coarse at x1
        return (x0, x1) + graded(x1 - x0, h0, h_far)

    def inward(x0, x1, h_far):    # coarse at x0, fine at x1
        n, g = graded(x1 - x0, h0, h_far)
        return (x0, x1, n, 1.0 / g)

    half = OUTLET / 2
    xs = [-MANIFOLD_HALF_X, -1.5 * PITCH + half, -0.5 * PITCH - half, -0.5 * PITCH + half,
          0.5 * PITCH - half, 0.5 * PITCH + half, 1.5 * PITCH - half, MANIFOLD_HALF_X]
    x = [inward(-AIR["x"], xs[0], mesh["far_x"])]
    x += [uniform(x0, x1) for x0, x1 in zip(xs[:-1], xs[1:])]
    x += [outward(xs[-1], AIR["x"], mesh["far_x"])]
    y = [inward(-AIR["y"], -HALF_Y_BORE, mesh["far_y"]), uniform(-HALF_Y_BORE, -half),
         uniform(-half, half), uniform(half, HALF_Y_BORE),
         outward(HALF_Y_BORE, AIR["y"], mesh["far_y"])]
    z = [(Z_INLET, Z_MANIFOLD) + graded(Z_MANIFOLD - Z_INLET, 2 * h0, 2 * h0),
         uniform(Z_MANIFOLD, Z_OUTLET, 1.5 * h0), uniform(Z_OUTLET, 0.0),
         (0.0, 20.0) + graded(20.0, h0, mesh["near_z"]),
         (20.0, AIR["z"]) + graded(AIR["z"] - 20.0, mesh["near_z"], mesh["far_z"])]
    return x, y, z


def is_fluid(xr, yr, zr):
    """Whether the block spanning the intervals xr, yr, zr (each (start, end)) is air."""
    xc, yc, zc = (sum(xr) / 2, sum(yr) / 2, sum(zr) / 2)
    if zc > 0:
        return True
    if zc > Z_OUTLET:
        offset = abs(xc) % PITCH   # outlet centres at +-PITCH/2, +-3 PITCH/2
        in_outlet = abs(offset - PITCH / 2) < OUTLET / 2 and abs(xc) < MANIFOLD_HALF_X
        return in_outlet and abs(yc) < OUTLET / 2
    if zc > Z_MANIFOLD:
        return abs(xc) < MANIFOLD_HALF_X and abs(yc) < HALF_Y_BORE
    return abs(xc) < INLET_HALF_X and abs(yc) < HALF_Y_BORE


def block_mesh_dict(mesh_name):
    x, y, z = axis_intervals(MESHES[mesh_name])
    px = [x[0][0]] + [iv[1] for iv in x]
    py = [y[0][0]] + [iv[1] for iv in y]
    pz = [z[0][0]] + [iv[1] for iv in z]
    nx, ny, nz = len(x), len(y), len(z)
    fluid = {(i, j, k) for i in range(nx) for j in range(ny) for k in range(nz)
             if is_fluid(x[i][:2], y[j][:2], z[k][:2])}

    vertex_index = {}

    def vid(i, j, k):
        return vertex_index.setdefault((i, j, k), len(vertex_index))

    blocks, cells = [], 0
    for (i, j, k) in sorted(fluid, key=lambda b: (b[2], b[1], b[0])):
        corners = [vid(i, j, k), vid(i + 1, j, k), vid(i + 1, j + 1, k), vid(i, j + 1, k),
                   vid(i, j, k + 1), vid(i + 1, j, k + 1), vid(i + 1, j + 1, k + 1), vid(i, j + 1, k + 1)]
        counts = (x[i][2], y[j][2], z[k][2])
        cells += counts[0] * counts[1] * counts[2]
        blocks.append("    hex (%s) (%d %d %d) simpleGrading (%.6g %.6g %.6g)"
                      % (" ".join(map(str, corners)), *counts, x[i][3], y[j][3], z[k][3]))

    patches = {"inlet": [], "farField": [], "nozzlePlate": [], "valveWalls": []}
    for (i, j, k) in sorted(fluid):
        for axis in range(3):
            for side in (0, 1):
                nb = [i, j, k]
                nb[axis] += 1 if side else -1
                if tuple(nb) in fluid:
                    continue
                lo = [i, j, k]
                lo[axis] += side
                others = [a for a in range(3) if a != axis]

                def corner(d0, d1):
                    c = list(lo)
                    c[others[0]] += d0
                    c[others[1]] += d1
                    return vid(*c)
                face = "(%d %d %d %d)" % (corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1))
                if axis == 2 and side == 0 and k == 0:
                    patches["inlet"].append(face)
                elif pz[k] >= 0.0 and axis == 2 and side == 0 and pz[k] == 0.0:
                    patches["nozzlePlate"].append(face)
                elif pz[k] >= 0.0:   # the air's other boundaries are the domain's sides
                    patches["farField"].append(face)
                else:
                    patches["valveWalls"].append(face)

    vertices = sorted(vertex_index.items(), key=lambda item: item[1])
    vertex_lines = ["    (%.6f %.6f %.6f)" % (px[i], py[j], pz[k]) for (i, j, k), _ in vertices]
    kinds = {"inlet": "patch", "farField": "patch", "nozzlePlate": "wall", "valveWalls": "wall"}
    patch_text = []
    for name, faces in patches.items():
        patch_text.append("    %s\n    {\n        type %s;\n        faces\n        (\n%s\n        );\n    }"
                          % (name, kinds[name], "\n".join("            " + f for f in faces)))
    header = r"""/*--------------------------------*- C++ -*----------------------------------*\
  Written by openfoam-case/tools/valve_mesh.py (mesh "%s", %d cells); do not edit.
\*---------------------------------------------------------------------------*/
FoamFile
{
    version     2.0;
    format      ascii;
    class       dictionary;
    object      blockMeshDict;
}

scale 0.001;
""" % (mesh_name, cells)
    text = (header + "\nvertices\n(\n" + "\n".join(vertex_lines) + "\n);\n\nblocks\n(\n"
            + "\n".join(blocks) + "\n);\n\nedges\n(\n);\n\nboundary\n(\n" + "\n".join(patch_text)
            + "\n);\n\nmergePatchPairs\n(\n);\n")
    return text, cells


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("mesh", choices=sorted(MESHES), help="resolution")
    parser.add_argument("-o", "--output", default="system/blockMeshDict")
    args = parser.parse_args()
    text, cells = block_mesh_dict(args.mesh)
    with open(args.output, "w") as out:
        out.write(text)
    print("valve_mesh.py: wrote %s (mesh %s, %d cells)" % (args.output, args.mesh, cells))


if __name__ == "__main__":
    sys.exit(main())
