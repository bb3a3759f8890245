"""The paper's claims set beside a study's runs: the comparison table, the Δt and
support sweeps, and sentences that say what they show.

Everything here is a function of `results.parquet` of a study with `paper_check: true`
(`config/paper.yaml`): the three settings are the variants `paper_discretisation`,
`converged_linear` and `converged_hertz`; the Δt sweep the variants whose
`fixed.discretisation` is an explicit step (`dt_*`); the support sweep the variants that
vary a `supports.*` factor on their grid. The paper's values are MODEL.md's last section.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from corrugation.study.critical_speed import KMH_PER_MS, critical_speed_table
from corrugation.study.factors import factor_label
from corrugation.study.variants import VARIANT

__all__ = [
    "CLAIMS",
    "COMPARISON_COLUMNS",
    "GRID_NEEDS",
    "SETTINGS",
    "VERDICT_RULE",
    "comparison_table",
    "dt_sweep_table",
    "paper_sentences",
    "paper_tables",
    "support_sweep_table",
    "verdict",
]

RESPONSE = "rail_disp_max_mm"
SETTINGS = ("paper_discretisation", "converged_linear", "converged_hertz")
JUDGED = "converged_linear"  # the paper's model (linear contact), solved to convergence
TOLERANCE = 0.10  # relative: "within 10 % of the paper's value"
TREND_SHARE = 0.10  # a trend counts if the change is at least this share of the paper's
SCENARIO = ("depth_mm", "wavelength_m", "axle_load_t", "speed_kmh")
COMPARISON_COLUMNS = ("claim", "unit", "paper", *SETTINGS, "verdict", *SCENARIO)
NOMINAL_T = 14.875
FIG5_T = 14.0
FIG5_SPEEDS = (50.0, 100.0, 150.0, 200.0)
FIG5_PAPER_MM = (3.1, 3.8, 4.7, 4.6)
PAPER_SMOOTH_MM = 2.0
# The scenario values each setting's grid must reach (as a grid factor's values, or its
# base): Fig. 5's four speeds at 14 t, λ 0.2 m, d 0.5 mm; the critical-speed line.
GRID_NEEDS = {"axle_load_t": (FIG5_T,), "depth_mm": (0.5,), "wavelength_m": (0.2,),
              "speed_kmh": FIG5_SPEEDS}  # fmt: skip

VERDICT_RULE = (
    "A claim is reproduced when the converged model with linear contact (the paper's "
    f"model, solved to convergence) comes within {TOLERANCE * 100:.0f} % of the paper's value; "
    "trend only when it does not, but its change from the claim before it (smooth rail "
    "to 0.5 mm to 1 mm, 10 t to 22 t, one speed to the next; for a change or a "
    "correlation, the value itself) has the paper's sign and at least a tenth of the "
    "paper's size; not reproduced otherwise."
)


@dataclass(frozen=True)
class Claim:
    """One number the paper reports, where our runs hold it, and what it follows on."""

    claim: str
    unit: str
    paper: float
    scenario: dict  # the row's scenario columns; a missing one is NaN (several runs)
    reference: str | None = None  # the claim whose change it describes; "zero": itself
    kind: str = "run"  # run | wavelength_change | critical_speed | critical_rank


def _run(depth=0.5, wavelength=0.2, axle=NOMINAL_T, speed=100.0) -> dict:
    return {"depth_mm": depth, "wavelength_m": wavelength, "axle_load_t": axle, "speed_kmh": speed}


CLAIMS = (
    Claim("smooth_rail_disp", "mm", 2.0, _run(depth=0.0)),
    Claim("depth_0.5_rail_disp", "mm", 3.0, _run(), "smooth_rail_disp"),
    Claim("depth_1.0_rail_disp", "mm", 4.0, _run(depth=1.0), "depth_0.5_rail_disp"),
    Claim(
        "wavelength_1m_change_pct",
        "%",
        -40.0,
        {"depth_mm": 0.5, "axle_load_t": NOMINAL_T, "speed_kmh": 100.0},
        "zero",
        "wavelength_change",
    ),
    Claim("axle_10t_rail_disp", "mm", 2.4, _run(axle=10.0)),
    Claim("axle_22t_rail_disp", "mm", 3.97, _run(axle=22.0), "axle_10t_rail_disp"),
    *(
        Claim(
            f"speed_{v:.0f}_rail_disp",
            "mm",
            mm,
            _run(axle=FIG5_T, speed=v),
            f"speed_{FIG5_SPEEDS[i - 1]:.0f}_rail_disp" if i else None,
        )
        for i, (v, mm) in enumerate(zip(FIG5_SPEEDS, FIG5_PAPER_MM, strict=True))
    ),
    Claim(
        "critical_speed_0.2m_kmh",
        "km/h",
        150.0,
        {"depth_mm": 0.5, "wavelength_m": 0.2, "axle_load_t": FIG5_T},
        None,
        "critical_speed",
    ),
    Claim(
        "critical_speed_rises_with_wavelength",
        "Spearman rank correlation",
        1.0,
        {"depth_mm": 0.5, "axle_load_t": FIG5_T},
        "zero",
        "critical_rank",
    ),
)


# ---------------------------------------------------------------- our values


def _ok(rows: pd.DataFrame) -> pd.DataFrame:
    return rows[(rows["status"] == "ok") & np.isfinite(rows[RESPONSE].astype(float))]


def _match(rows: pd.DataFrame, values: dict) -> pd.DataFrame:
    mask = np.ones(len(rows), dtype=bool)
    for name, value in values.items():
        mask &= np.isclose(rows[name].to_numpy(float), value, rtol=1e-12, atol=0.0)
    return rows[mask]


def _variant_rows(results: pd.DataFrame, variant: str) -> pd.DataFrame:
    if VARIANT not in results:
        raise ValueError("results have no `variant` column: is this a paper_check study?")
    return _ok(results[results[VARIANT] == variant])


def _response_at(rows: pd.DataFrame, scenario: dict) -> float:
    """The response of the one distinct run at `scenario` (NaN if it failed or is absent)."""
    found = _match(rows, scenario).drop_duplicates("run_id")
    return float(found[RESPONSE].iloc[0]) if len(found) else math.nan


def _critical_line(rows: pd.DataFrame) -> pd.DataFrame:
    """Critical speeds per wavelength on the grid at the paper's 14 t."""
    grid = _match(rows[rows["design"] == "grid"], {"axle_load_t": FIG5_T, "depth_mm": 0.5})
    if grid.empty:
        return pd.DataFrame(columns=["wavelength_m", "speed_critical_kmh"])
    return critical_speed_table(grid, [RESPONSE], [])


