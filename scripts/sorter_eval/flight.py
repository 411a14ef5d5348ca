# SPDX-License-Identifier: GPL-3.0-or-later
"""The flight from the belt end to the jets, as the predictors fly it (the C++ side is
sorter::tracking::meet_jet_plane; docs/separation.md): constant velocity along x and y, free fall
in z, into the plane that holds the jets' axes. With vertical jets that plane is x = bar_x and the
flight is the paper's t = t0 + (bar_x - x0) / vx."""
import math
import re
from dataclasses import dataclass

from sorter_cases.geometry import GRAVITY
from .tables import InputError


@dataclass(frozen=True)
class JetAxis:
    """The jets' axis in the x-z plane: from the outlets along the unit direction (dx, dz)."""
    outlet_x: float
    outlet_z: float
    dir_x: float
    dir_z: float

    def z_at(self, x):
        return self.outlet_z + (x - self.outlet_x) * self.dir_z / self.dir_x

    def ballistic_crossing(self, x0, z0, vx, vz):
        """Time after (x0, z0) at which the ballistic path x0 + vx t, z0 + vz t - g t^2 / 2
        first meets the axis line, or None. Solves
        (x - ox) dz - (z - oz) dx = 0, a quadratic in t."""
        a = 0.5 * GRAVITY * self.dir_x
        b = vx * self.dir_z - vz * self.dir_x
        c = (x0 - self.outlet_x) * self.dir_z - (z0 - self.outlet_z) * self.dir_x
        if abs(a) < 1e-15:
            roots = [-c / b] if b != 0.0 else []
        else:
            disc = b * b - 4.0 * a * c
            if disc < 0.0:
                return None
            q = -0.5 * (b + math.copysign(math.sqrt(disc), b))  # no cancellation
            roots = [q / a] + ([c / q] if q != 0.0 else [])
        ahead = [t for t in roots if t >= 0.0]
        return min(ahead) if ahead else None


GEOMETRY_VARIABLE = re.compile(r"^variable\s+(geo_\w+)\s+equal\s+(\S+)\s*$")


def read_geometry(path):
    """geo_* variables of a geometry.liggghts that scripts/make-geometry wrote."""
    values = {}
    try:
        handle = open(path)
    except OSError as e:
        raise InputError(f"{path}: cannot open: {e.strerror}") from None
    with handle:
        for number, line in enumerate(handle, start=1):
            match = GEOMETRY_VARIABLE.match(line)
            if not match:
                continue
            try:
                values[match.group(1)] = float(match.group(2))
            except ValueError:
                raise InputError(f"{path}:{number}: expected a number for {match.group(1)}, "
                                 f"found '{match.group(2)}'") from None
    return values


def geometry_values(path, names):
    geo = read_geometry(path)
    missing = [n for n in names if n not in geo]
    if missing:
        raise InputError(f"{path}: expected the jet's variables {', '.join(missing)} (a geometry with a nozzle bar)")
    return [geo[n] for n in names]


def jet_axis_from_geometry(path):
    return JetAxis(*geometry_values(path, ("geo_outlet_x", "geo_outlet_z", "geo_jet_dir_x", "geo_jet_dir_z")))


def vertical_plane(bar_x):
    """The paper's separation plane x = bar_x (vertical jets)."""
    return JetAxis(bar_x, 0.0, 0.0, 1.0)


@dataclass(frozen=True)
class BeltFlight:
    """The jets' plane, and the height at which the scene's mean flight path leaves the belt end:
    where a camera that cannot see height starts each body's free fall."""
    jet: JetAxis
    release_z: float = 0.0


def flight_from_geometry(path):
    """The BeltFlight of a geometry.liggghts (scripts/make-geometry): jets and release height."""
    ox, oz, dx, dz, release_z = geometry_values(
        path, ("geo_outlet_x", "geo_outlet_z", "geo_jet_dir_x", "geo_jet_dir_z", "geo_release_z"))
    return BeltFlight(JetAxis(ox, oz, dx, dz), release_z)


