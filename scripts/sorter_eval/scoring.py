# SPDX-License-Identifier: GPL-3.0-or-later
"""Deviations of the three prediction models at the jets and the sorting quality (the paper's
models and scores; the jets' plane: docs/separation.md). Deviation = actual - predicted: time in ms, y in mm."""
from dataclasses import dataclass

import numpy as np

from .flight import BeltFlight, vertical_plane
from .tables import InputError, read_table

CROSSING_COLUMNS = ("id", "color", "dim", "plane", "direction", "t", "y", "z", "vx", "vy", "vz")
TRACKER_COLUMNS = ("track", "color", "t_bar", "y_bar", "last_frame", "last_row")
TRUTH_COLUMNS = ("frame", "row", "id")


@dataclass(frozen=True)
class Crossing:
    t: float
    y: float
    vx: float
    vy: float
    color: int
    z: float
    vz: float


def first_crossings(path, plane_x, tolerance=1e-9, dim="x"):
    """id -> the first forward crossing of the plane x = plane_x in a sorter/crossings CSV, or with
    dim="jets" of the jets' plane recorded at bar x = plane_x."""
    found = {}
    for row in read_table(path, CROSSING_COLUMNS, numeric=("plane", "direction", "t", "y", "z", "vx", "vy", "vz")):
        if row["dim"] != dim or abs(row["plane"] - plane_x) > tolerance or row["direction"] <= 0:
            continue
        body = int(row["id"])
        if body not in found or row["t"] < found[body].t:
            found[body] = Crossing(row["t"], row["y"], row["vx"], row["vy"], int(row["color"]), row["z"], row["vz"])
    return found


def mean_belt_end_speed(belt_end):
    """v_pr of the line-scan model: the mean x velocity at the belt end over all particles."""
    if not belt_end:
        raise InputError("no belt-end crossings: cannot form the line-scan speed v_pr")
    return float(np.mean([c.vx for c in belt_end.values()]))


def line_scan_predictions(belt_end, v_pr, bar_x, belt_end_x=0.0, flight=None):
    """Every body on the mean flight path at v_pr from the release height to the jets' plane
    (`flight`, a BeltFlight; default the vertical plane x = bar_x: the paper's
    t = t0 + (bar - belt end) / v_pr), y = y0."""
    flight = flight or BeltFlight(vertical_plane(bar_x))
    s = flight.jet.ballistic_crossing(belt_end_x, flight.release_z, v_pr, 0.0)
    if s is None:
        raise InputError(f"the mean flight path at v_pr = {v_pr} m/s never meets the jets' plane")
    return {body: (c.t + s, c.y) for body, c in belt_end.items()}


def ideal_cv_predictions(belt_end, bar_x, belt_end_x=0.0, flight=None):
    """Each particle's own centre and velocity at the belt end, in free fall to the jets' plane
    (default the vertical plane x = bar_x: the paper's t = t0 + (bar - belt end) / vx)."""
    flight = flight or BeltFlight(vertical_plane(bar_x))
    out = {}
    for body, c in belt_end.items():
        if c.vx <= 0.0:
            continue  # a body that crossed backwards never reaches the jets
        s = flight.jet.ballistic_crossing(belt_end_x, c.z, c.vx, c.vz)
        if s is not None:
            out[body] = (c.t + s, c.y + c.vy * s)
    return out


def tracker_predictions(predictions_path, truth_path):
    """Tracker predictions keyed by the particle that made each track's last measurement.
    Returns (id -> [(t_bar, y_bar), ...], number of predictions that could not be attributed)."""
    truth = {}
    for row in read_table(truth_path, TRUTH_COLUMNS):
        truth[(int(row["frame"]), int(row["row"]))] = int(row["id"])
    by_body = {}
    unattributed = 0
    for row in read_table(predictions_path, TRACKER_COLUMNS, numeric=("t_bar", "y_bar")):
        key = (int(row["last_frame"]), int(row["last_row"]))
        if key not in truth:
            unattributed += 1
            continue
        by_body.setdefault(truth[key], []).append((row["t_bar"], row["y_bar"]))
    return by_body, unattributed


