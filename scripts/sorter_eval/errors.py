# SPDX-License-Identifier: GPL-3.0-or-later
"""Why bodies were sorted wrongly: the valve openings around each body's crossing of the jets'
plane (the plane that holds the jets' axes, which every predictor times the openings for:
docs/separation.md), and where its undisturbed flight path met the jets.

A valve that was open while a body crossed the jets' plane and still did not eject it points at
the jet: the body passed below the outlets, beyond the bar's end, beside its valve's band
(straddling the closed neighbour's), or through the jet, which was too weak for it (or another body knocked it back:
the records cannot tell these two apart). A valve that opened for another body points at a
shared jet (by-catch); no valve near a red body points at the prediction. The flight path is
the ballistic one from the belt end: where the body would have met the jets had they not
touched it. For a flight stage (run-case --staged) the belt-end crossings are its ground
truth's, its bodies mapped to theirs by its release.csv."""
import math
import os
from dataclasses import dataclass

import numpy as np

from sorter_cases.records import RunRecordError, read_run_record
from .flight import GRAVITY, BeltFlight, JetAxis, jet_axis_from_geometry, read_geometry  # noqa: F401 (the errors' API)
from .scoring import first_crossings, ideal_cv_predictions
from .tables import InputError, read_table

# Classes: the key errors.csv writes, and the line errors.md writes.
OWN_OPEN = "own_open"
NEIGHBOUR_OPEN = "neighbour_open"
OWN_NEAR = "own_near"
NONE_NEAR = "none_near"
NO_CROSSING = "no_crossing"
CLASSES = {
    OWN_OPEN: "own valve open at the jets",
    NEIGHBOUR_OPEN: "only a neighbouring valve open at the jets",
    OWN_NEAR: "own valve open within the margin, not at the jets",
    NONE_NEAR: "no valve open near it",
    NO_CROSSING: "no forward belt-end crossing recorded",
}
# Where a body with its own valve open met the jets (the `met` column).
BELOW_OUTLETS = "below_outlets"
OFF_BAR = "off_bar"
BESIDE_BAND = "beside_band"
IN_JET = "in_jet"
MEETINGS = {
    BELOW_OUTLETS: "below the outlets (behind the jets' start)",
    OFF_BAR: "beyond the bar's end (in no valve's band)",
    BESIDE_BAND: "beside its valve's band (within the border margin of the neighbour's)",
    IN_JET: "in its valve's jet",
}


@dataclass(frozen=True)
class NozzleBar:
    """Valve i covers y in [y_min + i pitch, y_min + (i + 1) pitch) (docs/protocol.md, 'Valves')."""
    y_min: float
    pitch: float
    valves: int

    def valve(self, y):
        return min(self.valves - 1, max(0, math.floor((y - self.y_min) / self.pitch)))


def nozzle_bar_from_geometry(path):
    """The valves of a geometry.liggghts (geo_valves, geo_valve_y0, geo_valve_pitch); a geometry
    written before these were (16 valves of 11.25 mm from y = -0.09 m) gets those."""
    geo = read_geometry(path)
    return NozzleBar(geo.get("geo_valve_y0", -0.09), geo.get("geo_valve_pitch", 0.01125), int(geo.get("geo_valves", 16)))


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
    valve: int                # the valve over the body's undisturbed crossing of the jets' plane (-1 without)
    cls: str
    offset_ms: float          # signed time to the own valve's nearest opening (nan: never opened)
    aim_offset_mm: float      # undisturbed path at the bar plane minus the jet axis there (vertical)
    along_jet_mm: float       # where it meets the jets' plane, from the outlets along the jets (< 0: below)
    border_mm: float          # from there to the nearest border of its valve's band, across the belt
                              # (< 0: beyond the bar's end by that much)
    met: str                  # for OWN_OPEN: where it met the jets (MEETINGS), else ""

    @property
    def wrong(self):
        return self.red != self.rejected


def diagnose(separation_path, crossings_path, openings, jet, bar, bar_x=0.075,
             belt_end_x=0.0, margin=0.01, reject_color=1, border=0.002, source_ids=None):
    """One BodyDiagnosis per body caught in a compartment. The crossing of the jets' plane is that
    of the undisturbed path from the belt end (the ideal-CV model's: what a prediction aims at;
    the recorded crossing is already bent by the jet). source_ids maps a flight stage's bodies to
    its ground truth's, whose crossings `crossings_path` then holds."""
    belt_end = first_crossings(crossings_path, belt_end_x)
    undisturbed = ideal_cv_predictions(belt_end, bar_x, belt_end_x, BeltFlight(jet))
    jet_z_at_bar = jet.z_at(bar_x) if jet.dir_x else float("nan")
    length = math.hypot(jet.dir_x, jet.dir_z)
    out = []
    for row in read_table(separation_path, ("id", "color", "compartment")):
        if row["compartment"] not in ("accept", "reject"):
            continue
        try:
            body, color = int(row["id"]), int(row["color"])
        except ValueError:
            raise InputError(f"{separation_path}:{row['_line']}: expected whole numbers in id and color, "
                             f"found '{row['id']}', '{row['color']}'") from None
        if source_ids is not None:
            if body not in source_ids:
                raise InputError(f"{separation_path}:{row['_line']}: body {body} is not in the flight stage's "
                                 "release map")
            body = source_ids[body]
        red = color == reject_color
        rejected = row["compartment"] == "reject"
        nan = float("nan")
        if body not in undisturbed:  # no forward belt-end crossing
            out.append(BodyDiagnosis(body, red, rejected, -1, NO_CROSSING, nan, nan, nan, nan, ""))
            continue
        start = belt_end[body]
        t_jets, y_jets = undisturbed[body]
        valve = bar.valve(y_jets)
        own = openings.get(valve, [])
        offset = offset_to_opening(own, t_jets)
        if offset == 0.0:
            cls = OWN_OPEN
        elif any(is_open(openings.get(v, []), t_jets) for v in (valve - 1, valve + 1)):
            cls = NEIGHBOUR_OPEN
        elif offset is not None and abs(offset) <= margin:
            cls = OWN_NEAR
        else:
            cls = NONE_NEAR
        to_bar = (bar_x - belt_end_x) / start.vx
        aim = (start.z + start.vz * to_bar - 0.5 * GRAVITY * to_bar ** 2 - jet_z_at_bar) * 1e3
        s = t_jets - start.t
        x_meet, z_meet = belt_end_x + start.vx * s, start.z + start.vz * s - 0.5 * GRAVITY * s * s
        along = ((x_meet - jet.outlet_x) * jet.dir_x + (z_meet - jet.outlet_z) * jet.dir_z) / length
        lane = (y_jets - bar.y_min) - valve * bar.pitch
        to_border = min(lane, bar.pitch - lane)
        met = ""
        if cls == OWN_OPEN:
            met = (BELOW_OUTLETS if along < 0.0 else OFF_BAR if to_border < 0.0 else
                   BESIDE_BAND if to_border < border else IN_JET)
        out.append(BodyDiagnosis(body, red, rejected, valve, cls, offset * 1e3 if offset is not None else nan, aim,
                                 along * 1e3, to_border * 1e3, met))
    return out


