# SPDX-License-Identifier: GPL-3.0-or-later
"""The study's machine-readable summary (docs/results/table2.csv): one row per case, sorting
model and seed, read from a results folder as scripts/run-study fills it. A run that did not
finish keeps its row, with its status and empty scores: it is listed as missing, never
averaged in."""
import csv
import os

import numpy as np

from sorter_cases.records import read_run_record

from . import scoring
from .tables import read_table

COLUMNS = ("case", "model", "seed", "red_total", "red_ejected_pct", "blue_total", "blue_ejected_pct",
           "time_iqr_ms", "y_iqr_mm", "cpu_s", "shared_cpu_s", "stage", "status", "tracker")
# The sorting models and their names in the accuracy records (deviations.csv).
ACCURACY_NAMES = {"tracking": "tracking", "linescan": "line scan", "idealcv": "ideal CV"}


def recorded_deviations(path, model):
    """(time [ms], y [mm]) arrays of one model's deviations at the jets in a ground truth's
    deviations.csv (scripts/evaluate accuracy), or None where it holds none."""
    if not os.path.exists(path):
        return None
    times, ys = [], []
    for row in read_table(path, ("model", "time_ms", "y_mm"), numeric=("time_ms", "y_mm")):
        if row["model"] == model:
            times.append(row["time_ms"])
            ys.append(row["y_mm"])
    return (np.asarray(times), np.asarray(ys)) if times else None


def own_tracking_deviations(run, record, recording, bar_x=0.075):
    """(time [ms], y [mm]) arrays of a tracking flight stage's own tracker predictions (the
    replay that decided its valves, with whatever options it ran) against its ground truth's
    crossings of the jets' plane, the bodies known from the recording's truth file (the case's
    own frames: the ground truth's, or a crop of them). None for a live run (its camera keeps
    no truth file) or where a file is missing."""
    belt_stage = record.get("belt_stage")
    predictions = os.path.join(run, "tracker-predictions.csv")
    truth = os.path.join(recording, "truth.csv")
    if not belt_stage or not all(map(os.path.exists, (predictions, truth))):
        return None
    at_jets = scoring.first_crossings(os.path.join(belt_stage, "crossings.csv"), bar_x, dim="jets")
    by_body, _ = scoring.tracker_predictions(predictions, truth)
    d = scoring.deviations(by_body, at_jets)
    return (d.time_ms, d.y_mm) if d.time_ms.size else None


def model_deviations(results, case, model, seed):
    """(time [ms], y [mm]) deviations at the jets of one sorting model on one seed of a case:
    for a tracking flight stage those of its own replay, otherwise (and for a tracking run
    without its own) those of the seed's ground truth (results/<case>/<seed>/accuracy); None
    where neither exists."""
    run = os.path.join(results, f"{case}-{model}", str(seed))
    recording = os.path.join(results, case, str(seed))
    record = read_run_record(run) if model == "tracking" else None
    own = own_tracking_deviations(run, record, recording) if record else None
    return own or recorded_deviations(os.path.join(recording, "accuracy", "deviations.csv"), ACCURACY_NAMES[model])


def spreads(deviations):
    """(time IQR [ms], y IQR [mm]) of a (time, y) pair of deviations, or (None, None)."""
    if deviations is None:
        return None, None
    return scoring.box_stats(deviations[0]).iqr, scoring.box_stats(deviations[1]).iqr


def cpu_of(run_dir):
    """CPU seconds of a run-case run, or None when it has no finished record."""
    record = read_run_record(run_dir)
    return record.get("cpu_time_s") if record and record["status"] == "finished" else None


def shared_cpu(record):
    """CPU seconds of what a sorting run continued from and shares with its seed's other runs:
    the fork, and for a flight stage the ground truth (belt stage) with its fork. None where
    a part is unknown; 0 for a run from the start."""
    parts = []
    belt_stage = record.get("belt_stage")
    if belt_stage:
        truth = read_run_record(belt_stage)
        if truth is None:  # a cropped recording: its crop.json names the run that recorded it
            return None
        parts.append(cpu_of(belt_stage))
        variables = truth.get("variables", {})
    else:
        variables = record.get("variables", {})
    if variables.get("fork") == "read":
        parts.append(cpu_of(os.path.dirname(variables["fork_file"])))
    return None if None in parts else round(sum(parts), 1)


def tracker_options(tracker_record):
    """The tracker's mode and options as it ran, without the paths of its files: options read
    from an @FILE are spelled out, so a row says which tracker settings it used."""
    if not tracker_record:
        return ""
    words = tracker_record["command"].split()
    words = words[words.index("replay" if "replay" in words else "serve"):]
    mode, rest = words[0], words[2:]  # the mode, then its frames or exchange directory
    options, skip = [mode], False
    for word in rest:
        if skip:
            skip = False
        elif word in ("--predictions", "--commands", "--timeout"):
            skip = True
        elif word.startswith("@"):
            try:
                with open(word[1:]) as f:
                    options += [w for line in f for w in line.split("#", 1)[0].split()]
            except OSError:
                options.append(word)  # the file is gone: keep its name
        else:
            options.append(word)
    return " ".join(options)


def study_rows(results, cases, models, seeds):
    """The rows of every sorting run in `results` (results/<case>-<model>/<seed>) of these cases,
    models and seeds, with the prediction spreads of the seed's ground truth (results/<case>/<seed>);
    for a tracking flight stage, of its own replay."""
    rows = []
    for case in cases:
        for model in models:
            for seed in seeds:
                run = os.path.join(results, f"{case}-{model}", str(seed))
                record = read_run_record(run)
                if record is None:
                    continue
                row = dict(case=case, model=model, seed=seed, status=record["status"],
                           stage="staged" if record.get("belt_stage") else "live",
                           tracker=tracker_options(record.get("tracker")) if model == "tracking" else "")
                separation = os.path.join(run, "separation.csv")
                if record["status"] == "finished" and os.path.exists(separation):
                    q = scoring.sorting_quality(separation)
                    row.update(red_total=q.red, red_ejected_pct=q.correctly_ejected,
                               blue_total=q.blue, blue_ejected_pct=q.falsely_ejected,
                               red_ejected=q.red_rejected, blue_ejected=q.blue_rejected)  # counts: not in the CSV
                    replay = (record.get("tracker") or {}).get("cpu_time_s", 0.0)
                    if record.get("cpu_time_s") is not None:
                        row["cpu_s"] = round(record["cpu_time_s"] + replay, 1)
                    row["shared_cpu_s"] = shared_cpu(record)
                row["time_iqr_ms"], row["y_iqr_mm"] = spreads(model_deviations(results, case, model, seed))
                rows.append(row)
    return rows


def write_table(rows, path):
    """Writes the rows as CSV (COLUMNS; empty cells where a value is unknown)."""
    def cell(value, digits):
        return "" if value is None else f"{value:.{digits}f}" if isinstance(value, float) else str(value)
    digits = dict(red_ejected_pct=2, blue_ejected_pct=2, time_iqr_ms=4, y_iqr_mm=4, cpu_s=1, shared_cpu_s=1)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(COLUMNS)
        for row in rows:
            out.writerow([cell(row.get(c), digits.get(c, 0)) for c in COLUMNS])