def _spearman(x: np.ndarray, y: np.ndarray) -> float:
    if len(x) < 3:
        return math.nan
    rx, ry = pd.Series(x).rank().to_numpy(), pd.Series(y).rank().to_numpy()
    if np.std(rx) == 0 or np.std(ry) == 0:
        return 0.0
    return float(np.corrcoef(rx, ry)[0, 1])


def claim_value(rows: pd.DataFrame, claim: Claim) -> float:
    """Our value of one claim, from one variant's successful runs."""
    if claim.kind == "run":
        return _response_at(rows, claim.scenario)
    if claim.kind == "wavelength_change":
        long = _response_at(rows, claim.scenario | {"wavelength_m": 1.0})
        short = _response_at(rows, claim.scenario | {"wavelength_m": 0.2})
        return 100.0 * (long / short - 1.0)
    line = _critical_line(rows)
    if claim.kind == "critical_speed":
        at = line[np.isclose(line["wavelength_m"].to_numpy(float), 0.2)]
        return float(at["speed_critical_kmh"].iloc[0]) if len(at) else math.nan
    return _spearman(line["wavelength_m"].to_numpy(float), line["speed_critical_kmh"].to_numpy())


# ---------------------------------------------------------------- verdict


def verdict(paper: float, ours: float, paper_change: float, our_change: float) -> str:
    """`VERDICT_RULE` for one claim; the changes are NaN for a claim with no reference."""
    if not math.isfinite(ours):
        return "no result"
    if abs(ours - paper) <= TOLERANCE * abs(paper):
        return "reproduced"
    if (
        math.isfinite(paper_change)
        and math.isfinite(our_change)
        and paper_change != 0.0
        and np.sign(our_change) == np.sign(paper_change)
        and abs(our_change) >= TREND_SHARE * abs(paper_change)
    ):
        return "trend only"
    return "not reproduced"


