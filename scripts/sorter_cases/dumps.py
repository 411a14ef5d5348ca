# SPDX-License-Identifier: GPL-3.0-or-later
"""Readers for the thresholded LIGGGHTS dumps that in.sorter writes, reduced to bodies.

belt_end.dump: spheres with 0 < x < 6 mm every 0.5 ms (columns id mol type mass x y z vx vy vz)
flight.dump:   spheres with x > 0 every 1 ms (columns id mol type x y z vx vy vz)

A clump's spheres all carry the body's mass (docs/liggghts-multisphere.md), so `mass` of
any sphere is the body's mass. Body positions here are the mean of its sphere centres,
which differs from the centre of mass by up to about a millimetre for lopsided clumps:
good enough for placing the splitter and measuring flow, not for scoring predictions
(the crossings fix does that from the body data).
"""
import numpy as np


def read_dump(path):
    """Yields (timestep, column names, float array rows) per snapshot."""
    with open(path) as f:
        while True:
            line = f.readline()
            if not line:
                return
            if not line.startswith("ITEM: TIMESTEP"):
                continue
            step = int(f.readline())
            f.readline()
            n = int(f.readline())
            for _ in range(4):
                f.readline()
            cols = f.readline().split()[2:]
            rows = [f.readline() for _ in range(n)]
            data = np.loadtxt(rows, ndmin=2) if n else np.empty((0, len(cols)))
            yield step, cols, data


def sphere_positions(path):
    """{sphere id: array (x, y, z)} of a dump's first snapshot (final.dump: the state at the end)."""
    _, cols, rows = next(read_dump(path))
    ids, xyz = rows[:, cols.index("id")], rows[:, [cols.index(c) for c in ("x", "y", "z")]]
    return dict(zip(ids.astype(int), xyz))


def cut_dump(path, step):
    """Truncates a dump before its first snapshot at `step` or later, or a half-written one (a
    run resumed from a checkpoint at `step` writes them again); returns the bytes cut."""
    with open(path, "r+b") as f:
        while True:
            offset = f.tell()
            line = f.readline()
            if not line:
                return 0
            if line.startswith(b"ITEM: TIMESTEP"):
                step_line = f.readline()
                if not step_line.endswith(b"\n") or int(step_line) >= step:
                    size = f.seek(0, 2)
                    f.truncate(offset)
                    return size - offset


def body_tracks(path, dt):
    """Dict mol -> array of rows (t, x, y, z, vx, vy, vz, nspheres_seen, type, mass?) with
    body means of the spheres present in each snapshot."""
    tracks = {}
    for step, cols, data in read_dump(path):
        if not len(data):
            continue
        c = {name: i for i, name in enumerate(cols)}
        mol = data[:, c["mol"]].astype(int)
        for m in np.unique(mol):
            sel = data[mol == m]
            row = [step * dt] + [sel[:, c[k]].mean() for k in ("x", "y", "z", "vx", "vy", "vz")]
            row += [len(sel), sel[0, c["type"]], sel[0, c["mass"]] if "mass" in c else np.nan]
            tracks.setdefault(int(m), []).append(row)
    return {m: np.array(r) for m, r in tracks.items()}


def first_crossing(track, column, level, decreasing=False):
    """Linear interpolation of all columns where track[:, column] first passes `level`
    (increasing unless `decreasing`); None if it never does. Only snapshots in which the
    body was seen whole (its largest sphere count) are used."""
    full = track[track[:, 7] == track[:, 7].max()]
    v = full[:, column] * (-1 if decreasing else 1)
    lv = level * (-1 if decreasing else 1)
    idx = np.nonzero((v[:-1] < lv) & (v[1:] >= lv))[0]
    if not len(idx):
        return None
    i = idx[0]
    w = (lv - v[i]) / (v[i + 1] - v[i])
    return full[i] + w * (full[i + 1] - full[i])
