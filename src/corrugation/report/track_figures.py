"""The track-model figures of a study report: the track's receptance, and how much each
track model changes the outputs over wavelength and speed (config/track_models.yaml).

`track_figures(config, results)` returns `(name, Figure)` pairs like the other figure
families; `report.figures` adds them to every study's figures and captions.
"""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from corrugation.names import KMH_PER_MS
from corrugation.scenario import ModelParameters
from corrugation.solver.receptance import (
    POSITIONS,
    p2_frequency_hz,
    pinned_pinned_frequency_hz,
    receptance,
)
from corrugation.study.factors import row_parameters

__all__ = ["TRACK_FIGURE_KINDS", "TRACK_MODEL_FACTORS", "track_figures"]

TRACK_MODEL_FACTORS = ("rail.theory", "supports.model")
F_MIN_HZ, F_MAX_HZ, N_FREQUENCIES = 5.0, 2000.0, 300
PEAK_HALF_WIDTH = 0.03  # the sharp pinned-pinned peak gets a fine grid of ±3 %
DEFAULT_MODEL = {"rail.theory": "euler_bernoulli", "supports.model": "single"}

TRACK_FIGURE_KINDS = {
    "track_receptance": (
        "Track receptance",
        "Vertical point receptance of the track alone (no vehicle) at the middle of the "
        "rail, above a sleeper (solid) and at midspan (dashed): magnitude and phase, from "
        "the simulator's finite-element matrices. Dotted lines: the pinned-pinned "
        "resonance (closed form, one bay as a simply supported span); dash-dotted: the P2 "
        "estimate (the lowest peak of the contact force per unit roughness for one "
        "wheel's unsprung mass on the contact spring and the track). Shaded: the study's "
        "excitation band v/λ.",
    ),
    "track_models_": (
        "Track model against the default",
        "Relative difference of the output between each track model (Timoshenko rail "
        "and/or two-layer support) and the default Euler-Bernoulli rail on single-layer "
        "supports, over the speed x wavelength grid (other parameters at base). Where it "
        "stays within a few per cent the simple model is enough.",
    ),
}


def _track_models(config: dict, results: pd.DataFrame) -> list[dict]:
    """The track-model factor values the study ran ({} when it varies none)."""
    present = [f for f in TRACK_MODEL_FACTORS if f in results.columns]
    if not present:
        return [{}]
    combos = results[present].drop_duplicates().sort_values(present)
    return [dict(zip(present, row, strict=True)) for row in combos.itertuples(index=False)]


def _params(config: dict, model: dict) -> ModelParameters:
    overrides: dict = {}
    for name, value in model.items():
        group, _, field = name.partition(".")
        overrides.setdefault(group, {})[field] = value
    return row_parameters(config.get("fixed", {}).get("params"), overrides)


def _label(params: ModelParameters) -> str:
    rail = "Timoshenko" if params.rail.is_timoshenko else "Euler-Bernoulli"
    support = "two-layer" if params.supports.is_two_layer else "single-layer"
    return f"{rail}, {support}"


def _excitation_band_hz(results: pd.DataFrame) -> tuple[float, float] | None:
    if not {"speed_kmh", "wavelength_m"} <= set(results.columns):
        return None
    rows = results[results["depth_mm"] > 0] if "depth_mm" in results else results
    if rows.empty:
        return None
    f = rows["speed_kmh"].astype(float) / KMH_PER_MS / rows["wavelength_m"].astype(float)
    return float(f.min()), float(f.max())


def _frequencies(f_max_hz: float, peaks_hz: list[float]) -> np.ndarray:
    fine = [np.linspace(1 - PEAK_HALF_WIDTH, 1 + PEAK_HALF_WIDTH, 61) * p for p in peaks_hz]
    grid = np.concatenate([np.geomspace(F_MIN_HZ, f_max_hz, N_FREQUENCIES), *fine])
    return np.unique(grid[grid <= f_max_hz])


