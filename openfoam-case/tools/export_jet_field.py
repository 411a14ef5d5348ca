#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Average a converged valve-jet solution onto cubes and write the DEM jet field file.

Reads an OpenFOAM case whose frame is the jet field's local frame (x = a along the
nozzle bar, y = b, z = s the jet axis, origin at the centre of the outlet group on the
outlet plane), as openfoam-case/ makes it. Each mesh cell contributes to every cube it
overlaps with the overlap volume as weight, so no cube inside the air is left empty and
the box's velocity integral is kept exactly. The box is then trimmed to the jet contour:
a cube is kept where |U| >= trim-fraction x the largest |U| of its s-layer. The result
is written in the format sorter-jet-field 1 (docs/jet-field-format.md).

Before anything is written the export checks that the case converged (final initial
residuals and steady centreline probes, see --max-residual and --probe-tolerance), that
the time directory exists and that the box lies in the air. Any failure stops it with a
message naming the file and what was expected; the output file is then not touched.
"""
import argparse
import datetime
import math
import os
import re
import sys

import numpy as np

FORMAT_MAGIC = "format sorter-jet-field 1"
DEFAULT_MAX_RESIDUAL = {"p": 1e-4, "U": 1e-4, "k": 1e-4, "epsilon": 1e-4}


class ExportError(Exception):
    """A problem with the input case; the message names the file and what was expected."""


# ---------------------------------------------------------------------------------------
# Reading OpenFOAM ASCII files
# ---------------------------------------------------------------------------------------

def _read_text(path):
    try:
        with open(path) as stream:
            return stream.read()
    except OSError as err:
        raise ExportError("%s: cannot read (%s)" % (path, err.strerror)) from None


def _strip_header(text):
    """The file body after the FoamFile dictionary, with C++ comments removed."""
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    match = re.search(r"FoamFile\s*\{[^}]*\}", text)
    return text[match.end():] if match else text


def _list_body(text, path, start=0):
    """Count and the text between the parentheses of the first 'N ( ... )' list from start."""
    match = re.compile(r"(\d+)\s*\(").search(text, start)
    if not match:
        raise ExportError("%s: expected an ASCII list 'N ( ... )' (binary files are not read; "
                          "set writeFormat ascii)" % path)
    count, depth, pos = int(match.group(1)), 1, match.end()
    # Lists of vectors or faces nest one level; find the closing parenthesis of the list.
    while depth and pos < len(text):
        nxt = re.compile(r"[()]").search(text, pos)
        if not nxt:
            break
        depth += 1 if nxt.group() == "(" else -1
        pos = nxt.end()
    if depth:
        raise ExportError("%s: list of %d entries is not closed" % (path, count))
    return count, text[match.end():pos - 1]


def _numbers(body, path, dtype=float):
    try:
        return np.array(body.replace("(", " ").replace(")", " ").split(), dtype=dtype)
    except ValueError:
        raise ExportError("%s: list holds something that is not a number" % path) from None


def read_points(path):
    count, body = _list_body(_strip_header(_read_text(path)), path)
    values = _numbers(body, path)
    if values.size != 3 * count:
        raise ExportError("%s: expected %d points of 3 coordinates" % (path, count))
    return values.reshape(count, 3)


def read_label_list(path):
    count, body = _list_body(_strip_header(_read_text(path)), path)
    values = _numbers(body, path, dtype=np.int64)
    if values.size != count:
        raise ExportError("%s: expected %d labels, found %d" % (path, count, values.size))
    return values


def read_quad_faces(path):
    count, body = _list_body(_strip_header(_read_text(path)), path)
    values = _numbers(body, path, dtype=np.int64)
    if values.size != 5 * count or np.any(values[0::5] != 4):
        raise ExportError("%s: expected %d quadrilateral faces '4(a b c d)'; the export needs "
                          "the axis-aligned hexahedral mesh that valve_mesh.py makes" % (path, count))
    return values.reshape(count, 5)[:, 1:]


def read_internal_field(path, n_cells, components):
    """internalField of a volScalarField (components 1) or volVectorField (3)."""
    body = _strip_header(_read_text(path))
    match = re.search(r"internalField\s+(uniform|nonuniform)", body)
    if not match:
        raise ExportError("%s: no internalField entry" % path)
    if match.group(1) == "uniform":
        end = body.index(";", match.end())
        value = _numbers(body[match.end():end], path)
        if value.size != components:
            raise ExportError("%s: uniform internalField with %d components, expected %d"
                              % (path, value.size, components))
        return np.tile(value, (n_cells, 1)) if components > 1 else np.full(n_cells, value[0])
    count, list_text = _list_body(body, path, match.end())
    if count != n_cells:
        raise ExportError("%s: internalField has %d values, the mesh has %d cells" % (path, count, n_cells))
    values = _numbers(list_text, path)
    if values.size != count * components:
        raise ExportError("%s: expected %d values of %d components" % (path, count, components))
    if not np.all(np.isfinite(values)):
        raise ExportError("%s: internalField holds NaN or Inf" % path)
    return values.reshape(count, components) if components > 1 else values


class Mesh:
    """Cell boxes (lower and upper corners) of an axis-aligned hexahedral polyMesh."""

    def __init__(self, case):
        mesh_dir = os.path.join(case, "constant", "polyMesh")
        points = read_points(os.path.join(mesh_dir, "points"))
        faces = read_quad_faces(os.path.join(mesh_dir, "faces"))
        owner = read_label_list(os.path.join(mesh_dir, "owner"))
        neighbour = read_label_list(os.path.join(mesh_dir, "neighbour"))
        face_points = points[faces]                       # (faces, 4, 3)
        face_lo, face_hi = face_points.min(axis=1), face_points.max(axis=1)
        extent = face_hi - face_lo
        tol = 1e-9 * np.abs(points).max()
        flat_axes = (extent <= tol).sum(axis=1)
        if np.any(flat_axes != 1):
            bad = int(np.argmax(flat_axes != 1))
            raise ExportError("%s: face %d is not perpendicular to a coordinate axis; the export "
                              "needs axis-aligned hexahedra" % (os.path.join(mesh_dir, "faces"), bad))
        self.n_cells = int(max(owner.max(), neighbour.max() if neighbour.size else -1)) + 1
        lo = np.full((self.n_cells, 3), np.inf)
        hi = np.full((self.n_cells, 3), -np.inf)
        n_internal = neighbour.size
        for cells, f_lo, f_hi in ((owner, face_lo, face_hi),
                                  (neighbour, face_lo[:n_internal], face_hi[:n_internal])):
            np.minimum.at(lo, cells, f_lo)
            np.maximum.at(hi, cells, f_hi)
        faces_per_cell = np.bincount(owner, minlength=self.n_cells) + np.bincount(neighbour, minlength=self.n_cells)
        if np.any(faces_per_cell != 6):
            bad = int(np.argmax(faces_per_cell != 6))
            raise ExportError("%s: cell %d has %d faces; the export needs hexahedra (6 faces)"
                              % (mesh_dir, bad, faces_per_cell[bad]))
        self.lo, self.hi = lo, hi
        self.bounds = (points.min(axis=0), points.max(axis=0))


# ---------------------------------------------------------------------------------------
# Case state: time directory, convergence
# ---------------------------------------------------------------------------------------

def _time_dirs(case):
    times = []
    for name in os.listdir(case):
        try:
            value = float(name)
        except ValueError:
            continue
        if os.path.isdir(os.path.join(case, name)):
            times.append((value, name))
    return sorted(times)


def solution_time(case, requested):
    """Name of the time directory to export: the latest one after 0, or the requested one."""
    if not os.path.isdir(case):
        raise ExportError("%s: no such case directory" % case)
    times = _time_dirs(case)
    if requested != "latest":
        for value, name in times:
            if name == requested or math.isclose(value, float(requested)):
                if not os.path.isfile(os.path.join(case, name, "U")):
                    raise ExportError("%s: time directory holds no U" % os.path.join(case, name))
                return name
        raise ExportError("%s: time directory %s does not exist (have: %s)"
                          % (case, requested, ", ".join(n for _, n in times) or "none"))
    solved = [(v, n) for v, n in times if v > 0 and os.path.isfile(os.path.join(case, n, "U"))]
    if not solved:
        raise ExportError("%s: no time directory with a solution (expected e.g. %s/1500/U; "
                          "run ./Allrun first)" % (case, case))
    return solved[-1][1]


def read_function_object_table(object_dir, file_name):
    """Rows of a function object's .dat file over all its start-time directories."""
    if not os.path.isdir(object_dir):
        raise ExportError("%s: missing; the case must run the solverInfo and centreline "
                          "function objects of system/controlDict" % object_dir)
    rows, header = [], None
    for _, start in _time_dirs(object_dir):
        path = os.path.join(object_dir, start, file_name)
        if not os.path.isfile(path):
            continue
        for line in _read_text(path).splitlines():
            if line.startswith("#"):
                fields = line[1:].split()
                if fields and fields[0] == "Time":
                    header = fields
                continue
            if line.strip():
                rows.append((path, line))
    if not rows:
        raise ExportError("%s/*/%s: no data rows" % (object_dir, file_name))
    return header, rows