@dataclass
class Deviations:
    ids: np.ndarray
    time_ms: np.ndarray
    y_mm: np.ndarray
    predicted: int        # particles with a prediction
    without_truth: int    # predicted particles that never crossed the bar (lost, or blown away)
    repeated: int         # extra predictions for a particle already predicted (a broken track)


def deviations(predictions, truth):
    """predictions: id -> (t, y) or id -> [(t, y), ...]; truth: id -> Crossing at the bar.
    Every prediction of a particle is scored: a track that broke into two counts twice."""
    ids, dt, dy = [], [], []
    without_truth = repeated = 0
    for body, value in sorted(predictions.items()):
        values = value if isinstance(value, list) else [value]
        repeated += len(values) - 1
        if body not in truth:
            without_truth += 1
            continue
        actual = truth[body]
        for t, y in values:
            ids.append(body)
            dt.append((actual.t - t) * 1e3)
            dy.append((actual.y - y) * 1e3)
    return Deviations(np.array(ids, dtype=int), np.array(dt), np.array(dy), len(predictions), without_truth, repeated)


@dataclass(frozen=True)
class BoxStats:
    n: int
    median: float
    q1: float
    q3: float
    whisker_low: float
    whisker_high: float
    outliers: int

    @property
    def iqr(self):
        return self.q3 - self.q1


def box_stats(values):
    """The paper's box plot: median, quartiles, whiskers to the last point within 1.5 IQR."""
    v = np.sort(np.asarray(values, dtype=float))
    if v.size == 0:
        raise InputError("no deviations to summarise: no particle has both a prediction and a bar crossing")
    q1, median, q3 = np.percentile(v, [25.0, 50.0, 75.0])
    low_fence, high_fence = q1 - 1.5 * (q3 - q1), q3 + 1.5 * (q3 - q1)
    inside = v[(v >= low_fence) & (v <= high_fence)]
    return BoxStats(int(v.size), float(median), float(q1), float(q3), float(inside[0]), float(inside[-1]),
                    int(v.size - inside.size))


SEPARATION_COLUMNS = ("id", "color", "compartment")


@dataclass(frozen=True)
class SortingQuality:
    red: int
    blue: int
    red_rejected: int
    blue_rejected: int
    red_lost: int       # red bodies that left the simulation box uncaught (blown out of it)
    blue_lost: int
    in_machine: int     # bodies still on the machine at the end of the run

    @property
    def correctly_ejected(self):
        """% of the caught red (reject-class) particles in the reject compartment."""
        return 100.0 * self.red_rejected / self.red if self.red else float("nan")

    @property
    def falsely_ejected(self):
        """% of blue particles in the reject compartment (by-catch)."""
        return 100.0 * self.blue_rejected / self.blue if self.blue else float("nan")


def sorting_quality(separation_path, reject_color=1):
    """Counts by colour and compartment of a sorter/separation CSV. Bodies that left the box
    without being caught ("lost": a strong jet can blow a particle out of the simulated
    volume) are counted apart, not guessed into a compartment."""
    counts = {}
    for row in read_table(separation_path, SEPARATION_COLUMNS):
        compartment = row["compartment"]
        if compartment not in ("accept", "reject", "lost", "machine"):
            raise InputError(f"{separation_path}:{row['_line']}: expected compartment accept, reject, lost or machine, "
                             f"found '{compartment}'")
        key = ("red" if int(row["color"]) == reject_color else "blue", compartment)
        counts[key] = counts.get(key, 0) + 1
    n = lambda colour, *where: sum(counts.get((colour, w), 0) for w in where)  # noqa: E731
    return SortingQuality(red=n("red", "accept", "reject"), blue=n("blue", "accept", "reject"),
                          red_rejected=n("red", "reject"), blue_rejected=n("blue", "reject"),
                          red_lost=n("red", "lost"), blue_lost=n("blue", "lost"),
                          in_machine=n("red", "machine") + n("blue", "machine"))