GROUPS = (("red, ejected", True, True), ("red, missed", True, False),
          ("blue, ejected (by-catch)", False, True), ("blue, kept", False, False))


def report(diagnoses, source, margin):
    """Markdown: bodies per group and class, then, for bodies whose own valve was open at the
    jets, where their undisturbed path met them."""
    def members(red, rejected, cls=None):
        return [d for d in diagnoses if d.red == red and d.rejected == rejected and (cls is None or d.cls == cls)]

    lines = [f"Valve openings around each caught body's crossing of the jets' plane ({source}; margin {margin * 1e3:g} ms).", "",
             "| class | " + " | ".join(g[0] for g in GROUPS) + " |",
             "| --- |" + " --- |" * len(GROUPS)]
    for cls, label in CLASSES.items():
        counts = [len(members(red, rejected, cls)) for _, red, rejected in GROUPS]
        if any(counts):
            lines.append(f"| {label} | " + " | ".join(str(c) for c in counts) + " |")
    lines.append("| all | " + " | ".join(str(len(members(red, rejected))) for _, red, rejected in GROUPS) + " |")
    lines += ["", f"Bodies with their {CLASSES[OWN_OPEN]}: where the undisturbed (ballistic) path from the belt end "
              "met the jets' plane.", "",
              "| group | n | " + " | ".join(MEETINGS.values()) +
              " | from the outlets along the jets, median [mm] | vertical offset from the aim point at the bar, median abs [mm] |",
              "| --- | --- |" + " --- |" * len(MEETINGS) + " --- | --- |"]
    for label, red, rejected in GROUPS:
        hit = [d for d in members(red, rejected, OWN_OPEN) if math.isfinite(d.along_jet_mm)]
        if not hit:
            continue
        counts = " | ".join(str(sum(d.met == m for d in hit)) for m in MEETINGS)
        aim = [abs(d.aim_offset_mm) for d in hit if math.isfinite(d.aim_offset_mm)]
        lines.append(f"| {label} | {len(hit)} | {counts} | {np.median([d.along_jet_mm for d in hit]):.1f} | "
                     f"{np.median(aim) if aim else float('nan'):.1f} |")
    return "\n".join(lines) + "\n"


def write_csv(diagnoses, path):
    """One row per body; an empty offset means: that valve never opened / no belt-end crossing."""
    number = lambda v: f"{v:.4f}" if math.isfinite(v) else ""  # noqa: E731
    with open(path, "w") as out:
        out.write("id,color,compartment,valve,class,offset_ms,aim_offset_mm,along_jet_mm,border_mm,met\n")
        for d in diagnoses:
            out.write(f"{d.id},{'red' if d.red else 'blue'},{'reject' if d.rejected else 'accept'},{d.valve},"
                      f"{d.cls},{number(d.offset_ms)},{number(d.aim_offset_mm)},{number(d.along_jet_mm)},"
                      f"{number(d.border_mm)},{d.met}\n")


def run_files(run_dir):
    """The records of one scripts/run-case sorting run: separation, crossings, valve openings,
    geometry, and for a flight stage {its body: the ground truth's} (else None)."""
    valves = [os.path.join(run_dir, name) for name in ("tracker-commands.csv", "valve-commands.csv", "predictions.csv")]
    found = [p for p in valves if os.path.exists(p)]
    if not found:
        raise InputError(f"{run_dir}: expected a valve record (tracker-commands.csv, valve-commands.csv or "
                         "predictions.csv): a ground-truth run opens no valve")
    crossings, source_ids = os.path.join(run_dir, "crossings.csv"), None
    try:
        record = read_run_record(run_dir)
    except RunRecordError as e:
        raise InputError(str(e)) from None
    if record and record.get("belt_stage"):
        crossings = os.path.join(record["belt_stage"], "crossings.csv")
        release = os.path.join(run_dir, "release.csv")
        source_ids = {int(r["id"]): int(r["source_id"]) for r in read_table(release, ("id", "source_id"))}
    return (os.path.join(run_dir, "separation.csv"), crossings, found[0],
            os.path.join(run_dir, "geometry", "geometry.liggghts"), source_ids)