def _change(values: dict[str, float], claim: Claim, value: float) -> float:
    if claim.reference is None:
        return math.nan
    if claim.reference == "zero":
        return value
    return value - values[claim.reference]


def comparison_table(results: pd.DataFrame) -> pd.DataFrame:
    """One row per claim: the paper's value, ours under each setting, the verdict (on
    `converged_linear`, by `VERDICT_RULE`) and the claim's scenario (NaN where a row
    combines several runs)."""
    ours = {
        setting: {c.claim: claim_value(_variant_rows(results, setting), c) for c in CLAIMS}
        for setting in SETTINGS
    }
    paper = {c.claim: c.paper for c in CLAIMS}
    records = []
    for claim in CLAIMS:
        judged = ours[JUDGED][claim.claim]
        record = {"claim": claim.claim, "unit": claim.unit, "paper": claim.paper}
        record |= {setting: ours[setting][claim.claim] for setting in SETTINGS}
        record["verdict"] = verdict(
            claim.paper,
            judged,
            _change(paper, claim, claim.paper),
            _change(ours[JUDGED], claim, judged),
        )
        record |= {name: claim.scenario.get(name, math.nan) for name in SCENARIO}
        records.append(record)
    return pd.DataFrame.from_records(records, columns=list(COMPARISON_COLUMNS))


# ---------------------------------------------------------------- why they differ


def _fig5_rows(rows: pd.DataFrame) -> pd.DataFrame:
    rows = _match(rows[rows["design"] == "grid"], {"axle_load_t": FIG5_T, "depth_mm": 0.5})
    rows = _match(rows, {"wavelength_m": 0.2})
    return rows[rows["speed_kmh"].isin(FIG5_SPEEDS)]


def _paper_at(speeds: pd.Series) -> np.ndarray:
    lookup = dict(zip(FIG5_SPEEDS, FIG5_PAPER_MM, strict=True))
    return speeds.map(lookup).to_numpy(float)


def dt_sweep_table(results: pd.DataFrame, config: dict) -> pd.DataFrame:
    """Fig. 5's cases against the time step: each explicit-step variant, then
    `converged_linear` (the converged step and mesh) as the end point."""
    names = [n for n, s in (config.get("variants") or {}).items() if _explicit_step(s)]
    parts = []
    for name in [*names, "converged_linear"]:
        rows = _fig5_rows(_variant_rows(results, name)).drop_duplicates("run_id")
        parts.append(rows.assign(setting=name))
    frame = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()
    columns = ["speed_kmh", "setting", "dt_s", "elements_per_bay", RESPONSE]
    frame = frame[columns].sort_values(["speed_kmh", "dt_s"], ascending=[True, False])
    frame = frame.assign(paper_mm=_paper_at(frame["speed_kmh"]))
    return frame.reset_index(drop=True)


def _explicit_step(spec: dict | None) -> bool:
    return isinstance(((spec or {}).get("fixed") or {}).get("discretisation"), dict)


