# SPDX-License-Identifier: GPL-3.0-or-later
"""How far the bodies in the camera window are from moving at constant velocity, from the
camera's truth file (frame,row,id,x,y,vx,vy; the true velocity at each frame).

A constant-velocity prediction is as good as that assumption: a body still speeding up
towards the belt's speed, or whose velocity jumps at collisions, is predicted from
measurements that describe an earlier motion, and a longer window holds more of them.
"""
from dataclasses import dataclass

import numpy as np

from sorter_eval.tables import InputError, read_table

TRUTH_COLUMNS = ("frame", "id", "x", "y", "vx", "vy")


@dataclass(frozen=True)
class Band:
    x_low: float          # band of the window [x_low, x_low + width)
    detections: int
    mean_vx: float
    sd_vx: float
    mean_abs_vy: float


@dataclass(frozen=True)
class WindowMotion:
    bands: list           # Band, upstream to downstream
    bodies: int           # bodies seen in at least two frames
    dvx: np.ndarray       # per body: vx at its last detection - vx at its first [m/s]
    dvy: np.ndarray
    changed_steps: int    # consecutive detections of one body whose velocity differs
    steps: int            # consecutive detections of one body (frame k and k + 1)


def window_motion(truth_path, band_width=0.01, velocity_tolerance=1e-6):
    """Velocity profile along x in bands of band_width, and each body's change of velocity
    between its first and last detection; a step counts as changed when vx or vy differ by
    more than velocity_tolerance [m/s] between two consecutive frames."""
    if not band_width > 0:
        raise InputError(f"band width must be positive, got {band_width}")
    rows = read_table(truth_path, TRUTH_COLUMNS, numeric=("x", "y", "vx", "vy"))
    if not rows:
        raise InputError(f"{truth_path}: no detections (a header line only)")
    frame = np.array([int(r["frame"]) for r in rows])
    body = np.array([int(r["id"]) for r in rows])
    x, vx, vy = (np.array([r[c] for r in rows]) for c in ("x", "vx", "vy"))

    first_band = np.floor(x.min() / band_width)
    band = np.floor(x / band_width) - first_band
    bands = []
    for k in range(int(band.max()) + 1):
        inside = band == k
        if inside.any():
            bands.append(Band((first_band + k) * band_width, int(inside.sum()), float(vx[inside].mean()),
                              float(vx[inside].std()), float(np.abs(vy[inside]).mean())))

    order = np.lexsort((frame, body))
    frame, body, vx, vy = frame[order], body[order], vx[order], vy[order]
    same_body = body[1:] == body[:-1]
    consecutive = same_body & (frame[1:] == frame[:-1] + 1)
    changed = consecutive & ((np.abs(np.diff(vx)) > velocity_tolerance) | (np.abs(np.diff(vy)) > velocity_tolerance))
    starts = np.flatnonzero(np.r_[True, ~same_body])
    ends = np.r_[starts[1:], body.size] - 1
    seen_twice = ends > starts
    return WindowMotion(bands, int(seen_twice.sum()), vx[ends[seen_twice]] - vx[starts[seen_twice]],
                        vy[ends[seen_twice]] - vy[starts[seen_twice]], int(changed.sum()), int(consecutive.sum()))


def report(motion, source):
    lines = [f"Motion in the camera window (true velocities), {source}", "",
             "| x band [m] | detections | mean vx [m/s] | sd vx [m/s] | mean abs(vy) [m/s] |",
             "| --- | --- | --- | --- | --- |"]
    for b in motion.bands:
        lines.append(f"| {b.x_low:+.3f} | {b.detections} | {b.mean_vx:.4f} | {b.sd_vx:.4f} | {b.mean_abs_vy:.4f} |")
    lines.append("")
    if motion.bodies:
        q = {name: np.percentile(d, [25.0, 50.0, 75.0]) for name, d in (("vx", motion.dvx), ("vy", motion.dvy))}
        for name, (q1, median, q3) in q.items():
            lines.append(f"Change of {name} from a body's first to its last detection ({motion.bodies} bodies): "
                         f"median {median:+.4f} m/s, IQR {q3 - q1:.4f} m/s.")
    else:
        lines.append("No body was seen in two frames.")
    if motion.steps:
        lines.append(f"Velocity changed between consecutive frames in {motion.changed_steps} of {motion.steps} "
                     f"steps ({100.0 * motion.changed_steps / motion.steps:.1f} %).")
    return "\n".join(lines) + "\n"
