# SPDX-License-Identifier: GPL-3.0-or-later
"""Figures in the style of the paper's: box plots of the deviations at the bar (outliers
drawn as dots and counted) and bars of the sorting shares. Each figure is written as a PNG
and, beside it, as an SVG (vector) of the same name."""
import os

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["svg.fonttype"] = "none"  # text stays text in the vector files: editable, searchable
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .scoring import box_stats  # noqa: E402


def save(fig, path):
    """PNG at `path` and an SVG beside it."""
    fig.savefig(path, dpi=200)
    fig.savefig(os.path.splitext(path)[0] + ".svg")
    plt.close(fig)


def box_drawing(values, label):
    """matplotlib's bxp entry for the paper's box of `values` (scoring.box_stats), labelled by
    label(box stats)."""
    s = box_stats(values)
    return {"label": label(s), "med": s.median, "q1": s.q1, "q3": s.q3, "whislo": s.whisker_low, "whishi": s.whisker_high}


def deviation_boxplot(deviations_by_model, path, title):
    """deviations_by_model: {label: Deviations}. Writes a two-panel figure (time, y)."""
    labels = list(deviations_by_model)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, attribute, unit in ((axes[0], "time_ms", "temporal deviation [ms]"), (axes[1], "y_mm", "spatial deviation y [mm]")):
        stats = []
        for label in labels:
            values = np.asarray(getattr(deviations_by_model[label], attribute))
            box = box_drawing(values, lambda s: f"{label}\nn = {s.n}, {s.outliers} outliers")
            box["fliers"] = values[(values < box["whislo"]) | (values > box["whishi"])]
            stats.append(box)
        ax.bxp(stats, showfliers=True, flierprops=dict(marker=".", markersize=3, alpha=0.5))
        ax.tick_params(axis="x", labelsize=8)
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.set_ylabel(unit)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, path)


def bars_title(title, levels, models):
    """The title of sorting_bars: what a bar is, with the number of seeds behind the bars (a
    range where some level or model has fewer)."""
    counts = [len(runs[model]) for _, runs in levels for model in models if runs.get(model)]
    fewest, most = min(counts, default=0), max(counts, default=0)
    if most <= 1:
        return title + " (one seed: each bar is one run)"
    seeds = f"{most}" if fewest == most else f"{fewest} to {most}"
    return title + f" (bars: mean over {seeds} seeds, error bars: sd, dots: seeds)"


def sorting_bars(levels, models, path, title, axis_label=None):
    """The paper's figures 14 to 21: correctly and falsely ejected shares per sorting model
    over the levels of one parameter. levels: [(level text, {model: [SortingQuality, one per
    seed]})]; a bar is the mean over the seeds, its error bar their standard deviation (as in
    the paper's Fig. 11), each seed a dot; the title says which of these the figure holds.
    Writes a two-panel figure."""
    title = bars_title(title, levels, models)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    width = 0.8 / len(models)
    for ax, share, unit in ((axes[0], "correctly_ejected", "correctly ejected [%]"),
                            (axes[1], "falsely_ejected", "falsely ejected [%]")):
        for k, model in enumerate(models):
            legend = model
            for i, (_, runs) in enumerate(levels):
                values = [getattr(q, share) for q in runs.get(model, [])]
                if not values:
                    continue
                x = i + (k - (len(models) - 1) / 2) * width
                spread = np.std(values, ddof=1) if len(values) > 1 else None
                ax.bar(x, np.mean(values), width, yerr=spread, capsize=3, color=f"C{k}", ecolor="0.25", label=legend)
                legend = None  # one legend entry per model
                ax.plot([x + width / 4] * len(values), values, "o", markersize=4, markerfacecolor="white",
                        markeredgecolor="black")
        ax.set_xticks(range(len(levels)), [text for text, _ in levels])
        ax.set_xlim(-0.6, len(levels) - 0.4)
        if axis_label:
            ax.set_xlabel(axis_label)
        ax.set_ylabel(unit)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylim(0, 100)
    axes[1].set_ylim(bottom=0, top=max(1.0, axes[1].get_ylim()[1]))  # an all-zero by-catch still reads 0 to 1 %
    fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center", ncol=len(models))
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    save(fig, path)


def sorting_figures(figures, models, directory, prefix=""):
    """Draws study_table.factor_figures' sorting figures into directory (prefix before each
    file's name) with sorting_bars; returns [(file path, title, level texts)]."""
    drawn = []
    for name, label, levels in figures:
        several = len(levels) > 1
        title = f"sorting over the {label}" if several else f"sorting, {label} case"
        path = os.path.join(directory, prefix + name)
        sorting_bars(levels, models(levels), path, title, label if several else None)
        drawn.append((path, title, [text for text, _ in levels]))
    return drawn


def deviation_series(levels, models, path, title, axis_label=None):
    """The paper's figures 12 and 13 over one parameter: the deviations at the jets in time
    (top row) and across the belt (bottom row), one column per prediction model (each on its
    own scale: line scan's spread is a hundred times ideal CV's), a box per level. As in the
    paper, outliers (beyond 1.5 IQR) are left out of the plot; their number is under each box.
    levels: [(level text, {model: (time [ms], y [mm]) arrays, the seeds pooled})]."""
    fig, axes = plt.subplots(2, len(models), figsize=(3.6 * len(models), 6.4), squeeze=False)
    for column, model in enumerate(models):
        for row, unit in enumerate(("temporal deviation [ms]", "spatial deviation y [mm]")):
            ax = axes[row][column]
            present = [(text, runs[model][row]) for text, runs in levels if model in runs]
            stats = [box_drawing(values, lambda s, text=text: f"{text}\nn {s.n}, {s.outliers} out") for text, values in present]
            if stats:
                ax.bxp(stats, showfliers=False, boxprops=dict(color=f"C{column}"), medianprops=dict(color="black"))
            ax.tick_params(axis="x", labelsize=7)
            ax.axhline(0.0, color="0.6", linewidth=0.8)
            ax.grid(axis="y", alpha=0.3)
            if column == 0:
                ax.set_ylabel(unit)
            if row == 0:
                ax.set_title(model)
            elif axis_label:
                ax.set_xlabel(axis_label)
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, path)
