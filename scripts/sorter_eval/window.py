# SPDX-License-Identifier: GPL-3.0-or-later
"""How far the bodies in the camera window are from moving at constant velocity, from the
camera's truth file (frame,row,id,x,y,vx,vy; the true velocity at each frame).

A constant-velocity prediction is as good as that assumption: a body still speeding up
towards the belt's speed, or whose velocity jumps at collisions, is predicted from
measurements that describe an earlier motion, and a longer window holds more of them.
"""
import os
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
    settled: np.ndarray   # per body seen twice: detections since its velocity last changed, at its last one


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
    # Any two successive detections of a body, a gap between them or not, for how long it has moved unchanged.
    differs = same_body & ((np.abs(np.diff(vx)) > velocity_tolerance) | (np.abs(np.diff(vy)) > velocity_tolerance))
    last_change = np.maximum.accumulate(np.where(np.r_[True, differs | ~same_body], np.arange(body.size), 0))
    settled = ends - last_change[ends]
    return WindowMotion(bands, int(seen_twice.sum()), vx[ends[seen_twice]] - vx[starts[seen_twice]],
                        vy[ends[seen_twice]] - vy[starts[seen_twice]], int(changed.sum()), int(consecutive.sum()),
                        settled[seen_twice])


def frame_times(frames_dir):
    """frame number -> time [s] from a sorter/camera frame directory (each file's `frame` and
    `time` lines, docs/protocol.md)."""
    times = {}
    try:
        names = sorted(n for n in os.listdir(frames_dir) if n.startswith("frame_") and n.endswith(".txt"))
    except OSError as e:
        raise InputError(f"{frames_dir}: cannot list the frames: {e.strerror}") from None
    for name in names:
        path = os.path.join(frames_dir, name)
        with open(path) as f:
            head = [f.readline().split() for _ in range(2)]
        if len(head[0]) != 2 or head[0][0] != "frame" or len(head[1]) != 2 or head[1][0] != "time":
            raise InputError(f"{path}:1: expected 'frame N' and 'time T' lines, found {head}")
        try:
            times[int(head[0][1])] = float(head[1][1])
        except ValueError:
            raise InputError(f"{path}:1: expected 'frame N' and 'time T' with numbers, found {head}") from None
    if not times:
        raise InputError(f"{frames_dir}: no frame_*.txt files")
    return times


def told_jumps_deviations(truth_path, times, at_plane, plane_x, noise, seed=1, velocity_tolerance=1e-6):
    """Time deviations [ms] (actual - predicted) at the vertical plane x = plane_x of a filter
    that is told, from the truth file, when each body's vx changed and by how much: a
    constant-velocity Kalman filter on (x, vx) with no process noise, whose velocity variance
    grows by the square of the change at the step in which it happened (the jump at an instant
    uniform in the step: position variance dv^2 dt^2 / 3), fed the true centres plus Gaussian
    noise of sd `noise` [m] (rng seed `seed`) and started diffuse; it predicts from its state at
    the body's last detection in a straight line, as the tracker does towards vertical jets.
    What it reaches is what a tracker that sees positions only could hope for at best with a
    linear filter; ids: the bodies with a crossing in at_plane (scoring.first_crossings)."""
    rows = read_table(truth_path, TRUTH_COLUMNS, numeric=("x", "vx"))
    rng = np.random.default_rng(seed)
    r = max(noise, 1e-9) ** 2
    by_body = {}
    for row in rows:
        frame = int(row["frame"])
        if frame not in times:
            raise InputError(f"{truth_path}: frame {frame} is not in the frame directory")
        by_body.setdefault(int(row["id"]), []).append((times[frame], row["x"], row["vx"]))
    ids, deviations = [], []
    for body, track in sorted(by_body.items()):
        if body not in at_plane or len(track) < 2:
            continue
        track.sort()
        x, v = track[0][1] + rng.normal(0.0, noise) if noise > 0 else track[0][1], 0.0
        pxx, pxv, pvv = r, 0.0, 1e4  # diffuse in velocity
        for (t0, _, v0), (t1, x1, v1) in zip(track, track[1:]):
            dt = t1 - t0
            x += v * dt
            pxx, pxv = pxx + 2.0 * dt * pxv + dt * dt * pvv, pxv + dt * pvv
            jump = v1 - v0
            if abs(jump) > velocity_tolerance:
                pxx, pxv, pvv = pxx + jump * jump * dt * dt / 3.0, pxv + jump * jump * dt / 2.0, pvv + jump * jump
            z = x1 + (rng.normal(0.0, noise) if noise > 0 else 0.0)
            s = pxx + r
            kx, kv = pxx / s, pxv / s
            innovation = z - x
            x, v = x + kx * innovation, v + kv * innovation
            pxx, pxv, pvv = (1 - kx) * pxx, (1 - kx) * pxv, pvv - kv * pxv
        if not v > 0:
            continue
        ids.append(body)
        deviations.append((at_plane[body].t - (track[-1][0] + (plane_x - x) / v)) * 1e3)
    return ids, np.array(deviations)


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
    if motion.bodies:
        q1, median, q3 = np.percentile(motion.settled, [25.0, 50.0, 75.0])
        lines.append(f"Detections since a body's velocity last changed, at its last detection: median {median:g}, "
                     f"quartiles {q1:g} and {q3:g}; {np.mean(motion.settled <= 3) * 100:.1f} % of the bodies within 3.")
    return "\n".join(lines) + "\n"
