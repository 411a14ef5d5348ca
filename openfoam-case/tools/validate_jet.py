#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Validate solved valve-jet cases against the classical round free jet and each other.

  validate_jet.py --case quick=DIR --case medium=DIR --case fine=DIR --figures docs/figures

Each DIR is a solved case (Allrun) with its exported jet field in DIR/jet-field/. The last
--case is the reference of the mesh comparison. Prints a Markdown summary (decay constant,
spreading rate, discharge coefficient, fluxes kept by the export, error against run time)
and writes the figures docs/figures/openfoam-*.png.
"""
import argparse
import glob
import math
import os
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import export_jet_field as export  # noqa: E402
import jet_field_file  # noqa: E402

P0_KINEMATIC = 1.2e5 / 1.225
OUTLET_AREA = 4 * 1.8e-3 ** 2
INNER_X, OUTER_X = 11.25e-3 / 8, 3 * 11.25e-3 / 8


class Solution:
    """Mesh, velocity and run facts of one solved case."""

    def __init__(self, label, case):
        self.label, self.case = label, case
        self.time = export.solution_time(case, "latest")
        self.mesh = export.Mesh(case)
        self.U = export.read_internal_field(os.path.join(case, self.time, "U"), self.mesh.n_cells, 3)
        self.centre = 0.5 * (self.mesh.lo + self.mesh.hi)
        fields = sorted(glob.glob(os.path.join(case, "jet-field", "*.jet")), key=os.path.getmtime)
        self.field = jet_field_file.read(fields[-1]) if fields else None
        self.clock, self.cpu = 0.0, 0.0
        for log in glob.glob(os.path.join(case, "log.simpleFoam*")):
            times = re.findall(r"ExecutionTime = ([\d.eE+-]+) s\s+ClockTime = ([\d.eE+-]+) s", open(log).read())
            if times:
                self.cpu += float(times[-1][0])
                self.clock += float(times[-1][1])
        self.iterations, self.residuals = export.final_residuals(case)

    def at(self, points):
        """U in the cells holding each point (points on a face take the upper cell)."""
        out = np.full((len(points), 3), np.nan)
        for n, p in enumerate(points):
            inside = np.all((self.mesh.lo <= p) & (self.mesh.hi > p), axis=1)
            if inside.any():
                out[n] = self.U[np.argmax(inside)]
        return out

    def line(self, x, y, s):
        """U_s along z at (x, y), the mean of the cells on either side of (x, y)."""
        eps = 1e-7
        points = [(x + dx, y + dy, z) for z in s for dx in (-eps, eps) for dy in (-eps, eps)]
        return self.at(np.array(points))[:, 2].reshape(len(s), 4).mean(axis=1)

    def plane(self, s):
        """Cells cut by z = s: their a-b rectangles and velocities."""
        cut = (self.mesh.lo[:, 2] <= s) & (self.mesh.hi[:, 2] > s)
        return self.mesh.lo[cut, :2], self.mesh.hi[cut, :2], self.U[cut]

    def inlet_flow(self):
        rows = export.read_function_object_table(os.path.join(self.case, "postProcessing", "inletFlow"), "surfaceFieldValue.dat")[1]
        return abs(float(rows[-1][1].split()[1]))


def momentum_flux(sol, s):
    return export.plane_fluxes_cfd(sol.mesh, sol.U, s)[1]


def half_width(sol, s, axis):
    """Distance from the group axis at which U_s falls to half its axis value, along a
    (axis 0) or b (axis 1), on the plane z = s."""
    lo, hi, U = sol.plane(s)
    other = 1 - axis
    on_line = (lo[:, other] <= 1e-7) & (hi[:, other] > 1e-7)
    r = 0.5 * (lo[on_line, axis] + hi[on_line, axis])
    us = U[on_line, 2]
    order = np.argsort(r)
    r, us = r[order], us[order]
    positive = r > 0
    r, us = r[positive], us[positive]
    centre = sol.line(0.0, 0.0, [s])[0]
    below = np.where(us < 0.5 * centre)[0]
    below = below[below > 0]
    if not below.size:
        return math.nan
    i = below[0]
    return float(np.interp(0.5 * centre, [us[i], us[i - 1]], [r[i], r[i - 1]]))


def fit_decay(s, uc, d_momentum, u_momentum, window):
    """Fit U_c / U_M = B d_M / (s - s0), linear in 1/U_c, on the far field; returns B and s0."""
    sel = (s >= window[0]) & (s <= window[1])
    slope, intercept = np.polyfit(s[sel], 1.0 / uc[sel], 1)
    return 1.0 / (slope * d_momentum * u_momentum), -intercept / slope


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--case", action="append", required=True, metavar="LABEL=DIR")
    parser.add_argument("--figures", required=True, help="directory for openfoam-*.png")
    parser.add_argument("--far-field", type=float, nargs=2, default=(0.06, 0.15),
                        help="s range [m] of the decay and spreading fits (default 0.06 0.15)")
    args = parser.parse_args(argv)
    os.makedirs(args.figures, exist_ok=True)
    sols = []
    for item in args.case:
        label, _, case = item.partition("=")
        sols.append(Solution(label, os.path.abspath(case)))
    ref = sols[-1]
    s = np.linspace(0.001, 0.1495, 150)
    print("| mesh | cells | iterations | simpleFoam clock [s] | CPU [s] | final residuals |")
    print("| --- | --- | --- | --- | --- | --- |")
    for sol in sols:
        print("| %s | %d | %d | %.0f | %.0f | %s |" % (sol.label, sol.mesh.n_cells, sol.iterations, sol.clock, sol.cpu,
                                                     ", ".join("%s %.1e" % kv for kv in sorted(sol.residuals.items()))))

    # Centreline decay against the round free jet of the same momentum flux.
    print("\n| mesh | Q_inlet [m3/s] | C_d | M [m4/s2] | U_M [m/s] | B (fit %g-%g mm) | s0 [mm] | dr/ds b | dr/ds a | U(0,0,20 mm) |"
          % (args.far_field[0] * 1e3, args.far_field[1] * 1e3))
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    fig_hw, ax_hw = plt.subplots(figsize=(6.5, 4.5))
    summary = {}
    for sol in sols:
        q = sol.inlet_flow()
        m = momentum_flux(sol, 0.005)
        d_m = 2 * q / math.sqrt(math.pi * m)      # diameter of the single jet with the same Q and M
        u_m = m / q
        uc = sol.line(0.0, 0.0, s)
        b, s0 = fit_decay(s, uc, d_m, u_m, args.far_field)
        hw_s = np.linspace(0.02, 0.1495, 27)
        hw_b = np.array([half_width(sol, z, 1) for z in hw_s])
        hw_a = np.array([half_width(sol, z, 0) for z in hw_s])
        far = (hw_s >= args.far_field[0]) & np.isfinite(hw_b) & np.isfinite(hw_a)
        rate_b = np.polyfit(hw_s[far], hw_b[far], 1)[0]
        rate_a = np.polyfit(hw_s[far], hw_a[far], 1)[0]
        u20 = sol.line(0.0, 0.0, [0.02])[0]
        summary[sol.label] = dict(q=q, cd=q / (OUTLET_AREA * math.sqrt(2 * P0_KINEMATIC)), m=m, b=b, s0=s0,
                                  rate_b=rate_b, rate_a=rate_a, u20=u20, uc=uc, d_m=d_m, u_m=u_m)
        print("| %s | %.4g | %.3f | %.4g | %.0f | %.2f | %.1f | %.3f | %.3f | %.1f |"
              % (sol.label, q, summary[sol.label]["cd"], m, u_m, b, s0 * 1e3, rate_b, rate_a, u20))
        ax[0].plot(s * 1e3, uc, label="%s: group axis" % sol.label)
        ax_hw.plot(hw_s * 1e3, hw_b * 1e3, "-", label="%s: along b" % sol.label)
        ax_hw.plot(hw_s * 1e3, hw_a * 1e3, "--", label="%s: along a" % sol.label)
        if sol is ref:
            ax[0].plot(s * 1e3, sol.line(INNER_X, 0.0, s), ":", label="%s: inner outlet axis" % sol.label)
            ax[0].plot(s * 1e3, sol.line(OUTER_X, 0.0, s), ":", label="%s: outer outlet axis" % sol.label)
            ax[1].plot((s - s0) / d_m, uc / u_m, "k-", label="%s (B = %.2f)" % (sol.label, b))
            x_law = np.linspace(4, 80, 100)
            ax[1].fill_between(x_law, 5.8 / x_law, 6.0 / x_law, color="tab:orange", alpha=0.4,
                               label="round free jet, B = 5.8 to 6")
            ax_hw.plot(hw_s * 1e3, (0.094 * (hw_s - s0)) * 1e3, "k:", label="round jet, dr/ds = 0.094")
    law = summary[ref.label]
    ax[0].plot(s * 1e3, np.where(s - law["s0"] > 4 * law["d_m"], 5.9 * law["d_m"] * law["u_m"] / (s - law["s0"]), np.nan),
               "k--", label="round jet law, B = 5.9, same M")
    ax[0].set(xlabel="s [mm]", ylabel="U_s [m/s]", title="Centreline velocity", ylim=(0, 470))
    ax[0].legend(fontsize=7)
    ax[1].set(xlabel="(s - s0) / d_M", ylabel="U_c / U_M", xscale="log", yscale="log",
              title="Decay against the round free jet")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.figures, "openfoam-centreline.png"), dpi=110)
    ax_hw.set(xlabel="s [mm]", ylabel="half-width r_1/2 [mm]", title="Jet half-width")
    ax_hw.legend(fontsize=7)
    fig_hw.tight_layout()
    fig_hw.savefig(os.path.join(args.figures, "openfoam-halfwidth.png"), dpi=110)

    # The plane 20 mm in front of the valve (the paper's Fig. 8): CFD and exported cubes.
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.4), constrained_layout=True)
    lo, hi, U = ref.plane(0.020)
    speed = np.linalg.norm(U, axis=1)
    norm = matplotlib.colors.Normalize(0, speed.max())
    for (x0, y0), (x1, y1), v in zip(lo * 1e3, hi * 1e3, speed):
        if x1 > -12 and x0 < 12 and y1 > -12 and y0 < 12:
            ax[0].add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, color=plt.cm.viridis(norm(v)), lw=0))
    ax[0].set(xlim=(-12, 12), ylim=(-12, 12), aspect="equal", xlabel="a [mm]", ylabel="b [mm]",
              title="%s CFD, |U| at s = 20 mm" % ref.label)
    field = ref.field
    k = int((0.020 - field.origin[2]) / field.spacing)
    ext = [field.origin[0] * 1e3, (field.origin[0] + field.size[0] * field.spacing) * 1e3,
           field.origin[1] * 1e3, (field.origin[1] + field.size[1] * field.spacing) * 1e3]
    ax[1].imshow(np.linalg.norm(field.velocity[:, :, k], axis=2).T, origin="lower", extent=ext, norm=norm)
    ax[1].set(xlim=(-12, 12), ylim=(-12, 12), xlabel="a [mm]", ylabel="b [mm]",
              title="exported 2 mm cubes, s in [%g, %g) mm" % (k * 2, k * 2 + 2))
    fig.colorbar(plt.cm.ScalarMappable(norm=norm), ax=ax[:2], label="|U| [m/s]")
    for sol in sols:
        lo, hi, U = sol.plane(0.020)
        on_b0 = (lo[:, 1] <= 1e-7) & (hi[:, 1] > 1e-7)
        order = np.argsort(lo[on_b0, 0])
        ax[2].plot(0.5 * (lo[on_b0, 0] + hi[on_b0, 0])[order] * 1e3, U[on_b0, 2][order], label="%s CFD, b = 0" % sol.label)
    a_cubes = (field.origin[0] + (np.arange(field.size[0]) + 0.5) * field.spacing) * 1e3
    j0 = int(math.floor(-field.origin[1] / field.spacing))
    ax[2].step(a_cubes, field.velocity[:, j0, k, 2], where="mid",
               label="%s cubes, row b in [%g, %g) mm" % (ref.label, (field.origin[1] + j0 * field.spacing) * 1e3,
                                                       (field.origin[1] + (j0 + 1) * field.spacing) * 1e3))
    ax[2].set(xlabel="a [mm]", ylabel="U_s [m/s]", xlim=(-12, 12), title="profile across the bar, s = 20 mm")
    ax[2].legend(fontsize=7)
    fig.savefig(os.path.join(args.figures, "openfoam-plane20mm.png"), dpi=110)

    # Fluxes kept by the export.
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    planes = np.arange(0.005, 0.1495, 0.006)
    box_lo, box_hi = field.origin, field.origin + field.spacing * np.array(field.size)
    ratios = []
    for z in planes:
        q_box, m_box = export.plane_fluxes_cfd(ref.mesh, ref.U, z, box_lo, box_hi)
        q_cub, m_cub = export.plane_fluxes_cubes(field.velocity, field.listed, field.origin, field.spacing, z)
        q_all, m_all = export.plane_fluxes_cfd(ref.mesh, ref.U, z)
        ratios.append((q_cub / q_box, m_cub / m_box, m_box / m_all, m_all / summary[ref.label]["m"]))
    ratios = np.array(ratios)
    ax.plot(planes * 1e3, ratios[:, 0], label="volume flux: exported / CFD in box")
    ax.plot(planes * 1e3, ratios[:, 1], label="momentum flux: exported / CFD in box")
    ax.plot(planes * 1e3, ratios[:, 2], "--", label="momentum flux: CFD in box / CFD domain")
    ax.plot(planes * 1e3, ratios[:, 3], ":", label="momentum flux: CFD domain / at s = 5 mm")
    ax.set(xlabel="s [mm]", ylabel="ratio", ylim=(0.6, 1.1), title="Fluxes kept (%s)" % ref.label)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(args.figures, "openfoam-fluxes.png"), dpi=110)
    print("\nFluxes kept by the export (%s): volume %.3f to %.3f, momentum %.3f to %.3f of the CFD in the box "
          "(s = 5 to 149 mm); at s = 20 mm: volume %.3f, momentum %.3f"
          % (ref.label, ratios[:, 0].min(), ratios[:, 0].max(), ratios[:, 1].min(), ratios[:, 1].max(),
             np.interp(0.02, planes, ratios[:, 0]), np.interp(0.02, planes, ratios[:, 1])))

    # Error of each mesh against the reference, against run time.
    if len(sols) > 1:
        print("\n| mesh | CPU [s] | clock [s] | L2 error of the jet field vs %s | U(0,0,20 mm) error | U(0,0,50 mm) error | B error |"
              % ref.label)
        print("| --- | --- | --- | --- | --- | --- | --- |")
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        rows = []
        for sol in sols[:-1]:
            l2 = jet_field_file.relative_l2(sol.field, ref.field)
            e20 = abs(summary[sol.label]["u20"] / law["u20"] - 1)
            u50, u50_ref = (np.interp(0.05, s, summary[x]["uc"]) for x in (sol.label, ref.label))
            e50 = abs(u50 / u50_ref - 1)
            eb = abs(summary[sol.label]["b"] / law["b"] - 1)
            rows.append((sol.cpu, l2, e20, e50))
            print("| %s | %.0f | %.0f | %.4f | %.4f | %.4f | %.4f |" % (sol.label, sol.cpu, sol.clock, l2, e20, e50, eb))
            ax.annotate(sol.label, (sol.cpu, l2))
        rows = np.array(rows)
        ax.loglog(rows[:, 0], rows[:, 1], "o-", label="jet field, relative L2")
        ax.loglog(rows[:, 0], rows[:, 2], "s-", label="U on the axis at 20 mm")
        ax.loglog(rows[:, 0], rows[:, 3], "^-", label="U on the axis at 50 mm")
        ax.axvline(ref.cpu, color="k", ls=":", label="%s run (reference)" % ref.label)
        ax.set(xlabel="simpleFoam CPU time [s], 1 core", ylabel="relative error vs %s" % ref.label,
               title="Error against run time")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(args.figures, "openfoam-error-vs-runtime.png"), dpi=110)

    # The valve and its mesh: cells cut by the planes b = 0 and s = -2 mm (in the outlets).
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    mesh = sols[0].mesh
    for axis_pair, cut_axis, value, a in (((0, 2), 1, 1e-7, ax[0]), ((0, 1), 2, -0.002, ax[1])):
        cut = (mesh.lo[:, cut_axis] <= value) & (mesh.hi[:, cut_axis] > value)
        for lo, hi in zip(mesh.lo[cut][:, axis_pair] * 1e3, mesh.hi[cut][:, axis_pair] * 1e3):
            a.add_patch(plt.Rectangle(lo, *(hi - lo), fill=False, lw=0.3))
    ax[0].set(xlim=(-9, 9), ylim=(-15, 12), aspect="equal", xlabel="a [mm]", ylabel="s [mm]",
              title="%s mesh, plane b = 0: inlet bore, manifold, 4 outlets" % sols[0].label)
    ax[1].set(xlim=(-9, 9), ylim=(-5, 5), aspect="equal", xlabel="a [mm]", ylabel="b [mm]",
              title="plane s = -2 mm: the four 1.8 mm outlets")
    fig.tight_layout()
    fig.savefig(os.path.join(args.figures, "openfoam-geometry.png"), dpi=110)

    # Residual histories.
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for sol in sols:
        header, rows = export.read_function_object_table(os.path.join(sol.case, "postProcessing", "solverInfo"), "solverInfo.dat")
        data = [line.split() for _, line in rows]
        it = np.array([float(r[0]) for r in data])
        for name, cols in (("U", ("Ux_initial", "Uy_initial", "Uz_initial")), ("p", ("p_initial",))):
            res = np.max([[float(r[header.index(c)]) for c in cols] for r in data], axis=1)
            ax.semilogy(it, res, label="%s %s" % (sol.label, name))
    ax.axhline(1e-4, color="k", ls=":", label="export limit 1e-4")
    ax.set(xlabel="iteration", ylabel="initial residual", title="Convergence")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(args.figures, "openfoam-residuals.png"), dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
