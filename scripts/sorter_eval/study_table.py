# SPDX-License-Identifier: GPL-3.0-or-later
"""The study's machine-readable summary (docs/results/table2.csv): one row per case, sorting
model and seed, read from a results folder as scripts/run-study fills it. A run that did not
finish keeps its row, with its status and empty scores: it is listed as missing, never
averaged in."""
import csv
import math
import os
from dataclasses import dataclass

import numpy as np

from sorter_cases.catalogue import VARIATIONS, table2_factors
from sorter_cases.records import fork_continued_from, read_run_record, recorded_cpu

from . import scoring
from .tables import InputError, read_table

COLUMNS = ("case", "model", "seed", "red_total", "red_ejected_pct", "blue_total", "blue_ejected_pct",
           "time_iqr_ms", "y_iqr_mm", "cpu_s", "shared_cpu_s", "stage", "status", "tracker")
# The columns that hold numbers: whole ones, and real ones with the decimals write_table gives them.
INTEGER_COLUMNS = ("seed", "red_total", "blue_total")
REAL_DIGITS = dict(red_ejected_pct=2, blue_ejected_pct=2, time_iqr_ms=4, y_iqr_mm=4, cpu_s=1, shared_cpu_s=1)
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
    """CPU seconds of a run-case run with every part it ran in, or None when it has no finished
    record or a part's CPU time is unknown (a part killed before it could record it)."""
    record = read_run_record(run_dir)
    if record is None or record["status"] != "finished":
        return None
    seconds, complete = recorded_cpu(record)
    return seconds if complete else None


def shared_cpu(record, run_dir):
    """CPU seconds of what the sorting run in run_dir continued from and shares with its seed's
    other runs: the fork, and for a flight stage the ground truth (belt stage) with its fork.
    None where a part is unknown; 0 for a run from the start."""
    parts = []
    belt_stage = record.get("belt_stage")
    if belt_stage:
        truth = read_run_record(belt_stage)
        if truth is None:  # a cropped recording: its crop.json names the run that recorded it
            return None
        parts.append(cpu_of(belt_stage))
        fork_file = fork_continued_from(truth, belt_stage)
    else:
        fork_file = fork_continued_from(record, run_dir)
    if fork_file:
        parts.append(cpu_of(os.path.dirname(fork_file)))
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
                    row["shared_cpu_s"] = shared_cpu(record, run)
                row["time_iqr_ms"], row["y_iqr_mm"] = spreads(model_deviations(results, case, model, seed))
                rows.append(row)
    return rows


def write_table(rows, path):
    """Writes the rows as CSV (COLUMNS; empty cells where a value is unknown)."""
    def cell(value, digits):
        return "" if value is None else f"{value:.{digits}f}" if isinstance(value, float) else str(value)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(COLUMNS)
        for row in rows:
            out.writerow([cell(row.get(c), REAL_DIGITS.get(c, 0)) for c in COLUMNS])


def read_rows(path):
    """The rows of a table written by write_table (docs/results/table2.csv), numbers as numbers
    and empty numeric cells left out, as study_rows makes them; a bad cell is named by file and
    line."""
    rows = []
    for line in read_table(path, COLUMNS):
        row = {}
        for column in COLUMNS:
            text = line[column]
            if column not in INTEGER_COLUMNS and column not in REAL_DIGITS:
                row[column] = text
            elif text != "":
                try:
                    value = int(text) if column in INTEGER_COLUMNS else float(text)
                except ValueError:
                    value = None
                if value is None or (column in REAL_DIGITS and not math.isfinite(value)):
                    kind = "a whole number" if column in INTEGER_COLUMNS else "a finite number"
                    raise InputError(f"{path}:{line['_line']}: expected {kind} or nothing in column {column}, "
                                     f"found '{text}'")
                row[column] = value
        for column in ("case", "model", "status"):
            if not row[column]:
                raise InputError(f"{path}:{line['_line']}: expected a {column}, found an empty cell")
        if row["model"] not in ACCURACY_NAMES:
            raise InputError(f"{path}:{line['_line']}: expected model {', '.join(ACCURACY_NAMES)}, "
                             f"found '{row['model']}'")
        rows.append(row)
    return rows


