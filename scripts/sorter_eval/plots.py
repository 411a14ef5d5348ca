# SPDX-License-Identifier: GPL-3.0-or-later
"""Figures in the style of the paper's: box plots of the deviations at the bar (outliers
omitted, counted) and bars of the sorting shares."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .scoring import box_stats  # noqa: E402


def deviation_boxplot(deviations_by_model, path, title):
    """deviations_by_model: {label: Deviations}. Writes a two-panel PNG (time, y)."""
    labels = list(deviations_by_model)
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    for ax, attribute, unit in ((axes[0], "time_ms", "temporal deviation [ms]"), (axes[1], "y_mm", "spatial deviation y [mm]")):
        stats = []
        for label in labels:
            s = box_stats(getattr(deviations_by_model[label], attribute))
            stats.append({"label": f"{label}\n(n={s.n}, {s.outliers} out)", "med": s.median, "q1": s.q1, "q3": s.q3,
                          "whislo": s.whisker_low, "whishi": s.whisker_high, "fliers": []})
        ax.bxp(stats, showfliers=False)
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.set_ylabel(unit)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def sorting_bars(levels, models, path, title, axis_label=None):
    """The paper's figures 14 to 21: correctly and falsely ejected shares per sorting model
    over the levels of one parameter. levels: [(level text, {model: [SortingQuality, one per
    seed]})]; a bar is the mean over the seeds, its error bar their standard deviation (as in
    the paper's Fig. 11), each seed a dot. Writes a two-panel PNG."""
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
    fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center", ncol=len(models))
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(path, dpi=120)
    plt.close(fig)