def wilson_interval(successes, n, z=1.959964):
    """The 95 % (z = 1.96) Wilson score interval of a binomial share successes / n, in %: it
    stays inside 0 .. 100 and holds its level for the demo's few bodies, where the normal
    approximation does not. (nan, nan) for n = 0."""
    if n == 0:
        return float("nan"), float("nan")
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return 100.0 * max(0.0, centre - half), 100.0 * min(1.0, centre + half)


def separation_verdicts(pooled):
    """pooled: {model: (red ejected, red, blue ejected, blue)} over the runs of one case.
    Returns markdown: each model's shares with their 95 % Wilson intervals, and for each pair of
    models whether their correctly ejected shares are told apart (intervals that do not overlap)."""
    lines = ["| model | correctly ejected [%] | 95 % interval | falsely ejected [%] | 95 % interval |",
             "| --- | --- | --- | --- | --- |"]
    interval = {}
    for model, (red_rejected, red, blue_rejected, blue) in pooled.items():
        interval[model] = wilson_interval(red_rejected, red)
        blue_interval = wilson_interval(blue_rejected, blue)
        lines.append(f"| {model} | {100.0 * red_rejected / red:.1f} ({red_rejected} of {red}) | "
                     f"{interval[model][0]:.1f} .. {interval[model][1]:.1f} | "
                     f"{100.0 * blue_rejected / blue:.1f} ({blue_rejected} of {blue}) | "
                     f"{blue_interval[0]:.1f} .. {blue_interval[1]:.1f} |" if red and blue else f"| {model} | - | - | - | - |")
    models = [m for m in pooled if pooled[m][1]]
    verdicts = []
    for i, a in enumerate(models):
        for b in models[i + 1:]:
            (a_lo, a_hi), (b_lo, b_hi) = interval[a], interval[b]
            apart = a_hi < b_lo or b_hi < a_lo
            verdicts.append(f"- {a} and {b}: " + ("told apart (the intervals do not overlap)" if apart else
                                                  "not told apart: the intervals overlap, these bodies are too few "
                                                  "to separate the two models (the full-size cases: "
                                                  "docs/benchmarks.md)"))
    return "\n".join(lines + [""] + verdicts) + "\n"


def sorting_report(paths, qualities):
    """The markdown table of `evaluate sorting`: one row per run (seed), then the mean and
    the standard deviation over the runs."""
    lines = ["| run | red caught | blue caught | correctly ejected [%] (95 % interval) | falsely ejected [%] (95 % interval) | red / blue lost | still on machine |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for path, q in zip(paths, qualities):
        red, blue = wilson_interval(q.red_rejected, q.red), wilson_interval(q.blue_rejected, q.blue)
        lines.append(f"| {path} | {q.red} | {q.blue} | {q.correctly_ejected:.1f} ({red[0]:.0f} .. {red[1]:.0f}) | "
                     f"{q.falsely_ejected:.1f} ({blue[0]:.0f} .. {blue[1]:.0f}) | {q.red_lost} / {q.blue_lost} | {q.in_machine} |")
    correct = np.array([q.correctly_ejected for q in qualities])
    false = np.array([q.falsely_ejected for q in qualities])
    spread = (lambda a: f"{a.mean():.1f} ± {a.std(ddof=1):.1f}") if len(qualities) > 1 else (lambda a: f"{a.mean():.1f}")
    lines.append(f"| mean ± sd over {len(qualities)} | | | {spread(correct)} | {spread(false)} | | |")
    lines.append("\nShares are of the particles caught in a compartment; \"lost\" ones left the simulated volume "
                 "uncaught (blown out of it by a jet, or off the machine) and are listed apart.")
    return "\n".join(lines) + "\n"
