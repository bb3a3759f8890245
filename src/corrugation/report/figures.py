"""The study's figures: one function per kind, each drawn only when its data exists.

Every function takes DataFrames (the pipeline's tables) and returns `(name, Figure)`
pairs; `write_figure` saves one as PNG (for the reports), SVG and PDF (for papers), each
file atomically. Figures are built on `matplotlib.figure.Figure` directly, so no pyplot
state and no GUI backend are involved.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator
from pathlib import Path

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from corrugation.report.calibration import FIGURE_KINDS as CALIBRATION_FIGURE_KINDS
from corrugation.report.calibration import calibration_figures
from corrugation.report.paper_figures import PAPER_FIGURE_KINDS, paper_figures
from corrugation.report.track_figures import TRACK_FIGURE_KINDS, track_figures
from corrugation.study.critical_speed import KMH_PER_MS, grid_other_factors
from corrugation.study.factors import factor_label, is_factor
from corrugation.study.io import atomic_path, read_parquet_checked
from corrugation.study.variants import primary_variant

__all__ = [
    "FIGURE_FORMATS",
    "FIGURE_KINDS",
    "STYLE",
    "describe_figure",
    "figure_sort_key",
    "make_figures",
    "quantity_label",
    "quantity_words",
    "study_figures",
    "write_figure",
]

FIGURE_FORMATS = ("png", "svg", "pdf")
PNG_DPI = 150

# One look for every figure: small serif-free type, light grid, no top/right spines.
STYLE = {
    "font.size": 8.5,
    "axes.titlesize": 9,
    "axes.labelsize": 8.5,
    "legend.fontsize": 7.5,
    "legend.frameon": False,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "lines.linewidth": 1.3,
    "lines.markersize": 4,
    "axes.prop_cycle": mpl.cycler(color=mpl.colormaps["tab10"].colors),
    "figure.constrained_layout.use": True,
    "svg.hashsalt": "corrugation",
}

# name -> (axis label, short name for titles and ticks, unit); "–" marks a dimensionless
# quantity.
QUANTITIES = {
    "depth_mm": ("corrugation depth d", "depth d", "mm"),
    "wavelength_m": ("corrugation wavelength λ", "wavelength λ", "m"),
    "axle_load_t": ("axle load Q", "axle load Q", "t"),
    "speed_kmh": ("train speed v", "speed v", "km/h"),
    "rail_disp_max_mm": ("max rail deflection under a wheel", "rail deflection", "mm"),
    "rail_disp_mid_max_mm": ("max mid-rail deflection", "mid-rail deflection", "mm"),
    "static_rail_disp_mm": ("static rail deflection", "static deflection", "mm"),
    "contact_force_max_kN": ("max contact force", "max contact force", "kN"),
    "contact_force_min_kN": ("min contact force", "min contact force", "kN"),
    "dynamic_factor": ("dynamic factor P_max/P_0", "dynamic factor", "–"),
    "wheel_disp_max_mm": ("max wheel displacement", "wheel displacement", "mm"),
    "carbody_acc_max_ms2": ("max car-body acceleration", "car-body acceleration", "m/s²"),
    "contact_loss": ("contact loss", "contact loss", "share of runs"),
    "y": ("Ishigami function y", "y", "–"),
    "x1": ("x1", "x1", "–"),
    "x2": ("x2", "x2", "–"),
    "x3": ("x3", "x3", "–"),
}

# name prefix -> (title, caption). The longest matching prefix describes a figure.
FIGURE_KINDS = {
    "history_rail_under_wheel": (
        "Rail deflection under the front wheel",
        "Rail deflection under wheel 1 (positive downward) against the car body's position, "
        "smooth rail beside corrugated rail, one panel per corrugation wavelength "
        "(the paper's Fig. 2). The first 3 m of travel are settling and left out of metrics.",
    ),
    "history_rail_mid": (
        "Mid-rail deflection",
        "Deflection of the rail node at mid-length (a sleeper node) as the vehicle passes, "
        "smooth beside corrugated rail, one panel per wavelength (the paper's Fig. 3).",
    ),
    "history_contact_force": (
        "Contact force under the front wheel",
        "Wheel-rail contact force of wheel 1 against the car body's position; below zero "
        "(linear contact) or at zero (Hertz contact) the wheel has lost contact.",
    ),
    "oat_": (
        "One-at-a-time sweep",
        "Each output against one parameter, the others held at the study's base point "
        "(the paper's Fig. 4 for axle load, Fig. 5 for speed). Failed runs are left out.",
    ),
    "critical_speed": (
        "Critical speed against wavelength",
        "Speed of the largest response on the speed grid for each wavelength, refined by a "
        "parabola through the grid maximum and its neighbours (filled markers); open markers "
        "sit on the grid's edge and are left out of the fit. The line is the least-squares "
        "constant-frequency fit v_cr = f_res·λ (the paper's Fig. 6).",
    ),
    "grid_": (
        "Response over speed and wavelength",
        "The output over the full-factorial speed x wavelength grid (other parameters at "
        "base, one panel per level of any further grid factor); white markers are the "
        "critical speeds, the dashed line the constant-frequency fit. Blank cells failed.",
    ),
    "contact_loss_by_design": (
        "Share of runs with contact loss, by design",
        "Share of successful runs in which any contact force fell below zero (linear "
        "contact) or any wheel left the rail (Hertz contact); counts above the bars.",
    ),
    "contact_loss_grid": (
        "Share of runs with contact loss over speed and wavelength",
        "Share of the grid's successful runs with contact loss in each speed x wavelength "
        "cell (averaged over any further grid factor).",
    ),
    "sobol_indices": (
        "Sobol' indices",
        "First-order (S1) and total (ST) Sobol' indices of each output with 95 % bootstrap "
        "confidence intervals. ST - S1 is the share of variance from interactions.",
    ),
    "sobol_s2": (
        "Second-order Sobol' indices",
        "Second-order Sobol' indices S2 of each parameter pair, with their 95 % bootstrap "
        "half-widths.",
    ),
    "sobol_convergence": (
        "Convergence of the Sobol' indices",
        "S1 (dashed) and ST (solid) from the first N base samples of the same Sobol' "
        "sequence, with 95 % bootstrap bands: settled indices no longer move with N.",
    ),
    "morris": (
        "Morris screening",
        "Mean absolute elementary effect μ* against its standard deviation σ (unit-cube "
        "steps), with the 95 % interval of μ*. Far right: influential; high σ: non-linear "
        "or interacting. Dashed: σ = μ*.",
    ),
    **PAPER_FIGURE_KINDS,
    **TRACK_FIGURE_KINDS,
}
FIGURE_KINDS.update(CALIBRATION_FIGURE_KINDS)

FIGURE_ORDER = [
    "history_rail_under_wheel",
    "history_rail_mid",
    "history_contact_force",
    "oat_",
    "critical_speed",
    "grid_",
    "contact_loss_by_design",
    "contact_loss_grid",
    "sobol_indices",
    "sobol_s2",
    "sobol_convergence",
    "morris",
    "calibration_misfit_map",
    *PAPER_FIGURE_KINDS,
    *TRACK_FIGURE_KINDS,
]


def _quantity(name: str) -> tuple[str, str, str]:
    """(label, short name, unit); a model-parameter factor's from its field name."""
    if name in QUANTITIES or not is_factor(name):
        return QUANTITIES.get(name, (name, name, "–"))
    label, unit = factor_label(name)
    return label, label, unit


