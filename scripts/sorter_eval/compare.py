# SPDX-License-Identifier: GPL-3.0-or-later
"""Two results folders' sorting runs of one case against each other (staged against whole runs,
two builds, two settings): per model the caught red and blue bodies ejected in each, pooled over
the seeds, with 95 % Wilson intervals and Fisher's exact test of the two shares; per seed the
bodies whose belt stage the two runs share (their belt-end crossings agree), whether those
ended in the same compartment and which red ones only one run ejected (pooled: the exact
McNemar test, for two flight stages of one ground truth the test that pairs every body), and
whether the bodies after the divergence left the belt alike (Kolmogorov-Smirnov); the CPU time
of each run."""
import json
import os
from dataclasses import dataclass

import numpy as np

from scipy.stats import binomtest, fisher_exact, ks_2samp

from sorter_cases.records import recorded_cpu

from .scoring import first_crossings, sorting_quality, wilson_interval
from .tables import InputError, read_table

# Belt-end crossings that agree to this in t [s], y and z [m] are of one belt stage.
SHARED_TOLERANCE = 1e-7


@dataclass(frozen=True)
class SeedComparison:
    seed: int
    shared: int           # bodies whose belt-end crossing agrees in both runs
    same_compartment: int  # of those, the bodies caught in the same compartment by both
    red_only: tuple       # of those, red bodies that only the first / only the second run ejected
    last_shared: float    # the latest belt-end time among them [s] (nan when none)
    cpu: tuple            # run_cpu of the two runs: (CPU seconds or None, complete)
    # The bodies after the divergence (not shared), at the belt end: Kolmogorov-Smirnov p of the
    # two runs' height, vx and vz there, and the second run's mean and median vx less the
    # first's [m/s].
    after_divergence_p: tuple
    after_divergence_dvx: float
    after_divergence_median_dvx: float
    backward: tuple       # crossings of the belt end upstream (x = 0, -x) in each run's belt stage


@dataclass(frozen=True)
class ModelComparison:
    model: str
    seeds: list
    counts: tuple  # per folder (red ejected, red caught, blue ejected, blue caught), pooled
    p_red: float   # Fisher's exact test, two-sided, of the red shares
    p_blue: float
    per_seed: list  # SeedComparison
    p_paired: float  # exact McNemar test of the red bodies ejected by one run only, seeds pooled


def run_record(run_dir):
    path = os.path.join(run_dir, "run.json")
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        return None
    except json.JSONDecodeError as e:
        raise InputError(f"{path}:{e.lineno}: not a run record ({e.msg})") from None


def outcomes(run_dir):
    """(belt-end crossings {id: (t, y, z, vx, vz)}, {id: (compartment, colour)}, the number of
    upstream crossings of the belt end) of one sorting run,
    both keyed by the bodies' ids in the belt stage: a flight stage's own ids are mapped back
    through its release.csv, and its belt-end crossings are its ground truth's (run.json's
    belt_stage)."""
    record = run_record(run_dir) or {}
    separation = read_table(os.path.join(run_dir, "separation.csv"), ("id", "color", "compartment"), numeric=("color",))
    belt_stage = record.get("belt_stage")
    if belt_stage:
        release = {r["id"]: r["source_id"] for r in read_table(os.path.join(run_dir, "release.csv"), ("id", "source_id"))}
        missing = [r["id"] for r in separation if r["id"] not in release]
        if missing:
            raise InputError(f"{os.path.join(run_dir, 'release.csv')}: no source id for bodies {', '.join(missing[:5])}")
        compartments = {int(release[r["id"]]): (r["compartment"], r["color"]) for r in separation}
        crossings_path = os.path.join(belt_stage, "crossings.csv")
    else:
        compartments = {int(r["id"]): (r["compartment"], r["color"]) for r in separation}
        crossings_path = os.path.join(run_dir, "crossings.csv")
    belt_end = {body: (c.t, c.y, c.z, c.vx, c.vz) for body, c in first_crossings(crossings_path, 0.0).items()}
    backward = sum(1 for r in read_table(crossings_path, ("dim", "plane", "direction"), numeric=("plane", "direction"))
                   if r["dim"] == "x" and r["plane"] == 0.0 and r["direction"] < 0)
    return belt_end, compartments, backward


def run_cpu(run_dir):
    """(CPU seconds, complete) of a run (records.recorded_cpu)."""
    return recorded_cpu(run_record(run_dir))


def finished(run_dir):
    record = run_record(run_dir)
    return record is not None and record.get("status") == "finished"


