"""The Sobol' rounds: each ST's 95 % interval, round by round (`sobol_rounds.parquet`)."""

from __future__ import annotations

import matplotlib as mpl
import pandas as pd
from matplotlib.figure import Figure

from corrugation.report.figures.style import _figure_legend, _no_data, _panels, _short_name

__all__ = ["ROUNDS_FIGURE_KINDS", "rounds_figure"]

ROUNDS_FIGURE_KINDS = {
    "sobol_rounds": (
        "Sobol' rounds",
        "Total Sobol' index ST of each parameter after each round of the design that "
        "samples until resolved, with its 95 % interval; filled markers: the output's "
        "ranking was resolved at that round.",
    ),
}


def rounds_figure(rounds: pd.DataFrame | None) -> list[tuple[str, Figure]]:
    """One panel per listed output: ST ± its half-width against the round's n; no
    figure after a single round (one point per input says nothing of a trend: the
    findings say where the rounds stopped)."""
    if rounds is None or rounds.empty or rounds["n"].nunique() < 2:
        return []
    total = rounds[rounds["index"] == "ST"]
    outputs = list(dict.fromkeys(total["output"]))
    fig, axes = _panels(len(outputs))
    colors = mpl.colormaps["tab10"].colors
    for ax, output in zip(axes, outputs, strict=True):
        rows = total[total["output"] == output]
        ax.set_title(_short_name(output))
        if rows["value"].isna().all():
            _no_data(ax, "constant over the sample:\nno indices")
            continue
        names = list(dict.fromkeys(rows["parameter"]))
        for k, (color, name) in enumerate(zip(colors, names, strict=False)):
            line = rows[rows["parameter"] == name].sort_values("n")
            shift = 2 ** ((k - (len(names) - 1) / 2) * 0.04)  # side by side on a log axis
            ax.errorbar(
                line["n"] * shift,
                line["value"],
                yerr=line["conf_95"],
                color=color,
                marker="o",
                markersize=3,
                capsize=2,
                linewidth=0.8,
                label=_short_name(name),
            )
            done = line[line["resolved"]]
            ax.plot(done["n"] * shift, done["value"], "o", color=color, markersize=6)
        ax.set_xscale("log", base=2)
        ax.set(title=_short_name(output), xlabel="base samples n (–)", ylabel="ST (–)")
    drawn = next((a for a in axes if a.get_legend_handles_labels()[0]), axes[0])
    _figure_legend(fig, drawn, max_cols=6)
    return [("sobol_rounds", fig)]
