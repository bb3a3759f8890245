"""Robust and surrogate indices beside Sobol' ST: one panel per output, a bar per
estimator and parameter, each scaled to its own largest value so the rankings compare."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from corrugation.report.figures.style import _figure_legend, _no_data, _panels, _short_name

__all__ = ["FIGURE_KINDS", "robust_figures"]

FIGURE_KINDS = {
    "robust_indices": (
        "Robust and surrogate indices beside Sobol' ST",
        "Per output, Sobol' ST, the PCE surrogate's ST (its leave-one-out Q² in the title), "
        "Borgonovo's δ and PAWN's median KS distance, each divided by its largest value "
        "over the parameters: bars in the same order mean the same ranking. Whiskers: "
        "95 % intervals, scaled alike.",
    ),
}


def _estimates(tables: dict[str, pd.DataFrame], output: str) -> list[tuple[str, pd.DataFrame]]:
    """(label, rows with parameter, value, conf_95) per estimator the tables hold."""
    found = []
    for kind, label in (("sobol", "Sobol' ST"), ("surrogate", "PCE ST")):
        table = tables.get(kind)
        if table is not None and not table.empty:
            rows = table[(table["output"] == output) & (table["index"] == "ST")]
            found.append((label, rows))
    robust = tables.get("robust")
    if robust is not None and not robust.empty:
        rows = robust[
            (robust["output"] == output) & (robust["design"] == robust["design"].iloc[0])
        ]
        found += [("δ", rows[rows["method"] == "delta"]), ("PAWN", rows[rows["method"] == "pawn"])]
    return [(label, rows) for label, rows in found if not rows.empty]


def _robust_bars(tables: dict[str, pd.DataFrame], outputs: list[str]) -> Figure:
    fig, axes = _panels(len(outputs))
    for ax, output in zip(axes, outputs, strict=True):
        estimates = _estimates(tables, output)
        if all(rows["value"].isna().all() for _, rows in estimates):
            ax.set_title(_short_name(output))
            _no_data(ax, "constant over the sample:\nno indices")
            continue
        names = list(dict.fromkeys(estimates[0][1]["parameter"]))
        x = np.arange(len(names))
        width = 0.8 / len(estimates)
        for k, (label, rows) in enumerate(estimates):
            part = rows.set_index("parameter").reindex(names)
            scale = float(np.nanmax(part["value"])) or 1.0
            offset = (k - (len(estimates) - 1) / 2) * width
            ax.bar(x + offset, part["value"] / scale, width=width, yerr=part["conf_95"] / scale,
                   capsize=2.0, label=label, error_kw={"elinewidth": 0.8})  # fmt: skip
        ax.set_xticks(x, [_short_name(n) for n in names], rotation=25, ha="right")
        surrogate = dict(estimates).get("PCE ST")
        q2 = "" if surrogate is None else f" (PCE Q² = {surrogate['q2'].iloc[0]:.2f})"
        ax.set(title=f"{_short_name(output)}{q2}", ylabel="index / largest (–)")
    _figure_legend(fig, next((a for a in axes if a.get_legend_handles_labels()[0]), axes[0]))
    return fig


def robust_figures(outputs: Sequence[str], tables: dict[str, pd.DataFrame]) -> list:
    """The comparison figure, when a robust or surrogate table exists."""
    if all(tables.get(kind) is None for kind in ("robust", "surrogate")):
        return []
    outputs = [o for o in outputs if _estimates(tables, o)]
    return [("robust_indices", _robust_bars(tables, outputs))] if outputs else []