def support_sweep_table(results: pd.DataFrame, config: dict) -> pd.DataFrame:
    """Fig. 5's cases against each support factor a variant varies on its grid, the
    other support values at the study's (MODEL.md's unless `fixed.params` says)."""
    parts = []
    for name, spec in (config.get("variants") or {}).items():
        factors = (((spec or {}).get("designs") or {}).get("grid") or {}).get("factors", {})
        for factor in (f for f in factors if f.startswith("supports.")):
            rows = _fig5_rows(_variant_rows(results, name)).drop_duplicates("run_id")
            parts.append(
                pd.DataFrame(
                    {
                        "parameter": factor,
                        "value": rows[factor].to_numpy(float),
                        "speed_kmh": rows["speed_kmh"].to_numpy(float),
                        RESPONSE: rows[RESPONSE].to_numpy(float),
                        "static_rail_disp_mm": rows["static_rail_disp_mm"].to_numpy(float),
                    }
                )
            )
    columns = ["parameter", "value", "speed_kmh", RESPONSE, "static_rail_disp_mm"]
    if not parts:
        return pd.DataFrame(columns=[*columns, "paper_mm"])
    frame = pd.concat(parts, ignore_index=True).sort_values(["parameter", "value", "speed_kmh"])
    frame = frame.assign(paper_mm=_paper_at(frame["speed_kmh"]))
    return frame.reset_index(drop=True)


def paper_tables(results: pd.DataFrame, config: dict) -> dict[str, pd.DataFrame]:
    """The report's paper tables by key: comparison, Δt sweep, support sweep."""
    return {
        "paper_comparison": comparison_table(results),
        "paper_dt_sweep": dt_sweep_table(results, config),
        "paper_supports": support_sweep_table(results, config),
    }


# ---------------------------------------------------------------- sentences


def _mm(x: float) -> str:
    return f"{x:.2f} mm"


def _num(x: float) -> str:
    return f"{x:.3g}"


def _verdict_sentence(comparison: pd.DataFrame) -> str:
    counts = comparison["verdict"].value_counts()
    parts = [
        f"{counts.get(v, 0)} {v}"
        for v in ("reproduced", "trend only", "not reproduced", "no result")
        if counts.get(v, 0) or v != "no result"
    ]
    return (
        f"Of the paper's {len(comparison)} claims, the converged model with linear contact "
        f"gives {', '.join(parts)}."
    )


def _headline_sentence(comparison: pd.DataFrame) -> str:
    row = comparison.set_index("claim").loc["depth_0.5_rail_disp"]
    smooth = comparison.set_index("claim").loc["smooth_rail_disp"]
    return (
        "At 0.5 mm, λ 0.2 m, 100 km/h the rail deflects "
        f"{_mm(row['paper_discretisation'])} with the paper's discretisation, "
        f"{_mm(row['converged_linear'])} converged with linear contact and "
        f"{_mm(row['converged_hertz'])} with Hertz contact, against the paper's "
        f"{row['paper']:g} mm; over the smooth rail ({_mm(smooth['converged_linear'])} "
        f"against {smooth['paper']:g} mm) the corrugation adds "
        f"{_mm(row['converged_linear'] - smooth['converged_linear'])}, the paper "
        f"{row['paper'] - smooth['paper']:g} mm."
    )


