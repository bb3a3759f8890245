"""One-at-a-time sweep figures: each output against one input."""

from __future__ import annotations

import pandas as pd

from corrugation.report.figures.style import (
    _base_text,
    _ok,
    _panels,
    quantity_label,
)

__all__ = ["oat_figures"]


def oat_figures(results: pd.DataFrame, outputs: list[str], base: dict) -> list:
    """Each output against each swept parameter (Figs. 4-5 of the paper)."""
    rows = _ok(results[results["design"] == "oat"])
    figures = []
    for parameter in sorted(p for p in rows["sweep"].unique() if p):
        sweep = rows[rows["sweep"] == parameter].sort_values(parameter)
        if sweep.empty:
            continue
        fig, axes = _panels(len(outputs))
        for ax, output in zip(axes, outputs, strict=True):
            ax.plot(sweep[parameter], sweep[output].astype(float), marker="o")
            ax.set(xlabel=quantity_label(parameter), ylabel=quantity_label(output))
        fig.suptitle(f"others at base: {_base_text(base, {parameter})}", fontsize=8)
        figures.append((f"oat_{parameter}", fig))
    return figures