def receptance_figure(config: dict, results: pd.DataFrame) -> list[tuple[str, Figure]]:
    """Magnitude and phase above a sleeper and at midspan, P2 and pinned-pinned marked."""
    band = _excitation_band_hz(results)
    f_max = max(F_MAX_HZ, 1.2 * band[1]) if band else F_MAX_HZ
    fig = Figure(figsize=(7.0, 5.6), layout="constrained")
    ax_mag, ax_phase = fig.subplots(2, 1, sharex=True)
    colours = itertools.cycle(f"C{i}" for i in range(10))
    for index, model in enumerate(_track_models(config, results)):
        params = _params(config, model)
        colour = next(colours)
        pinned = pinned_pinned_frequency_hz(params.rail)
        p2 = p2_frequency_hz(params, float((config.get("base") or {}).get("axle_load_t", 14.875)))
        freqs = _frequencies(f_max, [pinned])
        for at, style in zip(POSITIONS, ("--", "-"), strict=True):
            h = receptance(freqs, at, params)
            label = f"{_label(params)}, {at}"
            ax_mag.loglog(freqs, np.abs(h), style, color=colour, linewidth=1.0, label=label)
            ax_phase.semilogx(freqs, np.degrees(np.angle(h)), style, color=colour, linewidth=1.0)
        for ax in (ax_mag, ax_phase):
            ax.axvline(pinned, color=colour, linestyle=":", linewidth=1.0)
            ax.axvline(p2, color=colour, linestyle="-.", linewidth=1.0)
        ax_mag.annotate(
            f"{_label(params)}: pinned-pinned {pinned:.0f} Hz, P2 {p2:.0f} Hz",
            xy=(0.99, 0.98 - 0.06 * index),
            xycoords="axes fraction",
            fontsize=6,
            color=colour,
            ha="right",
            va="top",
        )
    for ax in (ax_mag, ax_phase):
        if band:
            ax.axvspan(*band, color="0.85", zorder=0, label="excitation v/λ")
        ax.set_xlim(F_MIN_HZ, f_max)
    ax_mag.set(ylabel="receptance |H| (m/N)")
    ax_phase.set(xlabel="frequency (Hz)", ylabel="phase of H (°)", ylim=(-185, 5))
    ax_mag.legend(fontsize=6, loc="lower left")
    return [("track_receptance", fig)]


def _relative_difference_figures(config: dict, results: pd.DataFrame) -> list:
    present = [f for f in TRACK_MODEL_FACTORS if f in results.columns]
    rows = results[(results["design"] == "grid") & (results["status"] == "ok")]
    if not present or rows.empty or not {"wavelength_m", "speed_kmh"} <= set(rows.columns):
        return []
    default = pd.Series({f: DEFAULT_MODEL[f] for f in present})
    is_default = (rows[present] == default).all(axis=1)
    if not is_default.any():
        return []
    keys = ["wavelength_m", "speed_kmh"]
    reference = rows[is_default].groupby(keys)[list(config["outputs"])].mean()
    others = [m for m in _track_models(config, rows) if any(m[f] != DEFAULT_MODEL[f] for f in m)]
    figures = []
    for output in config["outputs"]:
        fig = Figure(figsize=(3.6 * max(len(others), 1), 3.2), layout="constrained")
        axes = fig.subplots(1, max(len(others), 1), squeeze=False).ravel()
        for ax, model in zip(axes, others, strict=False):
            mask = (rows[present] == pd.Series(model)).all(axis=1)
            values = rows[mask].groupby(keys)[output].mean()
            diff = 100.0 * (values - reference[output]) / reference[output].abs()
            table = diff.unstack("speed_kmh")
            limit = max(float(np.nanmax(np.abs(table.to_numpy()))), 1.0)
            mesh = ax.pcolormesh(
                np.arange(table.shape[1] + 1),
                np.arange(table.shape[0] + 1),
                table.to_numpy(float),
                cmap="RdBu_r",
                vmin=-limit,
                vmax=limit,
            )
            ax.set_xticks(np.arange(table.shape[1]) + 0.5, [f"{v:g}" for v in table.columns])
            ax.set_yticks(np.arange(table.shape[0]) + 0.5, [f"{v:g}" for v in table.index])
            ax.set(
                xlabel="train speed v (km/h)",
                ylabel="wavelength λ (m)",
                title=_label(_params(config, model)),
            )
            ax.grid(False)
            fig.colorbar(mesh, ax=ax, label=f"Δ {output} (%)")
        figures.append((f"track_models_{output}", fig))
    return figures


def track_figures(config: dict, results: pd.DataFrame) -> list[tuple[str, Figure]]:
    """The receptance figure of every vehicle-track study, and the track-model
    comparison when the study varies `rail.theory` or `supports.model`."""
    if config.get("model", "vehicle_track") != "vehicle_track" or "speed_kmh" not in results:
        return []
    return [
        *receptance_figure(config, results),
        *_relative_difference_figures(config, results),
    ]
