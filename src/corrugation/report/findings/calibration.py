"""The calibration's verdict in sentences, from its tables (`study.calibration.tables`)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from corrugation.scenario import ModelParameters
from corrugation.study.factors import factor_label

__all__ = ["calibration_findings"]


def _value(name: str, value: float) -> str:
    _, unit = factor_label(name)
    return f"{value:.3g} {unit}"


def calibration_findings(tables: dict[str, pd.DataFrame], section: dict) -> list[str]:
    """The calibration's verdict in sentences, from its tables: the best sample, the
    optimum and its misfit, where it lies against the plausible ranges, and whether a
    plausible track reproduces the targets within `tolerance_pct`."""
    params = tables["calibration_parameters"]
    summary = tables["calibration_summary"].set_index("search")
    samples = tables["calibration_samples"]
    tolerance = float(section["tolerance_pct"])
    box = summary.loc["box"]
    sentences = [
        f"The best of the {len(samples)} Sobol' samples of the box fits the "
        f"{len(section['targets'])} targets with a relative RMS misfit of "
        f"{100 * box['start_misfit']:.1f} %; least_squares from it reaches "
        f"{100 * box['misfit']:.1f} % after {int(box['evaluations'])} evaluations."
    ]
    at = ", ".join(
        f"{row.parameter} = {_value(row.parameter, row.optimum)}" for row in params.itertuples()
    )
    sentences.append(f"The optimum over the box is at {at}.")
    if "supports.stiffness_n_per_m" in set(params["parameter"]):
        k_s = float(params.set_index("parameter").loc["supports.stiffness_n_per_m", "optimum"])
        spacing = ModelParameters().rail.sleeper_spacing_m
        sentences.append(
            f"Its support stiffness is a track modulus k_s/a of {k_s / spacing / 1e6:.3g} MN/m²."
        )
    ranked = params.sort_values("influence", ascending=False)
    sentences.append(
        "Over the samples the misfit depends most on "
        + " and ".join(
            f"{r.parameter} (η² = {r.influence:.2f})" for r in ranked.head(2).itertuples()
        )
        + "."
    )
    plausible = params[np.isfinite(params["plausible_min"].astype(float))]
    if plausible.empty:
        sentences.append("No plausible ranges are given, so no verdict on plausibility.")
        return sentences
    outside = [
        r for r in plausible.itertuples() if not r.plausible_min <= r.optimum <= r.plausible_max
    ]
    ranges = "; ".join(
        f"{r.parameter} {_value(r.parameter, r.plausible_min)} to "
        f"{_value(r.parameter, r.plausible_max)}" + (f" ({r.source})" if r.source else "")
        for r in plausible.itertuples()
    )
    sentences.append(f"Physically plausible here means: {ranges}.")
    if outside:
        names = ", ".join(f"{r.parameter} ({_value(r.parameter, r.optimum)})" for r in outside)
        sentences.append(f"The box optimum lies outside the plausible range in {names}.")
    else:
        sentences.append("The box optimum lies inside every plausible range.")
    best_plausible = (
        float(summary.loc["plausible", "misfit"])
        if "plausible" in summary.index
        else float(box["misfit"])
    )
    if outside and "plausible" in summary.index:
        sentences.append(
            "Searched inside the plausible ranges, the least misfit is "
            f"{100 * best_plausible:.1f} %."
        )
    verdict = "reproduces" if best_plausible <= tolerance / 100 else "does not reproduce"
    sentences.append(
        f"So a physically plausible single-layer track {verdict} the targets within "
        f"{tolerance:g} % (relative RMS misfit {100 * best_plausible:.1f} %)."
    )
    targets = tables["calibration_targets"]
    column = (
        "plausible_optimum_residual_pct"
        if "plausible" in summary.index
        else "optimum_residual_pct"
    )
    worst = targets.iloc[int(np.argmax(np.abs(targets[column].to_numpy(float))))]
    model_value = worst[column.removesuffix("_residual_pct")]
    sentences.append(
        f"The worst target there is {worst['target']} ({worst['output']} {model_value:.3g} "
        f"against the reported {worst['reported']:.3g}, {worst[column]:+.1f} %)."
    )
    return sentences
