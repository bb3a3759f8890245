"""Sensitivity figures: Sobol' indices (first, total, second order, convergence)
and Morris screening."""

from __future__ import annotations

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from corrugation.report.figures.style import (
    _figure_legend,
    _no_data,
    _panels,
    _quantity_unit,
    _short_name,
)

__all__ = ["NO_INDICES", "morris_figure", "sobol_figures"]

NO_INDICES = "constant over the sample:\nno indices"


def sobol_figures(sobol: pd.DataFrame | None, convergence: pd.DataFrame | None) -> list:
    """S1/ST bars with confidence intervals, the S2 matrix and the convergence in N."""
    figures = []
    if sobol is not None and not sobol.empty:
        figures.append(("sobol_indices", _sobol_bars(sobol)))
        second = sobol[sobol["index"] == "S2"]
        if not second.empty:
            figures.append(("sobol_s2", _sobol_s2(second)))
    if convergence is not None and not convergence.empty:
        figures.append(("sobol_convergence", _sobol_convergence(convergence)))
    return figures


def _sobol_bars(sobol: pd.DataFrame) -> Figure:
    outputs = list(dict.fromkeys(sobol["output"]))
    fig, axes = _panels(len(outputs))
    for ax, output in zip(axes, outputs, strict=True):
        rows = sobol[sobol["output"] == output]
        n = int(rows["n"].iloc[0])
        ax.set_title(f"{_short_name(output)} (N = {n})")
        if rows["value"].isna().all():
            _no_data(ax, NO_INDICES)
            continue
        names = list(dict.fromkeys(rows["parameter"]))
        x = np.arange(len(names))
        for offset, index, color in ((-0.19, "S1", "tab:blue"), (0.19, "ST", "tab:orange")):
            part = rows[rows["index"] == index].set_index("parameter").loc[names]
            ax.bar(
                x + offset,
                part["value"],
                width=0.38,
                yerr=part["conf_95"],
                capsize=2.5,
                color=color,
                label=index,
                error_kw={"elinewidth": 0.8},
            )
        ax.axhline(0.0, color="black", linewidth=0.6)
        ax.set_xticks(x, [_short_name(n) for n in names], rotation=25, ha="right")
        ax.set(ylabel="Sobol' index (–)")
    _figure_legend(fig, next((a for a in axes if a.get_legend_handles_labels()[0]), axes[0]))
    return fig


def _sobol_s2(second: pd.DataFrame) -> Figure:
    outputs = list(dict.fromkeys(second["output"]))
    fig, axes = _panels(len(outputs), panel_height_in=2.9)
    for ax, output in zip(axes, outputs, strict=True):
        rows = second[second["output"] == output]
        ax.set_title(_short_name(output))
        if rows["value"].isna().all():
            _no_data(ax, NO_INDICES)
            continue
        names = list(dict.fromkeys([*rows["parameter"], *rows["parameter_2"]]))
        matrix = np.full((len(names), len(names)), np.nan)
        for _, row in rows.iterrows():
            matrix[names.index(row["parameter"]), names.index(row["parameter_2"])] = row["value"]
        limit = max(0.05, float(np.nanmax(np.abs(matrix))))
        image = ax.imshow(
            np.ma.masked_invalid(matrix), cmap="RdBu_r", vmin=-limit, vmax=limit, aspect="auto"
        )
        for _, row in rows.iterrows():
            dark = abs(row["value"]) > 0.6 * limit
            ax.text(
                names.index(row["parameter_2"]),
                names.index(row["parameter"]),
                f"{row['value']:.2f}\n±{row['conf_95']:.2f}",
                ha="center",
                va="center",
                fontsize=7,
                color="white" if dark else "black",
            )
        labels = [_short_name(n) for n in names]
        ax.set_xticks(range(len(names)), labels, rotation=25, ha="right")
        ax.set_yticks(range(len(names)), labels)
        ax.grid(False)
        ax.set_title(_short_name(output))
        fig.colorbar(image, ax=ax, label="S2 (–)", shrink=0.9)
    return fig


def _sobol_convergence(convergence: pd.DataFrame) -> Figure:
    outputs = list(dict.fromkeys(convergence["output"]))
    fig, axes = _panels(len(outputs))
    for ax, output in zip(axes, outputs, strict=True):
        rows = convergence[convergence["output"] == output]
        ax.set_title(_short_name(output))
        if rows["value"].isna().all():
            _no_data(ax, NO_INDICES)
            continue
        for color, name in zip(
            mpl.colormaps["tab10"].colors, dict.fromkeys(rows["parameter"]), strict=False
        ):
            for index, style in (("ST", "-"), ("S1", "--")):
                line = rows[(rows["parameter"] == name) & (rows["index"] == index)]
                line = line.sort_values("n")
                ax.plot(
                    line["n"],
                    line["value"],
                    style,
                    color=color,
                    marker=".",
                    label=f"{_short_name(name)}" if index == "ST" else None,
                )
                ax.fill_between(
                    line["n"],
                    line["value"] - line["conf_95"],
                    line["value"] + line["conf_95"],
                    color=color,
                    alpha=0.12,
                    linewidth=0,
                )
        ax.set_xscale("log", base=2)
        low, high = ax.get_ylim()
        ax.set_ylim(max(low, -0.3), min(high, 1.3))  # early bootstrap bands are very wide
        ax.set(title=_short_name(output), xlabel="base samples N (–)", ylabel="Sobol' index (–)")
    drawn = next((a for a in axes if a.get_legend_handles_labels()[0]), None)
    if drawn is not None:
        drawn.plot([], [], "-", color="grey", label="ST")
        drawn.plot([], [], "--", color="grey", label="S1")
        _figure_legend(fig, drawn, max_cols=6)
    return fig


def morris_figure(morris: pd.DataFrame | None) -> list:
    """μ* against σ per output, parameters annotated."""
    if morris is None or morris.empty:
        return []
    outputs = list(dict.fromkeys(morris["output"]))
    fig, axes = _panels(len(outputs), panel_height_in=2.8)
    for ax, output in zip(axes, outputs, strict=True):
        rows = morris[morris["output"] == output]
        ax.set_title(_short_name(output))
        if not np.isfinite(rows["mu_star"].to_numpy(float)).any():
            _no_data(ax, "no elementary effects")
            continue
        ax.errorbar(
            rows["mu_star"],
            rows["sigma"],
            xerr=rows["mu_star_conf_95"],
            fmt="o",
            capsize=2.5,
            elinewidth=0.8,
        )
        for _, row in rows.iterrows():
            ax.annotate(
                _short_name(row["parameter"]),
                (row["mu_star"], row["sigma"]),
                xytext=(4, 3),
                textcoords="offset points",
                fontsize=7,
            )
        top = float(max(rows["mu_star"].max(), rows["sigma"].max(), 1e-12)) * 1.15
        ax.plot([0, top], [0, top], "--", color="grey", linewidth=0.8)
        ax.set_xlim(0, top)
        ax.set_ylim(0, top)
        unit = _quantity_unit(output)
        ax.set(title=_short_name(output), xlabel=f"μ* ({unit})", ylabel=f"σ ({unit})")
    return [("morris", fig)]