def quantity_label(name: str) -> str:
    """Axis label with unit: `"train speed v (km/h)"`; unknown names stand as they are."""
    label, _, unit = _quantity(name)
    return f"{label} ({unit})"


def quantity_words(name: str) -> tuple[str, str]:
    """(label, unit) for sentences: `("train speed v", "km/h")`; "–" if dimensionless."""
    label, _, unit = _quantity(name)
    return label, unit


def _quantity_unit(name: str) -> str:
    return _quantity(name)[2]


def _short_name(name: str) -> str:
    return _quantity(name)[1]


def _figure_kind(name: str) -> str:
    matches = [prefix for prefix in FIGURE_KINDS if name.startswith(prefix)]
    if not matches:
        raise ValueError(f"figure {name!r} has no entry in FIGURE_KINDS")
    return max(matches, key=len)


def describe_figure(name: str) -> tuple[str, str]:
    """The title and caption of the figure called `name` (e.g. `oat_speed_kmh`)."""
    kind = _figure_kind(name)
    title, caption = FIGURE_KINDS[kind]
    if kind in ("oat_", "grid_"):
        title = f"{title}: {_short_name(name[len(kind) :])}"
    return title, caption


def figure_sort_key(name: str) -> tuple[int, str]:
    """Report order: the order of `FIGURE_ORDER`, then by name."""
    return FIGURE_ORDER.index(_figure_kind(name)), name