def _dt_sentences(dt_sweep: pd.DataFrame) -> list[str]:
    """How far any time step of the sweep moves a Fig. 5 value from its converged one,
    against how far the paper's values lie from the converged ones."""
    if dt_sweep.empty:
        return []
    converged = dt_sweep[dt_sweep["setting"] == "converged_linear"].set_index("speed_kmh")
    steps = dt_sweep[dt_sweep["setting"] != "converged_linear"]
    if converged.empty or steps.empty:
        return []
    end = converged.loc[steps["speed_kmh"], RESPONSE].to_numpy()
    moved = (steps[RESPONSE] - end).abs()
    worst = steps.loc[moved.idxmax()]
    gaps = converged["paper_mm"] - converged[RESPONSE]
    explains = moved.max() >= 0.5 * gaps.abs().min()
    conclusion = (
        "so the step could account for a good part of the difference"
        if explains
        else "so the paper's time step does not explain its larger numbers"
    )
    return [
        f"From Δt = {steps['dt_s'].max() * 1e3:.3g} ms down to the converged step "
        f"({converged['dt_s'].max() * 1e3:.2g}–{converged['dt_s'].min() * 1e3:.2g} ms), "
        f"no step moves a Fig. 5 rail deflection more than {_mm(moved.max())} from its "
        f"converged value (the most: Δt = {worst['dt_s'] * 1e3:.3g} ms at "
        f"{worst['speed_kmh']:g} km/h, {_mm(worst[RESPONSE])} against "
        f"{_mm(converged.loc[worst['speed_kmh'], RESPONSE])}), while the paper's four "
        f"values lie {gaps.min():.2f}–{gaps.max():.2f} mm above the converged ones, "
        f"{conclusion}."
    ]


def _aliasing_sentence(results: pd.DataFrame) -> list[str]:
    """The paper's discretisation against the converged one over the whole speed grid."""
    lines = {}
    for setting in ("paper_discretisation", "converged_linear"):
        rows = _variant_rows(results, setting)
        grid = _match(rows[rows["design"] == "grid"], {"axle_load_t": FIG5_T, "depth_mm": 0.5})
        lines[setting] = grid.drop_duplicates("run_id").set_index(["wavelength_m", "speed_kmh"])
    converged = lines["converged_linear"][[RESPONSE]].add_suffix("_converged")
    both = lines["paper_discretisation"][[RESPONSE]].join(converged, how="inner")
    if both.empty:
        return []
    difference = both[RESPONSE] - both[f"{RESPONSE}_converged"]
    wavelength, speed = difference.abs().idxmax()
    spread = both[f"{RESPONSE}_converged"]
    both_ways = difference.max() > 0.05 and difference.min() < -0.05  # mm
    shape = (
        "in both directions: its speed curves have peaks and dips that the converged "
        f"ones, within {spread.min():.2f}–{spread.max():.2f} mm, do not"
        if both_ways
        else f"one way only (the converged runs span {spread.min():.2f}–{spread.max():.2f} mm)"
    )
    return [
        f"Over the whole speed x wavelength grid the paper's Δt and mesh differ from the "
        f"converged runs by up to {_mm(difference.abs().max())} (at λ {wavelength:g} m, "
        f"{speed:g} km/h: {_mm(both.loc[(wavelength, speed), RESPONSE])} against "
        f"{_mm(spread.loc[(wavelength, speed)])}), {shape}."
    ]


def _resonance_sentence(results: pd.DataFrame) -> list[str]:
    """The frequency our critical speeds follow (`v_cr / λ`, median over the interior
    maxima) against the one the paper's 150 km/h at λ 0.2 m implies."""
    line = _critical_line(_variant_rows(results, JUDGED))
    line = line[~line["on_edge"].astype(bool)] if "on_edge" in line else line
    if line.empty:
        return []
    f_hz = line["speed_critical_kmh"] / KMH_PER_MS / line["wavelength_m"]
    ours = float(np.median(f_hz))
    implied = 150.0 / KMH_PER_MS / 0.2
    return [
        f"Our critical speeds (converged, linear) sit where v/λ ≈ {ours:.0f} Hz (median "
        f"over {len(line)} wavelengths), which puts λ 0.2 m's at "
        f"{ours * 0.2 * KMH_PER_MS:.0f} km/h; the paper's 150 km/h at λ 0.2 m would need "
        f"a resonance near {implied:.0f} Hz, {implied / ours:.1f} times higher."
    ]


def _sci(x: float) -> str:
    """3 significant figures, exponent without '+' or leading zero: 5e3, 2.75e6."""
    text = f"{x:.3g}"
    if "e" not in text:
        return text
    mantissa, exponent = text.split("e")
    return f"{mantissa}e{int(exponent)}"