def final_residuals(case):
    """Initial residual of each field in the last iteration, and that iteration."""
    header, rows = read_function_object_table(os.path.join(case, "postProcessing", "solverInfo"), "solverInfo.dat")
    if header is None:
        raise ExportError("%s/postProcessing/solverInfo: no '# Time ...' header line" % case)
    path, line = rows[-1]
    values = line.split()
    residuals = {}
    for field in ("p", "k", "epsilon"):
        if field + "_initial" in header:
            residuals[field] = float(values[header.index(field + "_initial")])
    components = [float(values[header.index(c + "_initial")]) for c in ("Ux", "Uy", "Uz")
                  if c + "_initial" in header]
    if components:
        residuals["U"] = max(components)
    return float(values[0]), residuals


def probe_drift(case, window):
    """Largest change of |U| at the centreline probes over the last window iterations,
    relative to each probe's final |U|; and the probes' final |U|."""
    _, rows = read_function_object_table(os.path.join(case, "postProcessing", "centreline"), "U")
    times, mags = [], []
    for path, line in rows:
        parts = line.replace("(", " ").replace(")", " ").split()
        times.append(float(parts[0]))
        vec = np.array(parts[1:], float).reshape(-1, 3)
        mags.append(np.linalg.norm(vec, axis=1))
    times, mags = np.array(times), np.array(mags)
    recent = times >= times[-1] - window
    if times[-1] - times[0] < window:
        return math.inf, mags[-1]
    span = mags[recent].max(axis=0) - mags[recent].min(axis=0)
    return float((span / np.maximum(mags[-1], 1e-12)).max()), mags[-1]


