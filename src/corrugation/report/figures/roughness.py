"""Roughness and contact-force spectra of the history runs: each run's rail profile under
wheel 1 in one-third-octave bands against the ISO 3095 limit, and its contact force's
band levels (docs/model.md, "Rail roughness")."""

from __future__ import annotations

import pandas as pd
from matplotlib.figure import Figure

from corrugation.roughness import ISO3095_LIMIT_DB, band_levels, force_band_levels

__all__ = ["contact_force_spectrum_figure", "roughness_spectrum_figure"]

FORCE_COLUMNS = [f"contact_force_{i}_kN" for i in range(1, 5)]


def roughness_spectrum_figure(histories: dict[str, pd.DataFrame]) -> list:
    """`[("roughness_spectrum", Figure)]`: band level (dB re 1 µm) against wavelength of
    each history's `roughness_wheel_1_mm` (the profile wheel 1 ran over), the ISO 3095
    limit dashed; `[]` where no history has the column."""
    frames = {n: f for n, f in histories.items() if "roughness_wheel_1_mm" in f}
    if not frames:
        return []
    fig = Figure(figsize=(6.4, 3.6), layout="constrained")
    ax = fig.add_subplot()
    for name, frame in frames.items():
        levels = band_levels(frame["vehicle_position_m"], 1e-3 * frame["roughness_wheel_1_mm"])
        ax.plot(levels["band_mm"], levels["level_db"].clip(lower=-40.0), marker="o", label=name)
    limit = pd.Series(ISO3095_LIMIT_DB).sort_index()
    ax.plot(limit.index, limit.values, "k--", label="ISO 3095 limit")
    ax.set(xscale="log", xlabel="wavelength (mm)", ylabel="roughness level (dB re 1 µm)")
    ax.invert_xaxis()  # long wavelengths left, as roughness spectra are drawn
    ax.legend(fontsize=7)
    return [("roughness_spectrum", fig)]


def contact_force_spectrum_figure(histories: dict[str, pd.DataFrame]) -> list:
    """`[("contact_force_spectrum", Figure)]`: each history's contact-force band levels
    (dB re 1 N, the four wheels averaged) against frequency; `[]` without histories."""
    if not histories:
        return []
    fig = Figure(figsize=(6.4, 3.6), layout="constrained")
    ax = fig.add_subplot()
    for name, frame in histories.items():
        force = 1e3 * frame[FORCE_COLUMNS].to_numpy()
        levels = force_band_levels(frame["time_s"].to_numpy(), force)
        ax.plot(levels["band_hz"], levels["level_db"], marker="o", label=name)
    ax.set(xscale="log", xlabel="frequency (Hz)", ylabel="contact force level (dB re 1 N)")
    ax.legend(fontsize=7)
    return [("contact_force_spectrum", fig)]
