"""Time-history figures: rail deflection and contact force along the track."""

from __future__ import annotations

import pandas as pd

from corrugation.report.figures.style import (
    _format_value,
    _panels,
)

__all__ = ["history_figures"]


def _history_panels(specs: list[dict]) -> list[tuple[str, list[dict]]]:
    """Group history specs: one panel per corrugated wavelength, smooth runs in each."""
    smooth = [s for s in specs if float(s.get("depth_mm", 0.0)) == 0.0]
    corrugated = [s for s in specs if float(s.get("depth_mm", 0.0)) > 0.0]
    wavelengths = sorted({float(s["wavelength_m"]) for s in corrugated})
    if not wavelengths:
        return [("smooth rail", smooth)]
    return [
        (
            f"λ = {_format_value(lam)} m",
            smooth + [s for s in corrugated if s["wavelength_m"] == lam],
        )
        for lam in wavelengths
    ]


def _history_label(spec: dict, varying: set[str]) -> str:
    depth = float(spec.get("depth_mm", 0.0))
    label = "smooth" if depth == 0.0 else f"d = {_format_value(depth)} mm"
    if "speed_kmh" in varying:
        label += f", {_format_value(spec['speed_kmh'])} km/h"
    if "axle_load_t" in varying:
        label += f", {_format_value(spec['axle_load_t'])} t"
    return label


def history_figures(specs: list[dict], histories: dict[str, pd.DataFrame]) -> list:
    """Figs. 2-3 of the paper: rail deflection under wheel 1, mid-rail deflection and
    contact force against the car body's position, smooth beside corrugated rail."""
    specs = [s for s in specs if s["name"] in histories]
    if not specs:
        return []
    varying = {k for k in ("speed_kmh", "axle_load_t") if len({s.get(k) for s in specs}) > 1}
    columns = {
        "history_rail_under_wheel": ("rail_disp_wheel_1_mm", "rail deflection, wheel 1 (mm)"),
        "history_rail_mid": ("rail_mid_disp_mm", "mid-rail deflection (mm)"),
        "history_contact_force": ("contact_force_1_kN", "contact force, wheel 1 (kN)"),
    }
    figures = []
    for name, (column, ylabel) in columns.items():
        panels = _history_panels(specs)
        fig, axes = _panels(len(panels), panel_height_in=2.8)
        for ax, (title, members) in zip(axes, panels, strict=True):
            for spec in members:
                frame = histories[spec["name"]]
                ax.plot(
                    frame["vehicle_position_m"],
                    frame[column],
                    label=_history_label(spec, varying),
                    linewidth=0.9,
                )
            ax.set(title=title, xlabel="car-body position x_v (m)", ylabel=ylabel)
            if column != "contact_force_1_kN":
                ax.invert_yaxis()  # deflection is positive downward: draw it downward
            ax.legend(loc="upper right", fontsize=7)
        figures.append((name, fig))
    return figures