def check_convergence(case, time_name, max_residual, probe_tolerance, probe_window):
    last, residuals = final_residuals(case)
    solver_info = os.path.join(case, "postProcessing", "solverInfo")
    if not math.isclose(last, float(time_name)):
        raise ExportError("%s: the residuals end at iteration %g but the exported time is %s; "
                          "export the last iteration of the run" % (solver_info, last, time_name))
    failed = ["%s %.3g > %.3g" % (f, residuals[f], limit) for f, limit in max_residual.items()
              if f in residuals and not residuals[f] <= limit]
    if failed:
        raise ExportError("%s: the case did not converge: final initial residual %s at iteration %g"
                          % (solver_info, ", ".join(failed), last))
    drift, _ = probe_drift(case, probe_window)
    if not drift <= probe_tolerance:
        raise ExportError("%s/postProcessing/centreline: the case did not converge: the centreline "
                          "velocity changed by %.3g (relative) over the last %d iterations, expected "
                          "at most %.3g" % (case, drift, probe_window, probe_tolerance))
    return last, residuals, drift


# ---------------------------------------------------------------------------------------
# Averaging onto cubes
# ---------------------------------------------------------------------------------------

def cube_averages(mesh, values, origin, spacing, size):
    """Overlap-volume-weighted averages of per-cell values on the cube grid.

    Returns (averages of shape size + (components,), covered volume fraction per cube)."""
    origin, size = np.asarray(origin, float), np.asarray(size, int)
    values = values.reshape(mesh.n_cells, -1)
    lo_rel = (mesh.lo - origin) / spacing
    hi_rel = (mesh.hi - origin) / spacing
    inside = np.all((hi_rel > 0) & (lo_rel < size), axis=1)
    lo_rel, hi_rel, values = lo_rel[inside], hi_rel[inside], values[inside]
    first = np.floor(lo_rel).astype(np.int64)
    spans = (np.ceil(hi_rel).astype(np.int64) - first).max(axis=0)
    n_cubes = int(np.prod(size))
    weight = np.zeros(n_cubes)
    weighted = np.zeros((n_cubes, values.shape[1]))
    for dx in range(spans[0]):
        for dy in range(spans[1]):
            for dz in range(spans[2]):
                index = first + np.array([dx, dy, dz])
                overlap = np.clip(np.minimum(hi_rel, index + 1) - np.maximum(lo_rel, index), 0.0, None)
                w = np.prod(overlap, axis=1) * spacing ** 3
                valid = (w > 0) & np.all((index >= 0) & (index < size), axis=1)
                flat = np.ravel_multi_index(index[valid].T, size)
                weight += np.bincount(flat, weights=w[valid], minlength=n_cubes)
                for c in range(values.shape[1]):
                    weighted[:, c] += np.bincount(flat, weights=w[valid] * values[valid, c], minlength=n_cubes)
    with np.errstate(invalid="ignore", divide="ignore"):
        averages = weighted / weight[:, None]
    return averages.reshape(tuple(size) + (values.shape[1],)), (weight / spacing ** 3).reshape(tuple(size))


