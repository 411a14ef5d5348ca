# SPDX-License-Identifier: GPL-3.0-or-later
"""Sorter geometry from a few parameters, in the sorter's frame (docs/protocol.md):
x along the belt with the belt end at x = 0, y across (belt y in [-0.09, 0.09]), z up with
the belt's top surface at z = 0. Metres.

Parts (one STL each, so that each gets its own wall material and motion):
  container   four walls without a bottom, standing on the feeder floor; lifted at the start
  feeder      trough floor, side walls and back wall; vibrates (fix move/mesh wiggle)
  slide       inclined chute with side walls from the feeder lip onto the belt
  belt        flat belt x in [-L - overlap, 0], moves with surface_vel
  belt_walls  side walls along the belt
  nozzle_bar  the bar's body below the flight path (only once placed, and on request)
  separation  splitter plate between the accept and reject compartments (only once placed)
  hood        end wall, side walls and roof over the compartments, lined with a damping mat
              (wall type 5; only with the separation container)
"""
import math
from dataclasses import dataclass, asdict

import numpy as np

BELT_WIDTH = 0.18
BELT_SPEED = 1.1
BAR_X = 0.075
VALVES = 16                           # across the belt's width, each BELT_WIDTH / VALVES wide
GRAVITY = 9.81                        # [m/s^2] along -z: the scene's fix gravity and every flight model
# Longest triangle edge: moving meshes cost per triangle and step, so keep them coarse.
MAX_EDGE = 0.12


@dataclass
class Layout:
    belt_length: float = 0.30
    # The separation stage is placed from preliminary runs at BELT_SPEED (placement.csv): another
    # speed is for scenes without it (the extreme scenes of docs/stability.md).
    belt_speed: float = BELT_SPEED
    belt_overlap: float = 0.03        # belt runs on under the slide's lower edge
    side_wall_height: float = 0.03
    slide_angle_deg: float = 45.0
    slide_height: float = 0.08        # drop from the slide top to the belt
    slide_gap: float = 0.002          # slide's lower edge above the belt
    feeder_drop: float = 0.015        # feeder floor above the slide's top edge
    feeder_overhang: float = 0.02     # feeder lip reaches over the slide top
    feeder_length: float = 0.30
    feeder_wall_height: float = 0.05
    container_length: float = 0.10    # along x
    container_width: float = 0.16     # along y
    container_height: float = 0.12
    container_gap: float = 0.0005     # container walls above the feeder floor
    container_offset: float = 0.005   # container's back wall from the feeder's back wall
    # Placed from a preliminary run (None: not built).
    bar_z: float = None               # z of the nozzle outlets at x = BAR_X
    bar_thickness: float = 0.012
    bar_body: bool = False            # the bar as an obstacle below the flight path
    splitter_x: float = None
    splitter_z: float = None          # splitter's top edge
    floor_z: float = -0.24            # compartments open below; the box ends just under

    def check(self):
        if not 0.3 - 1e-9 <= self.belt_length <= 0.6 + 1e-9:
            raise ValueError(f"belt length {self.belt_length} m outside the sorter's range 0.3 to 0.6 m")
        if not 0.0 <= self.belt_speed <= 10.0:  # also refuses nan
            raise ValueError(f"belt speed {self.belt_speed} m/s outside 0 to 10 m/s")
        if self.splitter_x is not None and self.belt_speed != BELT_SPEED:
            raise ValueError(f"the separation stage is placed for a belt at {BELT_SPEED} m/s, not {self.belt_speed} m/s "
                             "(leave it out: --no-separation)")
        if self.container_width > BELT_WIDTH - 0.005:
            raise ValueError("container wider than the feeder trough")
        if self.container_offset + self.container_length > self.feeder_length - 0.01:
            raise ValueError("container does not fit on the feeder")

    # Derived positions.
    @property
    def slide_run(self):
        return self.slide_height / math.tan(math.radians(self.slide_angle_deg))

    @property
    def slide_bottom(self):
        return (-self.belt_length, self.slide_gap)

    @property
    def slide_top(self):
        return (-self.belt_length - self.slide_run, self.slide_gap + self.slide_height)

    @property
    def feeder_z(self):
        return self.slide_top[1] + self.feeder_drop

    @property
    def feeder_x1(self):
        return self.slide_top[0] + self.feeder_overhang

    @property
    def feeder_x0(self):
        return self.feeder_x1 - self.feeder_length

    @property
    def container_box(self):
        x0 = self.feeder_x0 + self.container_offset
        z0 = self.feeder_z + self.container_gap
        return (x0, x0 + self.container_length, -self.container_width / 2, self.container_width / 2,
                z0, z0 + self.container_height)

    @property
    def domain(self):
        top = self.feeder_z + 2.2 * self.container_height + 0.02
        return (self.feeder_x0 - 0.02, 0.60, -0.12, 0.12, self.floor_z - 0.01, top)

    def variables(self):
        """Numbers the input script needs, as LIGGGHTS variables."""
        x0, x1, y0, y1, z0, z1 = self.container_box
        d = self.domain
        v = dict(belt_length=self.belt_length, belt_speed=self.belt_speed,
                 feeder_z=self.feeder_z, feeder_x0=self.feeder_x0, feeder_x1=self.feeder_x1,
                 slide_top_x=self.slide_top[0], slide_top_z=self.slide_top[1],
                 container_x0=x0, container_x1=x1, container_y0=y0, container_y1=y1,
                 container_z0=z0, container_z1=z1,
                 domain_x0=d[0], domain_x1=d[1], domain_y0=d[2], domain_y1=d[3],
                 domain_z0=d[4], domain_z1=d[5], bar_x=BAR_X, gravity=GRAVITY,
                 belt_half_width=BELT_WIDTH / 2, valves=VALVES, valve_y0=-BELT_WIDTH / 2,
                 valve_pitch=BELT_WIDTH / VALVES)
        if self.bar_z is not None:
            v["bar_z"] = self.bar_z
        if self.splitter_x is not None:
            v.update(splitter_x=self.splitter_x, splitter_z=self.splitter_z, floor_z=self.floor_z)
        return v