def merged_rows(kept, new):
    """The rows of both tables, a row of `new` replacing the row of `kept` with the same case,
    model and seed (a study run in parts, on several machines or again), in the order of the
    catalogue's cases, the models and the seeds."""
    key = lambda row: (row["case"], row["model"], row["seed"])  # noqa: E731
    rows = {key(row): row for row in kept}
    rows.update((key(row), row) for row in new)
    cases, models = list(VARIATIONS), list(ACCURACY_NAMES)
    order = lambda k: (cases.index(k[0]) if k[0] in cases else len(cases), k[0], models.index(k[1]), k[2])  # noqa: E731
    return [rows[k] for k in sorted(rows, key=order)]


@dataclass(frozen=True)
class RowShares:
    """A finished row's sorting shares, as plots.sorting_bars reads a SortingQuality's."""
    correctly_ejected: float
    falsely_ejected: float


def sorting_runs(rows):
    """runs(case) for factor_figures from table rows: {model name: [RowShares per finished
    seed]}; a row that did not finish (no scores) is left out, never averaged in."""
    def runs(case):
        shares = {}
        for model, name in ACCURACY_NAMES.items():
            scored = finished_shares(rows, case, model)
            if scored:
                shares[name] = [RowShares(red, blue) for _, red, blue in scored]
        return shares
    return runs


def factor_figures(runs, kind):
    """[(file name, axis label, [(level text, runs(case))])]: one figure per Table 2 parameter
    of which two levels or more have runs (runs(case) not empty), as the paper's figures 12 to
    21; the base case (or the demo) alone when it is in no figure. Files are kind-VARIABLE.png."""
    figures, shown = [], set()
    for reduced in (False, True):
        for variable, label, levels in table2_factors(reduced):
            present = [(case, text, r) for case, text in levels if (r := runs(case))]
            if len(present) > 1:
                prefix = "demo-" if reduced else ""
                figures.append((f"{kind}-{prefix}{variable}.png", label, [(text, r) for _, text, r in present]))
                shown.update(case for case, _, _ in present)
    for case in ("base", "demo"):
        if case not in shown and runs(case):
            figures.append((f"{kind}-{case}.png", case, [(case, runs(case))]))
    return figures


def mean_and_sd(values):
    """'m ± s' (sd over the seeds, n - 1) of one or more shares [%]; one value alone."""
    return f"{np.mean(values):.1f} ± {np.std(values, ddof=1):.1f}" if len(values) > 1 else f"{values[0]:.1f}"


def finished_shares(rows, case, model):
    """[(seed, red ejected %, blue ejected %)] of the finished rows of one case and model."""
    return sorted((r["seed"], r["red_ejected_pct"], r["blue_ejected_pct"]) for r in rows
                  if r["case"] == case and r["model"] == model and r["status"] == "finished"
                  and "red_ejected_pct" in r and "blue_ejected_pct" in r)


def status_table(rows):
    """Markdown: per Table 2 case the seeds finished and each model's red ejected (mean ± sd
    over the seeds), with tracking's by-catch; a case without finished rows 'not run yet'."""
    lines = ["| case | seeds | tracking | line scan | ideal CV | by-catch (tracking) |",
             "| --- | --- | ---: | ---: | ---: | ---: |"]
    for case in VARIATIONS:
        shares = {model: finished_shares(rows, case, model) for model in ACCURACY_NAMES}
        if not any(shares.values()):
            lines.append(f"| {case} | - | not run yet | | | |")
            continue
        seeds = sorted({seed for runs in shares.values() for seed, _, _ in runs})
        cells = [mean_and_sd([red for _, red, _ in shares[m]]) if shares[m] else "-" for m in ACCURACY_NAMES]
        by_catch = f"{np.mean([blue for _, _, blue in shares['tracking']]):.1f}" if shares["tracking"] else "-"
        lines.append(f"| {case} | {', '.join(map(str, seeds))} | " + " | ".join(cells) + f" | {by_catch} |")
    return lines


def seed_table(rows):
    """Markdown: one line per case and model with finished rows, each seed's red and blue
    ejected and the red's mean ± sd."""
    lines = ["| case | model | seeds | red ejected [%] (mean ± sd) | blue ejected [%] |", "| --- | --- | --- | --- | --- |"]
    for case in VARIATIONS:
        for model, name in ACCURACY_NAMES.items():
            runs = finished_shares(rows, case, model)
            if runs:
                seeds, reds, blues = zip(*runs)
                lines.append(f"| {case} | {name} | {', '.join(map(str, seeds))} | "
                             f"{', '.join(f'{v:.1f}' for v in reds)} ({mean_and_sd(reds)}) | "
                             f"{', '.join(f'{v:.1f}' for v in blues)} |")
    return lines
