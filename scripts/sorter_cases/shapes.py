# SPDX-License-Identifier: GPL-3.0-or-later
"""Particle outlines, their multi-sphere approximation and the clumps' shape factors.

Each bulk solid has five shape types, each an outline (an implicit solid in a body frame
with x the long axis and z the thickness) taken from the shapes described in the paper
(section 3.2: near-spherical peppercorns, flat maize kernels, flat coffee beans) and common
seed dimensions. An outline is filled greedily with 8 to 10 inscribed spheres, as the
paper's MATLAB script fills the shadow outline: each new sphere is the inscribed sphere
that covers most of the still uncovered volume.

The shape factors the drag law needs are computed on the clump (the union of spheres),
because that is the body LIGGGHTS moves:
  d_v      volume-equivalent diameter,
  phi      sphericity = surface of the volume-equivalent sphere / clump surface,
  phi_perp crosswise sphericity = cross-section of the volume-equivalent sphere /
           clump's projected area normal to the flow; given for flow along each body
           axis and averaged over all flow directions.
"""
import numpy as np
from scipy import ndimage

# --- outlines -----------------------------------------------------------------------
# Each returns a boolean inside-mask for points p (N,3) of an outline whose longest
# dimension is about 1 (arbitrary units; the templates are scaled to volume later).


def _ellipsoid(p, a, b, c):
    return (p[:, 0] / a) ** 2 + (p[:, 1] / b) ** 2 + (p[:, 2] / c) ** 2


def peppercorn(b, c, lobes):
    """Near-spherical, slightly flattened and wrinkled: semi-axes 0.5, 0.5 b, 0.5 c and a
    radial wrinkle of relative depth `lobes` (the dried pericarp)."""
    def inside(p):
        r = np.linalg.norm(p, axis=1) + 1e-12
        wrinkle = 1.0 + lobes * np.cos(3 * np.arctan2(p[:, 1], p[:, 0])) * np.cos(2 * np.arccos(p[:, 2] / r))
        return _ellipsoid(p, 0.5, 0.5 * b, 0.5 * c) <= wrinkle ** 2
    return inside


def maize_kernel(width, thickness, taper):
    """Flat dent-corn kernel: length 1 along x, a broad crown (x = +0.5) narrowing by
    `taper` towards the tip cap (x = -0.5); rounded-rectangular cross-section."""
    def inside(p):
        s = p[:, 0] + 0.5                      # 0 at the tip, 1 at the crown
        half_w = 0.5 * width * (1.0 - taper * (1.0 - s))
        half_t = 0.5 * thickness * (1.0 - 0.5 * taper * (1.0 - s))
        return (np.abs(p[:, 0] / 0.5) ** 3 + np.abs(p[:, 1] / half_w) ** 2.5
                + np.abs(p[:, 2] / half_t) ** 2) <= 1.0
    return inside


def coffee_bean(width, thickness, flat):
    """Plano-convex coffee bean: an ellipsoid (0.5, 0.5 width, 0.5 thickness) with its
    lower part cut off at z = -flat * 0.5 thickness (the flat face with the groove side)."""
    def inside(p):
        return (_ellipsoid(p, 0.5, 0.5 * width, 0.5 * thickness) <= 1.0) & (p[:, 2] >= -flat * 0.5 * thickness)
    return inside


# Five shape types per bulk solid, with the number of spheres each gets.
OUTLINES = {
    "peppercorns": [
        ("round", peppercorn(0.97, 0.94, 0.03), 8),
        ("oblate", peppercorn(0.96, 0.88, 0.02), 8),
        ("egg", peppercorn(0.92, 0.90, 0.03), 9),
        ("wrinkled", peppercorn(0.98, 0.95, 0.06), 9),
        ("lopsided", peppercorn(0.90, 0.86, 0.04), 10),
    ],
    "maize": [
        ("dent", maize_kernel(0.80, 0.45, 0.35), 10),
        ("broad", maize_kernel(0.95, 0.42, 0.25), 10),
        ("narrow", maize_kernel(0.68, 0.48, 0.40), 9),
        ("flat", maize_kernel(0.85, 0.36, 0.30), 10),
        ("round-crown", maize_kernel(0.88, 0.50, 0.15), 9),
    ],
    "coffee": [
        ("regular", coffee_bean(0.75, 0.60, 0.50), 9),
        ("elongated", coffee_bean(0.64, 0.56, 0.50), 9),
        ("round", coffee_bean(0.85, 0.62, 0.45), 9),
        ("flat", coffee_bean(0.76, 0.52, 0.40), 8),
        ("peaberry", coffee_bean(0.70, 0.62, 0.90), 8),
    ],
}


# --- filling ------------------------------------------------------------------------

