# SPDX-License-Identifier: GPL-3.0-or-later
"""Box plots of the deviations in the style of the paper's figures (outliers omitted, counted)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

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
