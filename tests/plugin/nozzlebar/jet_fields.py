# SPDX-License-Identifier: GPL-3.0-or-later
"""Analytic jet fields written in the jet field format (docs/jet-field-format.md), for tests
and benchmarks until (and besides) the OpenFOAM export."""
import math


def write_field(path, spacing, origin, size, velocity, comment="analytic test field", keep=None):
    """Writes the cubes of a box; velocity(a, b, s) -> (ua, ub, us) at a cube centre (local frame).
    Cubes for which keep(u) is false are left out (still air), as the export trims the jet."""
    nx, ny, nz = size
    lines = []
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                centre = [origin[0] + (i + 0.5) * spacing, origin[1] + (j + 0.5) * spacing,
                          origin[2] + (k + 0.5) * spacing]
                u = velocity(*centre)
                if keep is not None and not keep(u):
                    continue
                lines.append("%d %d %d %.9g %.9g %.9g" % (i, j, k, u[0], u[1], u[2]))
    with open(path, "w") as f:
        f.write("# %s\n" % comment)
        f.write("format sorter-jet-field 1\n")
        f.write("spacing %.9g\n" % spacing)
        f.write("origin %.9g %.9g %.9g\n" % tuple(origin))
        f.write("size %d %d %d\n" % (nx, ny, nz))
        f.write("cells %d\n" % len(lines))
        f.write("\n".join(lines))
        f.write("\n")


def uniform(path, speed, spacing, origin, size):
    """Air moving along the jet axis s at `speed` everywhere in the box."""
    write_field(path, spacing, origin, size, lambda a, b, s: (0.0, 0.0, speed), "uniform %g m/s along s" % speed)


def round_jet(path, exit_speed=440.0, exit_radius=0.0008, outlets=4, outlet_pitch=0.0028,
              spacing=0.002, origin=(-0.01, -0.025, 0.0), size=(10, 25, 75), trim=0.5):
    """Four self-similar round jets (Gaussian profiles, centre speed ~ 6 d / s) side by side along a,
    like one valve's outlets: a stand-in with the sizes of the paper's 2 mm field (20 x 50 x 150 mm)."""
    def velocity(a, b, s):
        us = 0.0
        for n in range(outlets):
            a_n = (n - 0.5 * (outlets - 1)) * outlet_pitch
            x = max(s, 12.0 * exit_radius)  # potential core
            centre = exit_speed * 12.0 * exit_radius / x
            width = 0.1 * x
            us += centre * math.exp(-((a - a_n) ** 2 + b ** 2) / (2.0 * width ** 2))
        return (0.0, 0.0, us)
    write_field(path, spacing, origin, size, velocity, "four Gaussian round jets, %g m/s at the outlets" % exit_speed,
                keep=lambda u: abs(u[2]) >= trim)


if __name__ == "__main__":
    import sys
    if len(sys.argv) != 2:
        sys.exit("usage: jet_fields.py OUTPUT.jet   (writes the four-round-jet stand-in of one valve)")
    round_jet(sys.argv[1])