def _support_sentences(supports: pd.DataFrame) -> list[str]:
    sentences = []
    for parameter, group in supports.groupby("parameter", sort=False):
        label, unit = factor_label(parameter)
        scores = []
        for value, line in group.groupby("value", sort=True):
            error = line[RESPONSE] - line["paper_mm"]
            peak = float(line.loc[line[RESPONSE].idxmax(), "speed_kmh"])
            rms = float(np.sqrt(np.mean(error**2)))
            static = float(line["static_rail_disp_mm"].iloc[0])
            scores.append((rms, value, peak, static))
        rms, value, peak, static = min(scores)
        values = group["value"]
        sentences.append(
            f"Over {label} from {_sci(values.min())} to {_sci(values.max())} {unit} the "
            f"Fig. 5 deflections range over {group[RESPONSE].min():.2f}–"
            f"{group[RESPONSE].max():.2f} mm (the paper: {min(FIG5_PAPER_MM):g}–"
            f"{max(FIG5_PAPER_MM):g} mm); the closest, {_sci(value)} {unit}, is {rms:.2f} mm "
            f"RMS from the paper's four values, peaks at {peak:g} km/h (the paper: 150 km/h) "
            f"and deflects {static:.2f} mm statically (the paper's smooth rail: 2 mm)."
        )
    if not supports.empty:
        sentences.append(_support_conclusion(supports))
    return sentences


def _support_conclusion(supports: pd.DataFrame) -> str:
    """Which support value, if any, matches the paper's four speeds; and the dynamic part
    (maximum less static deflection) the sweep reaches against the paper's."""
    matches = []
    for (parameter, value), line in supports.groupby(["parameter", "value"], sort=True):
        error = (line[RESPONSE] - line["paper_mm"]).abs()
        if (error <= TOLERANCE * line["paper_mm"]).all():
            label, unit = factor_label(parameter)
            matches.append(f"{label} {_sci(value)} {unit}")
    dynamic = supports[RESPONSE] - supports["static_rail_disp_mm"]
    top = supports.loc[dynamic.idxmax()]
    label, unit = factor_label(top["parameter"])
    paper_dynamic = np.asarray(FIG5_PAPER_MM) - PAPER_SMOOTH_MM
    reach = (
        f"The dynamic part of the deflection (maximum less static) reaches at most "
        f"{_mm(dynamic.max())} in the sweep ({label} {_sci(top['value'])} {unit}, "
        f"{top['speed_kmh']:g} km/h), against {paper_dynamic.min():.1f}–"
        f"{paper_dynamic.max():.1f} mm in the paper's Fig. 5 over its {PAPER_SMOOTH_MM:g} mm "
        "smooth-rail deflection"
    )
    if matches:
        return (
            f"{reach}; {', '.join(matches)} brings all four speeds within "
            f"{TOLERANCE * 100:.0f} % of the paper, so an unstated support could explain "
            "its numbers there (check its static deflection above)."
        )
    return (
        f"{reach}; no support value swept brings all four speeds within "
        f"{TOLERANCE * 100:.0f} % of the paper, so neither unstated support parameter "
        "explains the paper's numbers on its own."
    )


def paper_sentences(
    comparison: pd.DataFrame,
    dt_sweep: pd.DataFrame | None = None,
    supports: pd.DataFrame | None = None,
    results: pd.DataFrame | None = None,
) -> list[str]:
    """The findings of a paper check, in sentences generated from its tables (and, with
    `results`, from the paper's discretisation against the converged one on the grid)."""
    sentences = [VERDICT_RULE, _verdict_sentence(comparison), _headline_sentence(comparison)]
    if dt_sweep is not None:
        sentences += _dt_sentences(dt_sweep)
    if results is not None:
        sentences += _resonance_sentence(results) + _aliasing_sentence(results)
    if supports is not None:
        sentences += _support_sentences(supports)
    return sentences
