# SPDX-License-Identifier: GPL-3.0-or-later
"""One case run under several settings (a DEM step, a jet field's cells) side by side, the
first setting the reference (issue 19's error against run time): per setting the CPU of its
belt stage (fork and ground truth) per seed and of a flight stage, the bodies' state at the
belt end against the reference's (Kolmogorov-Smirnov, the seeds pooled), each model's time IQR
at the bar (the mean over the seeds) and its sorting (the seeds' bodies pooled)."""
import os
from dataclasses import dataclass

import numpy as np
from scipy.stats import ks_2samp

from .compare import share
from .scoring import first_crossings
from .study_table import ACCURACY_NAMES, study_rows


@dataclass(frozen=True)
class Setting:
    label: str
    seeds: list           # seeds whose ground truth recorded its crossings
    belt_cpu: float       # mean CPU per seed of the fork and the ground truth [s] (nan if unknown)
    flight_cpu: dict      # model -> mean CPU of its flight stages [s]
    belt_end: np.ndarray  # (bodies, 3): z [m], vx, vz [m/s] at the first crossing of x = 0, seeds pooled
    time_iqr: dict        # model -> mean over the seeds of the time IQR at the bar [ms]
    sorting: dict         # model -> (red ejected, red caught, blue ejected, blue caught), seeds pooled


def mean(values):
    values = [v for v in values if v is not None]
    return float(np.mean(values)) if values else float("nan")


def setting(results, case, models, seeds, label):
    rows = [r for r in study_rows(results, [case], models, seeds) if r["status"] == "finished"]
    belt_end = []
    found = []
    for seed in seeds:
        crossings = os.path.join(results, case, str(seed), "crossings.csv")
        if os.path.exists(crossings):
            found.append(seed)
            belt_end += [(c.z, c.vx, c.vz) for c in first_crossings(crossings, 0.0).values()]
    belt_cpu = mean([next((r.get("shared_cpu_s") for r in rows if r["seed"] == seed), None) for seed in found])
    sorting = {}
    for model in models:
        mine = [r for r in rows if r["model"] == model and "red_total" in r]  # scored: a separation file
        if mine:
            sorting[model] = tuple(sum(r[k] for r in mine) for k in ("red_ejected", "red_total", "blue_ejected", "blue_total"))
    return Setting(label, found, belt_cpu,
                   {m: mean([r.get("cpu_s") for r in rows if r["model"] == m]) for m in models},
                   np.array(belt_end).reshape(-1, 3),
                   {m: mean([r.get("time_iqr_ms") for r in rows if r["model"] == m]) for m in models},
                   sorting)


def ks_against(reference, other):
    """Kolmogorov-Smirnov p of z, vx and vz at the belt end (nan with fewer than two bodies)."""
    if min(len(reference), len(other)) < 2:
        return (float("nan"),) * 3
    return tuple(ks_2samp(reference[:, k], other[:, k]).pvalue for k in range(3))


def report(settings, case, models):
    reference = settings[0]
    lines = [f"{case}: each setting against the first ({reference.label}); belt stage = fork and ground "
             "truth, per seed; the belt-end state of every body, the seeds pooled, against the first's "
             "(Kolmogorov-Smirnov p of z, vx, vz); time IQR at the bar, the mean over the seeds", "",
             "| setting | seeds | belt stage CPU [s] | flight stage CPU [s] | bodies at the belt end | mean vx there [m/s] | "
             "KS p of z, vx, vz | " + " | ".join(f"time IQR {ACCURACY_NAMES[m]} [ms]" for m in models) + " |",
             "| --- | --- | --- | --- | --- | --- | --- | " + " | ".join("---" for _ in models) + " |"]
    for s in settings:
        p = ks_against(reference.belt_end, s.belt_end)
        flights = mean(list(s.flight_cpu.values()))
        lines.append(f"| {s.label} | {', '.join(map(str, s.seeds)) or '-'} | {s.belt_cpu:.0f} | {flights:.0f} | "
                     f"{len(s.belt_end)} | {np.mean(s.belt_end[:, 1]) if len(s.belt_end) else float('nan'):.4f} | "
                     f"{', '.join(f'{v:.2f}' for v in p)} | " + " | ".join(f"{s.time_iqr[m]:.3f}" for m in models) + " |")
    lines += ["", "| setting | " + " | ".join(f"{ACCURACY_NAMES[m]}: red ejected" for m in models) + " | "
              + " | ".join(f"{ACCURACY_NAMES[m]}: blue ejected" for m in models) + " |",
              "| --- | " + " | ".join("---" for _ in range(2 * len(models))) + " |"]
    for s in settings:
        red = [share(*s.sorting[m][:2]) if m in s.sorting else "-" for m in models]
        blue = [share(*s.sorting[m][2:]) if m in s.sorting else "-" for m in models]
        lines.append(f"| {s.label} | " + " | ".join(red + blue) + " |")
    return "\n".join(lines) + "\n"


def plot(settings, models, path):
    """Each model's time IQR against the belt stage's CPU per seed, one point per setting."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    x = [s.belt_cpu for s in settings]
    for m in models:
        ax.plot(x, [s.time_iqr[m] for s in settings], "o-", label=ACCURACY_NAMES[m])
    top = max(max(s.time_iqr.values()) for s in settings)
    for s, xi in zip(settings, x):  # each setting named once, above the curves
        ax.annotate(s.label, (xi, top), textcoords="offset points", xytext=(0, 8), ha="center", fontsize=8)
    ax.set_xlabel("belt stage CPU per seed [s]")
    ax.set_ylabel("time IQR at the bar [ms]")
    ax.set_ylim(0.0, 1.25 * top)
    ax.legend()
    fig.tight_layout()
    for ext in (".png", ".svg"):
        fig.savefig(path + ext, dpi=120)
    plt.close(fig)