def check_box(mesh, origin, spacing, size, coverage, mesh_dir):
    box_lo = np.asarray(origin, float)
    box_hi = box_lo + spacing * np.asarray(size)
    tol = 1e-9
    if np.any(box_lo < mesh.bounds[0] - tol) or np.any(box_hi > mesh.bounds[1] + tol):
        raise ExportError("%s: the box [%s] .. [%s] m is not inside the mesh [%s] .. [%s] m"
                          % (mesh_dir, " ".join("%g" % v for v in box_lo), " ".join("%g" % v for v in box_hi),
                             " ".join("%g" % v for v in mesh.bounds[0]), " ".join("%g" % v for v in mesh.bounds[1])))
    empty = np.argwhere(coverage < 1e-9)
    if empty.size:
        raise ExportError("%s: %d cubes of the box lie outside the air (in the valve body), e.g. "
                          "cube %s; place the box in front of the outlets (s >= 0)"
                          % (mesh_dir, len(empty), tuple(int(v) for v in empty[0])))


def trim_mask(speed, fraction):
    """Cubes inside the jet contour: |U| >= fraction x the largest |U| of their s-layer."""
    layer_max = speed.max(axis=(0, 1), keepdims=True)
    return speed >= fraction * layer_max


# ---------------------------------------------------------------------------------------
# Fluxes (for the provenance and the validation)
# ---------------------------------------------------------------------------------------

def plane_fluxes_cfd(mesh, velocity, s, box_lo=None, box_hi=None):
    """Volume flux int u_s dA and kinematic momentum flux int u_s^2 dA through the plane
    z = s from the cells it cuts (a plane on a cell face takes the cells above it); with
    box_lo/box_hi only over the part of the plane inside the box's a-b extent."""
    cut = (mesh.lo[:, 2] <= s) & (mesh.hi[:, 2] > s)
    lo, hi = mesh.lo[cut, :2], mesh.hi[cut, :2]
    if box_lo is not None:
        lo, hi = np.maximum(lo, box_lo[:2]), np.minimum(hi, box_hi[:2])
    area = np.prod(np.clip(hi - lo, 0.0, None), axis=1)
    us = velocity[cut, 2]
    return float(np.sum(area * us)), float(np.sum(area * us * us))


def plane_fluxes_cubes(averages, mask, origin, spacing, s):
    """The same fluxes of the cube field (cubes outside mask count as air at rest)."""
    k = int(math.floor((s - origin[2]) / spacing))
    us = np.where(mask[:, :, k], averages[:, :, k, 2], 0.0)
    return float(np.sum(us) * spacing ** 2), float(np.sum(us * us) * spacing ** 2)