def compare_seed(seed, dirs, reject_color=1):
    (ends_a, comp_a, back_a), (ends_b, comp_b, back_b) = outcomes(dirs[0]), outcomes(dirs[1])
    shared = [body for body, c in ends_a.items() if body in ends_b and body in comp_a and body in comp_b
              and all(abs(x - y) <= SHARED_TOLERANCE for x, y in zip(c[:3], ends_b[body][:3]))]
    cpu = tuple(run_cpu(d) for d in dirs)
    after = [np.array([c for body, c in ends.items() if body not in shared]).reshape(-1, 5) for ends in (ends_a, ends_b)]
    if min(len(a) for a in after) >= 2:
        p = tuple(ks_2samp(after[0][:, k], after[1][:, k]).pvalue for k in (2, 3, 4))
        dvx = float(after[1][:, 3].mean() - after[0][:, 3].mean())
        median_dvx = float(np.median(after[1][:, 3]) - np.median(after[0][:, 3]))
    else:
        p, dvx, median_dvx = (float("nan"),) * 3, float("nan"), float("nan")
    ejected = [[comp[b][0] == "reject" for b in shared] for comp in (comp_a, comp_b)]
    red = [comp_a[b][1] == reject_color for b in shared]
    red_only = tuple(sum(r and mine and not theirs for r, mine, theirs in zip(red, ejected[k], ejected[1 - k]))
                     for k in (0, 1))
    return SeedComparison(seed, len(shared), sum(comp_a[b][0] == comp_b[b][0] for b in shared), red_only,
                          max((ends_a[b][0] for b in shared), default=float("nan")), cpu, p, dvx, median_dvx,
                          (back_a, back_b))


def compare(results, case, models, seeds, reject_color=1):
    """ModelComparison per model whose runs of `case` finished in both results folders for at
    least one of `seeds` (results: the two folders)."""
    found = []
    for model in models:
        pairs = [(s, [os.path.join(r, f"{case}-{model}", str(s)) for r in results]) for s in seeds]
        pairs = [(s, dirs) for s, dirs in pairs if all(finished(d) for d in dirs)]
        if not pairs:
            continue
        counts = []
        for side in (0, 1):
            qualities = [sorting_quality(os.path.join(dirs[side], "separation.csv"), reject_color) for _, dirs in pairs]
            counts.append((sum(q.red_rejected for q in qualities), sum(q.red for q in qualities),
                           sum(q.blue_rejected for q in qualities), sum(q.blue for q in qualities)))
        (ra, na, ba, nba), (rb, nb, bb, nbb) = counts
        p_red = fisher_exact([[ra, na - ra], [rb, nb - rb]])[1] if na and nb else float("nan")
        p_blue = fisher_exact([[ba, nba - ba], [bb, nbb - bb]])[1] if nba and nbb else float("nan")
        per_seed = [compare_seed(s, dirs, reject_color) for s, dirs in pairs]
        only_a, only_b = (sum(s.red_only[k] for s in per_seed) for k in (0, 1))
        p_paired = binomtest(only_a, only_a + only_b).pvalue if only_a + only_b else 1.0
        found.append(ModelComparison(model, [s for s, _ in pairs], tuple(counts), p_red, p_blue, per_seed, p_paired))
    return found


def share(ejected, caught):
    low, high = wilson_interval(ejected, caught)
    return f"{ejected} of {caught}, {100.0 * ejected / caught:.1f} % ({low:.1f} .. {high:.1f})" if caught else "none caught"


def report(comparisons, results, labels, case):
    a, b = labels
    lines = [f"{case}: {a} ({results[0]}) against {b} ({results[1]}); 95 % Wilson intervals, Fisher's exact test", "",
             f"| model | seeds | {a}: correctly ejected | {b}: correctly ejected | p | {a}: falsely ejected | "
             f"{b}: falsely ejected | p | red of the shared bodies ejected by {a} only / {b} only (McNemar p) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for c in comparisons:
        (ra, na, ba, nba), (rb, nb, bb, nbb) = c.counts
        only = [sum(s.red_only[k] for s in c.per_seed) for k in (0, 1)]
        lines.append(f"| {c.model} | {', '.join(map(str, c.seeds))} | {share(ra, na)} | {share(rb, nb)} | {c.p_red:.2f} | "
                     f"{share(ba, nba)} | {share(bb, nbb)} | {c.p_blue:.2f} | {only[0]} / {only[1]} ({c.p_paired:.2f}) |")
    lines += ["", f"| model | seed | bodies sharing the belt stage | of those, same compartment | last shared belt-end time [s] | "
              f"after it, KS p of z, vx, vz at the belt end | mean, median vx {b} - {a} [mm/s] | "
              f"upstream belt-end crossings {a} / {b} | CPU {a} / {b} [s] |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for c in comparisons:
        for s in c.per_seed:
            (cpu_a, whole_a), (cpu_b, whole_b) = s.cpu
            ratio = f" = {cpu_a / cpu_b:.3f}" if cpu_a and cpu_b and whole_a and whole_b else ""
            cpu = " / ".join("-" if v is None else (f"{v:.0f}" if whole else f">= {v:.0f}")
                             for v, whole in s.cpu) + ratio
            # "-" where there is nothing to compare: no shared body, or too few after the divergence
            ks = ", ".join("-" if np.isnan(p) else f"{p:.2f}" for p in s.after_divergence_p)
            dvx = ", ".join("-" if np.isnan(v) else f"{v * 1e3:+.1f}"
                            for v in (s.after_divergence_dvx, s.after_divergence_median_dvx))
            last = "-" if np.isnan(s.last_shared) else f"{s.last_shared:.3f}"
            lines.append(f"| {c.model} | {s.seed} | {s.shared} | {s.same_compartment} | {last} | {ks} | {dvx} | "
                         f"{s.backward[0]} / {s.backward[1]} | {cpu} |")
    if not comparisons:
        lines.append("\nNo model has finished runs of this case in both folders.")
    return "\n".join(lines) + "\n"