def _quad(a, b, c, d):
    """Two triangles of the planar quadrilateral a b c d (in order)."""
    return [(a, b, c), (a, c, d)]


def _rect_x(x0, x1, y0, y1, z0, z1):
    """Rectangle in a plane of constant y (y0 == y1) or constant z spanning x0..x1."""
    if y0 == y1:
        return _quad((x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1))
    return _quad((x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0))


def _rect_yz(x, y0, y1, z0, z1):
    return _quad((x, y0, z0), (x, y1, z0), (x, y1, z1), (x, y0, z1))


def _subdivide(tris, max_edge):
    """Split triangles until no edge is longer than max_edge."""
    out = []
    stack = [tuple(map(np.asarray, t)) for t in tris]
    while stack:
        a, b, c = stack.pop()
        edges = [np.linalg.norm(b - a), np.linalg.norm(c - b), np.linalg.norm(a - c)]
        k = int(np.argmax(edges))
        if edges[k] <= max_edge:
            out.append((a, b, c))
            continue
        p, q, r = [(a, b, c), (b, c, a), (c, a, b)][k]
        m = 0.5 * (p + q)
        stack += [(p, m, r), (m, q, r)]
    return out


def parts(layout):
    """Dict part name -> list of triangles."""
    L = layout
    w = BELT_WIDTH / 2
    p = {}
    xb0 = -L.belt_length - L.belt_overlap
    p["belt"] = _rect_x(xb0, 0.0, -w, w, 0.0, 0.0)
    p["belt_walls"] = (_rect_x(xb0, 0.0, -w, -w, 0.0, L.side_wall_height)
                       + _rect_x(xb0, 0.0, w, w, 0.0, L.side_wall_height))
    (xs0, zs0), (xs1, zs1) = L.slide_top, L.slide_bottom
    hw = L.side_wall_height + 0.01
    slide = _quad((xs0, -w, zs0), (xs1, -w, zs1), (xs1, w, zs1), (xs0, w, zs0))
    for y in (-w, w):
        slide += _quad((xs0, y, zs0), (xs1, y, zs1), (xs1, y, zs1 + hw), (xs0, y, zs0 + hw))
    p["slide"] = slide
    zf, xf0, xf1, hf = L.feeder_z, L.feeder_x0, L.feeder_x1, L.feeder_wall_height
    p["feeder"] = (_rect_x(xf0, xf1, -w, w, zf, zf) + _rect_x(xf0, xf1, -w, -w, zf, zf + hf)
                   + _rect_x(xf0, xf1, w, w, zf, zf + hf) + _rect_yz(xf0, -w, w, zf, zf + hf))
    x0, x1, y0, y1, z0, z1 = L.container_box
    p["container"] = (_rect_yz(x0, y0, y1, z0, z1) + _rect_yz(x1, y0, y1, z0, z1)
                      + _rect_x(x0, x1, y0, y0, z0, z1) + _rect_x(x0, x1, y1, y1, z0, z1))
    if L.bar_z is not None and L.bar_body:
        # The bar's top face holds the outlets at z = bar_z; a closed box below it.
        t = L.bar_thickness
        bx0, bx1, bz0, bz1 = BAR_X - t / 2, BAR_X + t / 2, L.bar_z - 2 * t, L.bar_z
        p["nozzle_bar"] = (_rect_x(bx0, bx1, -w - 0.01, w + 0.01, bz1, bz1)
                           + _rect_x(bx0, bx1, -w - 0.01, w + 0.01, bz0, bz0)
                           + _rect_yz(bx0, -w - 0.01, w + 0.01, bz0, bz1)
                           + _rect_yz(bx1, -w - 0.01, w + 0.01, bz0, bz1))
    if L.splitter_x is not None:
        # The splitter plate, and the hood over both compartments (end wall, side walls, roof):
        # bodies the jets throw high or sideways fall back into the separation container
        # instead of leaving the simulated volume. The hood is its own part for its lining.
        x_end, y0, y1 = L.domain[1] - 0.02, L.domain[2] + 0.005, L.domain[3] - 0.005
        z0, z1 = L.floor_z, L.domain[5] - 0.005
        p["separation"] = _rect_yz(L.splitter_x, y0, y1, z0, L.splitter_z)
        p["hood"] = (_rect_yz(x_end, y0, y1, z0, z1)
                     + _rect_x(0.0, x_end, y0, y0, z0, z1) + _rect_x(0.0, x_end, y1, y1, z0, z1)
                     + _rect_x(0.0, x_end, y0, y1, z1, z1))
    return {k: _subdivide(v, MAX_EDGE) for k, v in p.items()}


def write_stl(path, name, tris):
    from stl import mesh
    m = mesh.Mesh(np.zeros(len(tris), dtype=mesh.Mesh.dtype), name=name)
    for i, t in enumerate(tris):
        m.vectors[i] = np.array(t)
    m.save(path, mode=__import__("stl").Mode.ASCII)


def layout_dict(layout):
    return asdict(layout)


def open_cylinder(radius, height, z0=0.0, segments=48):
    """Triangles of the mantle of a vertical cylinder around the z axis (no caps)."""
    tris = []
    for k in range(segments):
        a0, a1 = 2 * math.pi * k / segments, 2 * math.pi * (k + 1) / segments
        p0 = (radius * math.cos(a0), radius * math.sin(a0))
        p1 = (radius * math.cos(a1), radius * math.sin(a1))
        tris += _quad((p0[0], p0[1], z0), (p1[0], p1[1], z0), (p1[0], p1[1], z0 + height), (p0[0], p0[1], z0 + height))
    return tris