def flux_report(mesh, velocity, averages, mask, origin, spacing, size, s):
    """Header line comparing the fluxes through plane s: CFD over the whole domain, CFD
    over the box, cubes before and after trimming."""
    box_hi = origin + spacing * np.asarray(size)
    q_all, m_all = plane_fluxes_cfd(mesh, velocity, s)
    q_box, m_box = plane_fluxes_cfd(mesh, velocity, s, origin, box_hi)
    q_avg, m_avg = plane_fluxes_cubes(averages, np.ones(mask.shape, bool), origin, spacing, s)
    q_cut, m_cut = plane_fluxes_cubes(averages, mask, origin, spacing, s)
    return ("plane s = %g m: volume flux [m3/s] CFD domain %.4g, CFD box %.4g, cubes %.4g, trimmed %.4g; "
            "momentum flux [m4/s2] %.4g, %.4g, %.4g, %.4g; trimmed/CFD box: volume %.3f, momentum %.3f"
            % (s, q_all, q_box, q_avg, q_cut, m_all, m_box, m_avg, m_cut, q_cut / q_box, m_cut / m_box))


# ---------------------------------------------------------------------------------------
# Writing
# ---------------------------------------------------------------------------------------

def mesh_description(case):
    """The mesh name and cell count that valve_mesh.py wrote into system/blockMeshDict."""
    path = os.path.join(case, "system", "blockMeshDict")
    if os.path.isfile(path):
        match = re.search(r'mesh "(\w+)", (\d+) cells', _read_text(path))
        if match:
            return 'tools/valve_mesh.py "%s"' % match.group(1)
    return "unknown generator"


def inlet_total_pressure(case, time_name):
    """Final inlet total pressure (kinematic) from the p0 table of the solved p."""
    path = os.path.join(case, "0", "p")
    if not os.path.isfile(path):
        return None
    text = _read_text(path)
    match = re.search(r"inlet\s*\{[^}]*?p0\s+table\s*\((.*?)\)\s*;", text, flags=re.S)
    if not match:
        return None
    pairs = _numbers(match.group(1), os.path.join(case, "0", "p")).reshape(-1, 2)
    return float(np.interp(float(time_name), pairs[:, 0], pairs[:, 1]))


def write_field(path, header_lines, origin, spacing, size, averages, mask):
    cells = np.argwhere(mask)
    cells = cells[np.lexsort((cells[:, 0], cells[:, 1], cells[:, 2]))]
    velocities = averages[cells[:, 0], cells[:, 1], cells[:, 2]]
    if not np.all(np.isfinite(velocities)):
        raise ExportError("internal error: a kept cube has no finite average")
    if len(cells) == 0:
        raise ExportError("%s: no cube is left after trimming (is the case's flow still at rest?): "
                          "a jet field needs at least one" % path)
    lines = ["# " + line for line in header_lines]
    lines += [FORMAT_MAGIC, "spacing %.9g" % spacing,
              "origin %.9g %.9g %.9g" % tuple(origin), "size %d %d %d" % tuple(size),
              "cells %d" % len(cells)]
    lines += ["%d %d %d %.6g %.6g %.6g" % (i, j, k, u[0], u[1], u[2])
              for (i, j, k), u in zip(cells, velocities)]
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    partial = path + ".partial"
    with open(partial, "w") as out:
        out.write("\n".join(lines) + "\n")
    os.replace(partial, path)   # a reader never sees a half-written field
    return len(cells)


