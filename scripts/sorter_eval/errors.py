# SPDX-License-Identifier: GPL-3.0-or-later
"""Why bodies were sorted wrongly: the valve openings around each body's flight through the
nozzle bar, and where its undisturbed flight path met the jet.

A valve that was open while a body crossed the bar plane and still did not eject it points at
the jet (the body met it away from its aim point, or too briefly); a valve that opened for
another body points at a shared jet (by-catch); no valve near a red body points at the
prediction. The flight path is the ballistic one from the belt end: where the body would have
met the jet had the jet not touched it."""
import math
import os
from dataclasses import dataclass

import numpy as np

from .flight import GRAVITY, JetAxis, jet_axis_from_geometry, read_geometry  # noqa: F401 (the errors' API)
from .scoring import first_crossings, ideal_cv_predictions
from .tables import InputError, read_table

# Classes: the key errors.csv writes, and the line errors.md writes.
OWN_OPEN = "own_open"
NEIGHBOUR_OPEN = "neighbour_open"
OWN_NEAR = "own_near"
NONE_NEAR = "none_near"
NO_CROSSING = "no_crossing"
CLASSES = {
    OWN_OPEN: "own valve open at the bar",
    NEIGHBOUR_OPEN: "only a neighbouring valve open at the bar",
    OWN_NEAR: "own valve open within the margin, not at the bar",
    NONE_NEAR: "no valve open near it",
    NO_CROSSING: "no forward belt-end crossing recorded",
}


@dataclass(frozen=True)
class NozzleBar:
    """Valve i covers y in [y_min + i pitch, y_min + (i + 1) pitch) (DESIGN §3)."""
    y_min: float = -0.09
    pitch: float = 0.01125
    valves: int = 16

    def valve(self, y):
        return min(self.valves - 1, max(0, math.floor((y - self.y_min) / self.pitch)))


def valve_openings(path):
    """valve -> sorted [(t_open, t_close)] from the tracker's command record
    (frame,nozzle,t_open,t_close) or sorter/predict's record (scheduled rows only)."""
    rows = read_table(path, ("nozzle", "t_open", "t_close"), numeric=("t_open", "t_close"))
    openings = {}
    for row in rows:
        if "scheduled" in row and row["scheduled"] != "1":
            continue
        try:
            valve = int(row["nozzle"])
        except ValueError:
            raise InputError(f"{path}:{row['_line']}: expected a valve index in column nozzle, "
                             f"found '{row['nozzle']}'") from None
        if row["t_close"] < row["t_open"]:
            raise InputError(f"{path}:{row['_line']}: expected t_close >= t_open, "
                             f"found {row['t_open']} .. {row['t_close']}")
        openings.setdefault(valve, []).append((row["t_open"], row["t_close"]))
    for intervals in openings.values():
        intervals.sort()
    return openings


def offset_to_opening(intervals, t):
    """Signed time from t to the nearest opening: 0 inside one, > 0 when the valve opened
    only after t, < 0 when it had closed before t; None without any opening."""
    best = None
    for t_open, t_close in intervals:
        d = 0.0 if t_open <= t <= t_close else (t_open - t if t < t_open else t_close - t)
        if best is None or abs(d) < abs(best):
            best = d
    return best


def is_open(intervals, t):
    return any(t_open <= t <= t_close for t_open, t_close in intervals)


@dataclass(frozen=True)
class BodyDiagnosis:
    id: int
    red: bool
    rejected: bool
    valve: int                # the valve over the body's undisturbed bar crossing (-1 without one)
    cls: str
    offset_ms: float          # signed time to the own valve's nearest opening (nan: never opened)
    aim_offset_mm: float      # undisturbed path at the bar plane minus the jet axis there (vertical)
    axis_in_opening: bool     # undisturbed path met the jet axis while the own valve was open

    @property
    def wrong(self):
        return self.red != self.rejected