def fill_outline(inside, n_spheres, cells=40):
    """Greedy inscribed-sphere fill of an outline. Returns (n,4) rows x y z r."""
    axis = np.linspace(-0.55, 0.55, cells)
    h = axis[1] - axis[0]
    gx, gy, gz = np.meshgrid(axis, axis, axis, indexing="ij")
    pts = np.column_stack([gx.ravel(), gy.ravel(), gz.ravel()])
    mask = inside(pts).reshape(gx.shape)
    # Distance from an inside cell centre to the nearest outside cell centre, less half
    # a cell: the radius of the largest sphere around it that stays inside the outline.
    radius = ndimage.distance_transform_edt(mask) * h - 0.5 * h
    inner = pts[mask.ravel()]
    cand = (mask & (radius > 2 * h))
    cand[1::2, :, :] = False                   # candidates on a grid of every other cell
    cand[:, 1::2, :] = False
    cand[:, :, 1::2] = False
    cand_xyz = pts[cand.ravel()]
    cand_r = radius[cand]
    uncovered = np.ones(len(inner), dtype=bool)
    spheres = []
    for _ in range(n_spheres):
        todo = inner[uncovered]
        gain = np.zeros(len(cand_xyz))
        for start in range(0, len(cand_xyz), 256):
            c = cand_xyz[start:start + 256]
            d2 = ((todo[None, :, :] - c[:, None, :]) ** 2).sum(axis=2)
            gain[start:start + 256] = (d2 <= cand_r[start:start + 256, None] ** 2).sum(axis=1)
        best = int(np.argmax(gain))
        if gain[best] == 0:
            break
        centre, r = cand_xyz[best], cand_r[best]
        spheres.append([*centre, r])
        uncovered &= ((inner - centre) ** 2).sum(axis=1) > r * r
    return np.array(spheres)


# --- shape factors of a union of spheres ---------------------------------------------

def fibonacci_sphere(n):
    """n nearly uniform unit vectors."""
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = np.pi * (1.0 + 5 ** 0.5) * k
    s = np.sqrt(1.0 - z * z)
    return np.column_stack([s * np.cos(phi), s * np.sin(phi), z])


def union_volume_and_centroid(spheres, cells=160):
    """Midpoint-rule volume and centroid of the union on a regular grid."""
    xyz, r = spheres[:, :3], spheres[:, 3]
    lo, hi = (xyz - r[:, None]).min(axis=0), (xyz + r[:, None]).max(axis=0)
    h = (hi - lo).max() / cells
    axes = [lo[i] + h * (np.arange(int(np.ceil((hi[i] - lo[i]) / h))) + 0.5) for i in range(3)]
    gx, gy = np.meshgrid(axes[0], axes[1], indexing="ij")
    count, first = 0, np.zeros(3)
    for z in axes[2]:                          # slice by slice to bound memory
        p = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, z)])
        hit = np.zeros(len(p), dtype=bool)
        for c, rad in zip(xyz, r):
            hit |= ((p - c) ** 2).sum(axis=1) <= rad * rad
        count += hit.sum()
        first += p[hit].sum(axis=0)
    return count * h ** 3, first / max(count, 1)


def union_surface(spheres, points_per_sphere=20000):
    """Exposed surface: each sphere's area times the fraction of its surface points that
    lie inside no other sphere."""
    xyz, r = spheres[:, :3], spheres[:, 3]
    u = fibonacci_sphere(points_per_sphere)
    area = 0.0
    for i, (c, rad) in enumerate(zip(xyz, r)):
        p = c + rad * u
        covered = np.zeros(len(p), dtype=bool)
        for j, (cj, rj) in enumerate(zip(xyz, r)):
            if j != i:
                covered |= ((p - cj) ** 2).sum(axis=1) < rj * rj
        area += 4 * np.pi * rad * rad * (1.0 - covered.mean())
    return area


def projected_area(spheres, direction, pixels=300):
    """Area of the union of the spheres' shadows on the plane normal to `direction`."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    helper = np.array([1.0, 0, 0]) if abs(d[0]) < 0.9 else np.array([0, 1.0, 0])
    e1 = np.cross(d, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(d, e1)
    xyz, r = spheres[:, :3], spheres[:, 3]
    a, b = xyz @ e1, xyz @ e2
    lo = min((a - r).min(), (b - r).min())
    hi = max((a + r).max(), (b + r).max())
    h = (hi - lo) / pixels
    grid = lo + h * (np.arange(pixels) + 0.5)
    ga, gb = np.meshgrid(grid, grid, indexing="ij")
    hit = np.zeros(ga.shape, dtype=bool)
    for ai, bi, ri in zip(a, b, r):
        hit |= (ga - ai) ** 2 + (gb - bi) ** 2 <= ri * ri
    return hit.sum() * h * h


def shape_factors(spheres, directions=96):
    """Volume, centroid, d_v, surface, sphericity, crosswise sphericity along x, y, z and
    averaged over `directions` directions (a projection along u equals one along -u)."""
    volume, centroid = union_volume_and_centroid(spheres)
    d_v = (6.0 * volume / np.pi) ** (1.0 / 3.0)
    surface = union_surface(spheres)
    disc = np.pi * d_v ** 2 / 4.0
    u = fibonacci_sphere(2 * directions)
    u = u[u[:, 2] > 0]
    mean_projection = np.mean([projected_area(spheres, v) for v in u])
    return dict(volume=volume, centroid=centroid, d_v=d_v, surface=surface,
                sphericity=np.pi * d_v ** 2 / surface,
                phi_perp_x=disc / projected_area(spheres, (1, 0, 0)),
                phi_perp_y=disc / projected_area(spheres, (0, 1, 0)),
                phi_perp_z=disc / projected_area(spheres, (0, 0, 1)),
                phi_perp_mean=disc / mean_projection)