def export(args):
    case = os.path.abspath(args.case)
    time_name = solution_time(case, args.time)
    mesh_dir = os.path.join(case, "constant", "polyMesh")
    if args.check_convergence:
        iteration, residuals, drift = check_convergence(case, time_name, args.max_residual,
                                                        args.probe_tolerance, args.probe_window)
    mesh = Mesh(case)
    velocity = read_internal_field(os.path.join(case, time_name, "U"), mesh.n_cells, 3)
    size, spacing, origin = np.array(args.size, int), args.spacing, np.array(args.origin, float)
    if np.any(size <= 0) or not spacing > 0:
        raise ExportError("box: size and spacing must be positive (got size %s, spacing %g)"
                          % (" ".join(map(str, size)), spacing))
    averages, coverage = cube_averages(mesh, velocity, origin, spacing, size)
    check_box(mesh, origin, spacing, size, coverage, mesh_dir)
    speed = np.linalg.norm(averages, axis=3)
    mask = trim_mask(speed, args.trim_fraction) if args.trim_fraction > 0 else np.ones(speed.shape, bool)

    box_integral = np.tensordot(coverage, averages, axes=([0, 1, 2], [0, 1, 2])) * spacing ** 3
    kept_integral = (averages[mask] * coverage[mask][:, None]).sum(axis=0) * spacing ** 3
    header = ["sorter jet field written by openfoam-case/tools/export_jet_field.py",
              # the directory's name, not its path: the file is committed and read on other machines
              "case: %s" % os.path.basename(os.path.abspath(case)), "time (iteration): %s" % time_name,
              "mesh: %s, %d cells" % (mesh_description(case), mesh.n_cells)]
    p0 = inlet_total_pressure(case, time_name)
    if p0 is not None:
        header.append("inlet total pressure: %.6g m2/s2 kinematic = %.6g bar gauge at rho 1.225 kg/m3"
                      % (p0, p0 * 1.225 / 1e5))
    if args.check_convergence:
        header.append("final initial residuals: " + ", ".join("%s %.3g" % kv for kv in sorted(residuals.items())))
        header.append("centreline drift over the last %d iterations: %.3g (limit %.3g)"
                      % (args.probe_window, drift, args.probe_tolerance))
    else:
        header.append("convergence: NOT CHECKED (--no-convergence-check)")
    header.append("averaging: overlap-volume weighted onto %g m cubes; trimming: |U| >= %g x the "
                  "largest |U| of each s-layer" % (spacing, args.trim_fraction))
    header.append("kept %d of %d cubes; int u_s dV kept: %.4f of the box's"
                  % (int(mask.sum()), mask.size, kept_integral[2] / box_integral[2]))
    for s in args.flux_planes:
        if origin[2] <= s < origin[2] + spacing * size[2]:
            header.append(flux_report(mesh, velocity, averages, mask, origin, spacing, size, s))
    header.append("date: %s" % datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"))
    count = write_field(args.output, header, origin, spacing, size, averages, mask)
    print("export_jet_field.py: wrote %s (%d cubes of %d)" % (args.output, count, mask.size))


def parse_residuals(text):
    limits = dict(DEFAULT_MAX_RESIDUAL)
    for item in text.split(","):
        name, _, value = item.partition("=")
        try:
            limits[name.strip()] = float(value)
        except ValueError:
            raise argparse.ArgumentTypeError("expected FIELD=VALUE[,FIELD=VALUE...], got %r" % item) from None
    return limits


def argument_parser():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", help="OpenFOAM case directory")
    parser.add_argument("-o", "--output", required=True, help="jet field file to write")
    parser.add_argument("--time", default="latest", help="time directory to export (default: the latest)")
    parser.add_argument("--spacing", type=float, default=0.002, help="cube edge [m] (default 0.002)")
    parser.add_argument("--origin", type=float, nargs=3, default=(-0.010, -0.025, 0.0),
                        metavar=("A0", "B0", "S0"), help="lower box corner [m] (default -0.010 -0.025 0)")
    parser.add_argument("--size", type=int, nargs=3, default=(10, 25, 75), metavar=("NX", "NY", "NZ"),
                        help="box in cubes (default 10 25 75: 20 x 50 x 150 mm)")
    parser.add_argument("--trim-fraction", type=float, default=0.05,
                        help="keep cubes with |U| >= this x the s-layer's largest |U| (default 0.05; 0 keeps all)")
    parser.add_argument("--max-residual", type=parse_residuals, default=dict(DEFAULT_MAX_RESIDUAL),
                        help="final initial residual limits, e.g. p=1e-3,U=1e-3 (default 1e-4 for p, U, k, epsilon)")
    parser.add_argument("--probe-tolerance", type=float, default=0.005,
                        help="largest relative change of the centreline probes over the window (default 0.005)")
    parser.add_argument("--probe-window", type=int, default=100, help="iterations (default 100)")
    parser.add_argument("--no-convergence-check", dest="check_convergence", action="store_false",
                        help="export a field that no solver produced (analytic tests); recorded in the header")
    parser.add_argument("--flux-planes", type=float, nargs="*", default=(0.02, 0.05, 0.1),
                        help="planes s [m] whose fluxes the header reports (default 0.02 0.05 0.1)")
    return parser


def main(argv=None):
    args = argument_parser().parse_args(argv)
    try:
        export(args)
    except ExportError as err:
        print("export_jet_field.py: error: %s\nno jet field written." % err, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