def diagnose(separation_path, crossings_path, openings, jet, bar=NozzleBar(), bar_x=0.075,
             belt_end_x=0.0, margin=0.01, reject_color=1):
    """One BodyDiagnosis per body caught in a compartment. The bar crossing is that of the
    undisturbed path, straight on from the belt end (the ideal-CV model's: what a prediction
    aims at; the recorded crossing is already bent by the jet)."""
    belt_end = first_crossings(crossings_path, belt_end_x)
    undisturbed = ideal_cv_predictions(belt_end, bar_x, belt_end_x)
    jet_z_at_bar = jet.z_at(bar_x)
    out = []
    for row in read_table(separation_path, ("id", "color", "compartment")):
        if row["compartment"] not in ("accept", "reject"):
            continue
        try:
            body, color = int(row["id"]), int(row["color"])
        except ValueError:
            raise InputError(f"{separation_path}:{row['_line']}: expected whole numbers in id and color, "
                             f"found '{row['id']}', '{row['color']}'") from None
        red = color == reject_color
        rejected = row["compartment"] == "reject"
        if body not in undisturbed:  # no forward belt-end crossing
            out.append(BodyDiagnosis(body, red, rejected, -1, NO_CROSSING, float("nan"), float("nan"), False))
            continue
        start = belt_end[body]
        t_bar, y_bar = undisturbed[body]
        flight = t_bar - start.t
        valve = bar.valve(y_bar)
        own = openings.get(valve, [])
        offset = offset_to_opening(own, t_bar)
        if offset == 0.0:
            cls = OWN_OPEN
        elif any(is_open(openings.get(v, []), t_bar) for v in (valve - 1, valve + 1)):
            cls = NEIGHBOUR_OPEN
        elif offset is not None and abs(offset) <= margin:
            cls = OWN_NEAR
        else:
            cls = NONE_NEAR
        aim = (start.z + start.vz * flight - 0.5 * GRAVITY * flight ** 2 - jet_z_at_bar) * 1e3
        t_axis = jet.ballistic_crossing(belt_end_x, start.z, start.vx, start.vz)
        in_opening = t_axis is not None and is_open(own, start.t + t_axis)
        out.append(BodyDiagnosis(body, red, rejected, valve, cls,
                                 offset * 1e3 if offset is not None else float("nan"), aim, in_opening))
    return out


GROUPS = (("red, ejected", True, True), ("red, missed", True, False),
          ("blue, ejected (by-catch)", False, True), ("blue, kept", False, False))


def report(diagnoses, source, margin):
    """Markdown: bodies per group and class, then, for bodies whose own valve was open at the
    bar, where their undisturbed path met the jet."""
    def members(red, rejected, cls=None):
        return [d for d in diagnoses if d.red == red and d.rejected == rejected and (cls is None or d.cls == cls)]

    lines = [f"Valve openings around each caught body's bar crossing ({source}; margin {margin * 1e3:g} ms).", "",
             "| class | " + " | ".join(g[0] for g in GROUPS) + " |",
             "| --- |" + " --- |" * len(GROUPS)]
    for cls, label in CLASSES.items():
        counts = [len(members(red, rejected, cls)) for _, red, rejected in GROUPS]
        if any(counts):
            lines.append(f"| {label} | " + " | ".join(str(c) for c in counts) + " |")
    lines.append("| all | " + " | ".join(str(len(members(red, rejected))) for _, red, rejected in GROUPS) + " |")
    lines += ["", f"Bodies with their {CLASSES[OWN_OPEN]}: the undisturbed (ballistic) path from the belt end, against the jet axis.", "",
              "| group | n | path met the axis while the valve was open | vertical offset from the axis at the bar, median abs [mm] | p10 .. p90 [mm] |",
              "| --- | --- | --- | --- | --- |"]
    for label, red, rejected in GROUPS:
        hit = [d for d in members(red, rejected, OWN_OPEN) if math.isfinite(d.aim_offset_mm)]
        if not hit:
            continue
        aim = np.array([d.aim_offset_mm for d in hit])
        met = sum(d.axis_in_opening for d in hit)
        p10, p90 = np.percentile(aim, [10.0, 90.0])
        lines.append(f"| {label} | {len(hit)} | {met} ({100.0 * met / len(hit):.0f} %) | "
                     f"{np.median(np.abs(aim)):.1f} | {p10:+.1f} .. {p90:+.1f} |")
    return "\n".join(lines) + "\n"


def write_csv(diagnoses, path):
    """One row per body; an empty offset means: that valve never opened / no belt-end crossing."""
    number = lambda v: f"{v:.4f}" if math.isfinite(v) else ""  # noqa: E731
    with open(path, "w") as out:
        out.write("id,color,compartment,valve,class,offset_ms,aim_offset_mm,axis_in_opening\n")
        for d in diagnoses:
            out.write(f"{d.id},{'red' if d.red else 'blue'},{'reject' if d.rejected else 'accept'},{d.valve},"
                      f"{d.cls},{number(d.offset_ms)},{number(d.aim_offset_mm)},{int(d.axis_in_opening)}\n")


def run_files(run_dir):
    """The records of one scripts/run-case sorting run: separation, crossings, valve openings, geometry."""
    valves = [os.path.join(run_dir, name) for name in ("tracker-commands.csv", "predictions.csv")]
    found = [p for p in valves if os.path.exists(p)]
    if not found:
        raise InputError(f"{run_dir}: expected a valve record (tracker-commands.csv or predictions.csv): "
                         "a ground-truth run opens no valve")
    return (os.path.join(run_dir, "separation.csv"), os.path.join(run_dir, "crossings.csv"), found[0],
            os.path.join(run_dir, "geometry", "geometry.liggghts"))
