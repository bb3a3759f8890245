"""Findings on critical speeds: per wavelength, and the constant-frequency fit's f_res."""

from __future__ import annotations

import pandas as pd

from corrugation.report.findings import words as w
from corrugation.report.findings.base import Finding

__all__ = ["POOR_FIT_SHARE", "critical_speed_findings"]

POOR_FIT_SHARE = 0.2  # RMS residual of the f_res fit, as a share of the mean v_cr


def _grid_speeds(config: dict, results: pd.DataFrame) -> tuple[float, float]:
    speeds = config.get("designs", {}).get("grid", {}).get("factors", {}).get("speed_kmh")
    if not speeds:
        speeds = results.loc[results["design"] == "grid", "speed_kmh"]
    return float(min(speeds)), float(max(speeds))


def _combo_text(values: dict, other: list[str]) -> str:
    return w.join([f"{w.name(f)} = {w.with_unit(w.fmt(values[f]), f)}" for f in other])


def _critical_body(line: pd.DataFrame, fit: pd.DataFrame | None, span: tuple[float, float]):
    """The critical speeds of one speed line per wavelength, and its f_res fit."""
    interior = line[~line["on_edge"].astype(bool)]
    edge = line[line["on_edge"].astype(bool)]
    parts = [
        f"{row.speed_critical_kmh:.0f} km/h at λ = {w.fmt(row.wavelength_m)} m "
        f"({row.resonance_frequency_hz:.1f} Hz)"
        for row in interior.itertuples()
    ]
    clauses = [w.join(parts)] if parts else []
    for top in (False, True):
        rows = edge[(edge["speed_critical_kmh"] >= span[1]) == top]
        if rows.empty:
            continue
        speed = rows["speed_critical_kmh"].iloc[0]
        clauses.append(
            f"at λ = {w.join([w.fmt(x) for x in rows['wavelength_m']])} m the largest response "
            f"sits at the grid's {'top' if top else 'bottom'} speed ({speed:.0f} km/h), so the "
            f"critical speed lies {'above' if top else 'below'} the grid"
        )
    text = "; ".join(clauses)
    if fit is not None and len(fit) and fit["n_points"].iloc[0] > 0:
        text += ". " + _fit_sentence(fit.iloc[0], interior["speed_critical_kmh"].mean())
    return text


def _fit_sentence(fit: pd.Series, mean_speed_kmh: float) -> str:
    """The f_res of the constant-frequency fit, and whether one frequency fits at all."""
    n = int(fit["n_points"])
    if n == 1:
        return f"That one interior maximum puts the resonance at f_res = {fit['f_res_hz']:.1f} Hz"
    text = (
        f"The constant-frequency fit v_cr = f_res·λ over {n} interior maxima gives "
        f"f_res = {fit['f_res_hz']:.1f} Hz (RMS residual {fit['residual_rms_kmh']:.0f} km/h)"
    )
    if fit["residual_rms_kmh"] > POOR_FIT_SHARE * mean_speed_kmh:
        text += (
            f", a poor fit (residual over {100 * POOR_FIT_SHARE:.0f} % of the mean critical "
            "speed): these maxima do not follow one resonance frequency"
        )
    return text


def _fit_rows(fits: pd.DataFrame | None, output: str, values: dict) -> pd.DataFrame | None:
    if fits is None:
        return None
    mask = fits["output"] == output
    for factor, value in values.items():
        mask &= fits[factor] == value
    return fits[mask]


def critical_speed_findings(config: dict, results: pd.DataFrame, tables: dict) -> list[Finding]:
    """The critical speed per wavelength and f_res, per output and level of any further
    grid factor; outputs (and levels) with the same numbers share one sentence."""
    critical = tables.get("critical_speed")
    if critical is None or critical.empty:
        return []
    fixed = {"output", "wavelength_m", "speed_critical_kmh", "response_critical"}
    fixed |= {"resonance_frequency_hz", "on_edge", "n_speeds"}
    other = [c for c in critical.columns if c not in fixed]
    span = _grid_speeds(config, results)
    bodies: dict[str, list[tuple[str, dict]]] = {}
    for output in dict.fromkeys(critical["output"]):
        rows = critical[critical["output"] == output]
        groups = rows.groupby(other, sort=True) if other else [((), rows)]
        for key, line in groups:
            values = dict(zip(other, key if isinstance(key, tuple) else (key,), strict=True))
            fit = _fit_rows(tables.get("critical_speed_fit"), output, values)
            body = _critical_body(line.sort_values("wavelength_m"), fit, span)
            bodies.setdefault(body, []).append((output, values))
    out = []
    for body, subjects in bodies.items():
        by_output: dict[str, list[dict]] = {}
        for output, values in subjects:
            by_output.setdefault(output, []).append(values)
        names = []
        for output, levels in by_output.items():
            name = f"the {w.name(output)}"
            if len(other) == 1:
                factor = other[0]
                levels_text = w.join([w.fmt(v[factor]) for v in levels])
                name += f" at {w.name(factor)} = {w.with_unit(levels_text, factor)}"
            elif other:
                name += " at " + w.join([_combo_text(v, other) for v in levels])
            names.append(name)
        text = f"Critical speeds of {w.join(names)}: {body}."
        out.append(Finding("critical_speed", text, next(iter(by_output))))
    return out