def _grid_shape(n_panels: int, max_cols: int = 3) -> tuple[int, int]:
    cols = min(n_panels, max_cols)
    return math.ceil(n_panels / cols), cols


def _panels(n_panels: int, panel_width_in: float = 3.3, panel_height_in: float = 2.7):
    """A figure of `n_panels` axes in rows of at most three; unused axes removed."""
    rows, cols = _grid_shape(n_panels)
    fig = Figure(figsize=(max(panel_width_in * cols, 4.5), panel_height_in * rows + 0.5))
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax in axes[n_panels:]:
        ax.remove()
    return fig, list(axes[:n_panels])


def _figure_legend(fig: Figure, ax: Axes, max_cols: int = 4) -> None:
    """One legend for all panels, below them, from the entries of `ax`."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="outside lower center", ncols=min(len(labels), max_cols))


def _ok(rows: pd.DataFrame) -> pd.DataFrame:
    return rows[rows["status"] == "ok"]


def _format_value(value: float | str) -> str:
    return value if isinstance(value, str) else f"{value:.5g}"  # str: a track-model factor


def _base_text(base: dict, skip: set[str]) -> str:
    parts = [
        f"{_short_name(name)} = {_format_value(value)} {_quantity_unit(name)}"
        for name, value in base.items()
        if name not in skip
    ]
    return ", ".join(parts)


# --- time histories -------------------------------------------------------------------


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


# --- one-at-a-time sweeps ---------------------------------------------------------------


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


# --- critical speed and the speed x wavelength grid ---------------------------------------


def _combos(frame: pd.DataFrame, other: list[str]) -> Iterator[tuple[str, pd.DataFrame]]:
    """(label, rows) per combination of the other grid factors (one, unlabeled, if none)."""
    if not other:
        yield "", frame
        return
    for key, group in frame.groupby(other, sort=True):
        key = key if isinstance(key, tuple) else (key,)
        label = ", ".join(
            f"{_short_name(n)} = {_format_value(v)} {_quantity_unit(n)}"
            for n, v in zip(other, key, strict=True)
        )
        yield label, group


def _fit_row(fit: pd.DataFrame | None, output: str, values: pd.Series, other: list[str]):
    if fit is None or fit.empty:
        return None
    match = fit[fit["output"] == output]
    for name in other:
        match = match[match[name] == values[name]]
    return None if match.empty else match.iloc[0]


def critical_speed_figure(
    critical: pd.DataFrame, fit: pd.DataFrame | None, other: list[str]
) -> list:
    """Fig. 6 of the paper: critical speed against wavelength, with `v = 3.6 f_res λ`."""
    if critical is None or critical.empty:
        return []
    outputs = list(dict.fromkeys(critical["output"]))
    fig, axes = _panels(len(outputs))
    for ax, output in zip(axes, outputs, strict=True):
        rows = critical[critical["output"] == output]
        colors = mpl.colormaps["tab10"].colors
        for color, (label, group) in zip(colors, _combos(rows, other), strict=False):
            edge = group["on_edge"].astype(bool)
            row = _fit_row(fit, output, group.iloc[0], other)
            fitted = row is not None and np.isfinite(row["f_res_hz"])
            text = f"f_res = {row['f_res_hz']:.1f} Hz" if fitted else "no interior maximum"
            ax.plot(
                group.loc[~edge, "wavelength_m"],
                group.loc[~edge, "speed_critical_kmh"],
                "o",
                color=color,
                label=f"{label}: {text}" if label else text,
            )
            ax.plot(
                group.loc[edge, "wavelength_m"],
                group.loc[edge, "speed_critical_kmh"],
                "o",
                mfc="none",
                color=color,
            )
            if fitted:
                lam = np.linspace(0.0, group["wavelength_m"].max() * 1.05, 50)
                ax.plot(lam, KMH_PER_MS * row["f_res_hz"] * lam, "-", color=color, linewidth=0.9)
        ax.set(
            title=_short_name(output),
            xlabel=quantity_label("wavelength_m"),
            ylabel="critical speed v_cr (km/h)",
        )
        ax.set_xlim(left=0.0)
        ax.set_ylim(bottom=0.0)
    _figure_legend(fig, axes[0], max_cols=2)
    return [("critical_speed", fig)]


def _cell_edges(values: np.ndarray, log: bool) -> np.ndarray:
    """Cell boundaries halfway between grid levels (geometrically on a log axis)."""
    v = np.log(values) if log else np.asarray(values, float)
    if v.size == 1:
        edges = np.array([v[0] - 0.5, v[0] + 0.5]) if not log else v[0] + np.array([-0.1, 0.1])
    else:
        mid = 0.5 * (v[1:] + v[:-1])
        edges = np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])
    return np.exp(edges) if log else edges


def _heat_map(ax: Axes, frame: pd.DataFrame, column: str, cmap: str, **kwargs):
    table = frame.pivot_table(
        index="wavelength_m", columns="speed_kmh", values=column, aggfunc="mean", dropna=False
    )
    speeds, lams = table.columns.to_numpy(float), table.index.to_numpy(float)
    log = lams.min() > 0 and lams.max() / lams.min() >= 4.0
    mesh = ax.pcolormesh(
        _cell_edges(speeds, False),
        _cell_edges(lams, log),
        np.ma.masked_invalid(table.to_numpy(float)),
        cmap=cmap,
        **kwargs,
    )
    if log:
        ax.set_yscale("log")
        ax.set_yticks(lams, [_format_value(lam) for lam in lams])
        ax.yaxis.set_minor_locator(mpl.ticker.NullLocator())
    ax.set(xlabel=quantity_label("speed_kmh"), ylabel=quantity_label("wavelength_m"))
    ax.grid(False)
    return mesh


def grid_figures(
    results: pd.DataFrame,
    outputs: list[str],
    factors: list[str],
    critical: pd.DataFrame | None,
    fit: pd.DataFrame | None,
) -> list:
    """Each output over the speed x wavelength grid, critical speeds on top."""
    rows = results[results["design"] == "grid"]
    if rows.empty or "wavelength_m" not in factors:
        return []
    other = grid_other_factors(factors)
    rows = rows.assign(**{o: rows[o].where(rows["status"] == "ok") for o in outputs})
    figures = []
    for output in outputs:
        combos = list(_combos(rows, other))
        fig, axes = _panels(len(combos), panel_width_in=3.6)
        for ax, (label, group) in zip(axes, combos, strict=True):
            mesh = _heat_map(
                ax, group.assign(**{output: group[output].astype(float)}), output, "viridis"
            )
            fig.colorbar(mesh, ax=ax, label=quantity_label(output))
            _overlay_critical(ax, group, output, other, critical, fit)
            ax.set_title(label or _short_name(output))
        figures.append((f"grid_{output}", fig))
    return figures


def _overlay_critical(ax, group, output, other, critical, fit) -> None:
    if critical is None or critical.empty:
        return
    rows = critical[critical["output"] == output]
    for name in other:
        rows = rows[rows[name] == group[name].iloc[0]]
    limits = ax.get_xlim(), ax.get_ylim()
    ax.plot(
        rows["speed_critical_kmh"],
        rows["wavelength_m"],
        "o",
        mfc="white",
        mec="black",
        markersize=4.5,
    )
    row = _fit_row(fit, output, group.iloc[0], other)
    if row is not None and np.isfinite(row["f_res_hz"]):
        lam = np.geomspace(*limits[1], 50)
        ax.plot(KMH_PER_MS * row["f_res_hz"] * lam, lam, "--", color="white", linewidth=1.0)
        ax.text(
            0.97,
            0.03,
            f"f_res = {row['f_res_hz']:.1f} Hz",
            transform=ax.transAxes,
            ha="right",
            va="bottom",
            color="white",
            fontsize=7.5,
        )
    ax.set_xlim(limits[0])
    ax.set_ylim(limits[1])


# --- contact loss ---------------------------------------------------------------------------


def contact_loss_figures(results: pd.DataFrame, factors: list[str] | None) -> list:
    """The share of successful runs with contact loss: by design, and over the grid."""
    if "contact_loss" not in results.columns:
        return []
    ok = _ok(results)
    if ok.empty:
        return []
    figures = []
    by_design = ok.groupby("design", sort=True)["contact_loss"].agg(["sum", "count"])
    fig = Figure(figsize=(4.5, 2.8))
    ax = fig.subplots()
    share = by_design["sum"] / by_design["count"]
    bars = ax.bar(by_design.index, share, color="tab:red", alpha=0.8)
    labels = [
        f"{int(s)}/{int(c)}" for s, c in zip(by_design["sum"], by_design["count"], strict=True)
    ]
    ax.bar_label(bars, labels=labels, fontsize=7.5, padding=2)
    ax.set(xlabel="design", ylabel="runs with contact loss (share of runs)", ylim=(0, 1.1))
    figures.append(("contact_loss_by_design", fig))
    grid = ok[ok["design"] == "grid"]
    if not grid.empty and factors and "wavelength_m" in factors:
        fig = Figure(figsize=(4.8, 3.2))
        ax = fig.subplots()
        mesh = _heat_map(
            ax,
            grid.assign(loss=grid["contact_loss"].astype(float)),
            "loss",
            "Reds",
            vmin=0.0,
            vmax=1.0,
        )
        fig.colorbar(mesh, ax=ax, label="runs with contact loss (share of runs)")
        figures.append(("contact_loss_grid", fig))
    return figures


# --- Sobol' and Morris -----------------------------------------------------------------------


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
        n = int(rows["n"].iloc[0])
        ax.set(title=f"{_short_name(output)} (N = {n})", ylabel="Sobol' index (–)")
    _figure_legend(fig, axes[0])
    return fig


def _sobol_s2(second: pd.DataFrame) -> Figure:
    outputs = list(dict.fromkeys(second["output"]))
    fig, axes = _panels(len(outputs), panel_height_in=2.9)
    for ax, output in zip(axes, outputs, strict=True):
        rows = second[second["output"] == output]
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
    axes[0].plot([], [], "-", color="grey", label="ST")
    axes[0].plot([], [], "--", color="grey", label="S1")
    _figure_legend(fig, axes[0], max_cols=6)
    return fig


def morris_figure(morris: pd.DataFrame | None) -> list:
    """μ* against σ per output, parameters annotated."""
    if morris is None or morris.empty:
        return []
    outputs = list(dict.fromkeys(morris["output"]))
    fig, axes = _panels(len(outputs), panel_height_in=2.8)
    for ax, output in zip(axes, outputs, strict=True):
        rows = morris[morris["output"] == output]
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


# --- all of them -------------------------------------------------------------------------------


def study_figures(
    config: dict,
    results: pd.DataFrame,
    tables: dict[str, pd.DataFrame],
    histories: dict[str, pd.DataFrame],
) -> list[tuple[str, Figure]]:
    """Every figure the study's data supports; `tables` is keyed by kind (`sobol`, ...).
    A study with variants draws its first variant here, and all of them in the paper
    figures (`report.paper_figures`) when it is a `paper_check` study."""
    every_variant = results
    results, tables = primary_variant(config, results, tables)
    outputs = list(config["outputs"])
    factors = list(config.get("designs", {}).get("grid", {}).get("factors", {}))
    critical, fit = tables.get("critical_speed"), tables.get("critical_speed_fit")
    other = grid_other_factors(factors) if factors else []
    with mpl.rc_context(STYLE):
        return [
            *history_figures(list(config.get("histories") or []), histories),
            *oat_figures(results, outputs, dict(config.get("base") or {})),
            *critical_speed_figure(critical, fit, other),
            *grid_figures(results, outputs, factors, critical, fit),
            *contact_loss_figures(results, factors),
            *sobol_figures(tables.get("sobol"), tables.get("sobol_convergence")),
            *morris_figure(tables.get("morris")),
            *calibration_figures(config, tables),
            *paper_figures(config, every_variant),
            *track_figures(config, results),
        ]


def write_figure(fig: Figure, out_dir: str | os.PathLike, name: str) -> list[Path]:
    """Save `fig` as `<name>.png`, `.svg` and `.pdf` in `out_dir`, each atomically."""
    paths = []
    for fmt in FIGURE_FORMATS:
        path = Path(out_dir) / f"{name}.{fmt}"
        metadata = {"png": {}, "svg": {"Date": None}, "pdf": {"CreationDate": None}}[fmt]
        with mpl.rc_context(STYLE), atomic_path(path) as tmp:
            fig.savefig(tmp, format=fmt, dpi=PNG_DPI, metadata=metadata)
        paths.append(path)
    return paths


def make_figures(
    config: dict,
    results_path: str | os.PathLike,
    table_paths: dict[str, str | os.PathLike],
    history_paths: dict[str, str | os.PathLike],
    out_dir: str | os.PathLike,
) -> list[Path]:
    """Read the tables, draw every figure they support into `out_dir`; return the files."""
    results = read_parquet_checked(results_path, "results")
    tables = {kind: read_parquet_checked(path, kind) for kind, path in table_paths.items()}
    histories = {name: read_parquet_checked(p, "history") for name, p in history_paths.items()}
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    written = []
    for name, fig in study_figures(config, results, tables, histories):
        written += write_figure(fig, out_dir, name)
    return written
