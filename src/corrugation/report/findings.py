"""What a study found, in sentences generated from its analysis tables.

`findings(config, results, tables)` runs every function of `FINDERS` over the study's
results table and analysis tables (`docs/pipeline.md`) and returns their `Finding`s in
order. Each finder says nothing when its table or metric is absent, so a study without
a design says nothing about it. A study kind adds its own sentences by appending a
finder (same signature, returning `[]` when its tables are absent) to `FINDERS`, or by
passing ready sentences to `findings(..., extra=[...])`.

The rules the sentences apply, each stated where it is used:

- ranking (Sobol'): parameters by total index `ST`; those with `ST < NEGLIGIBLE_ST` are
  named together and not ranked.
- too wide to rank: two neighbours in the ranking whose 95 % intervals overlap
  (`ST_i - ST_j < c_i + c_j`). Intervals shrink as `1/√n`, so the base sample that
  separates them is `n' = n ((c_i + c_j) / (ST_i - ST_j))²`, rounded up to a power of
  two (Sobol' sequences are balanced at powers of two); Morris the same in `μ*` and
  trajectories.
- interactions: `ST - S1 ≥ INTERACTION_MIN` and larger than `c_ST + c_S1`; a pair's
  `S2 ≥ INTERACTION_MIN` with its interval clear of zero.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from corrugation.report.figures import quantity_words
from corrugation.study.sensitivity import sobol_block_size

__all__ = [
    "FINDERS",
    "INTERACTION_MIN",
    "MAX_SUGGESTED_N",
    "NEGLIGIBLE_ST",
    "TOPIC_TITLES",
    "Finding",
    "contact_loss_findings",
    "critical_speed_findings",
    "findings",
    "grouped",
    "morris_findings",
    "overlapping_neighbours",
    "reading_rules",
    "run_findings",
    "sobol_findings",
    "suggested_n",
]

NEGLIGIBLE_ST = 0.05
INTERACTION_MIN = 0.05
NEGLIGIBLE_MU_STAR_SHARE = 0.05  # of the largest μ* of the output
MAX_SUGGESTED_N = 2**20
CLEAR_SPLIT = 0.75  # balanced accuracy above which one input's threshold is "where"
MAX_LISTED_RUNS = 3
POOR_FIT_SHARE = 0.2  # RMS residual of the f_res fit, as a share of the mean v_cr
MAX_ERROR_CHARS = 90

TOPIC_TITLES = {
    "sensitivity": "Which parameters drive which output",
    "critical_speed": "Critical speeds",
    "contact_loss": "Contact loss",
    "runs": "Runs",
}


@dataclass(frozen=True)
class Finding:
    """One generated sentence: under which topic, about which output, a warning or not."""

    topic: str
    text: str
    output: str = ""
    warning: bool = False


Finder = Callable[[dict, pd.DataFrame, dict[str, pd.DataFrame]], list[Finding]]


# --- words and numbers ---------------------------------------------------------------------


def _name(quantity: str) -> str:
    return quantity_words(quantity)[0]


def _unit(quantity: str) -> str:
    unit = quantity_words(quantity)[1]
    return "" if unit in ("–", "share of runs") else unit


def _with_unit(value: str, quantity: str) -> str:
    unit = _unit(quantity)
    return f"{value} {unit}" if unit else value


def _sentence(text: str) -> str:
    """Capitalise the first word unless it is a symbol (`x1`, `λ`)."""
    first = text.split(" ", 1)[0]
    if len(first) > 2 and first.isalpha():
        return text[0].upper() + text[1:]
    return text


def _join(items: list[str]) -> str:
    if len(items) <= 2:
        return " and ".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def _g(value: float) -> str:
    """`value` to four significant figures: 0.5, 14.88, 100."""
    return f"{value:.4g}" if np.isfinite(value) else "–"


def _index(value: float, conf: float) -> str:
    return f"{value:.2f} ± {conf:.2f}"


def _pct(part: int, whole: int) -> str:
    if not whole:
        return "–"
    share = 100.0 * part / whole
    return f"{share:.1f} %" if share < 1 else f"{share:.0f} %"


# --- the rules -----------------------------------------------------------------------------


def overlapping_neighbours(values, confs) -> list[tuple[int, int]]:
    """Index pairs `(i, j)` of neighbours in the descending ranking of `values` whose
    intervals `value ± conf` overlap: `values[i] - values[j] < confs[i] + confs[j]`."""
    values, confs = np.asarray(values, float), np.asarray(confs, float)
    order = np.argsort(-values, kind="stable")
    return [
        (int(i), int(j))
        for i, j in zip(order[:-1], order[1:], strict=True)
        if values[i] - values[j] < confs[i] + confs[j]
    ]


def suggested_n(n: int, gap: float, conf_sum: float, power_of_two: bool = True) -> int | None:
    """The sample size at which intervals `conf_sum` wide at `n` shrink (as `1/√n`) below
    `gap`: `n (conf_sum / gap)²`, rounded up (to a power of two); None when that exceeds
    `MAX_SUGGESTED_N` or the gap is zero."""
    if gap <= 0 or not np.isfinite(conf_sum):
        return None
    needed = n * (conf_sum / gap) ** 2
    if needed > MAX_SUGGESTED_N:
        return None
    needed = max(math.ceil(needed - 1e-9), n + 1)
    return 2 ** math.ceil(math.log2(needed)) if power_of_two else needed


# --- sensitivity ---------------------------------------------------------------------------


def _sobol_wide(sobol: pd.DataFrame, output: str) -> pd.DataFrame:
    """S1, ST and their half-widths per parameter of one output, by descending ST."""
    rows = sobol[sobol["output"] == output]
    first = rows[rows["index"] == "S1"].set_index("parameter")
    total = rows[rows["index"] == "ST"].set_index("parameter")
    frame = pd.DataFrame(
        {
            "S1": first["value"],
            "c_S1": first["conf_95"],
            "ST": total["value"],
            "c_ST": total["conf_95"],
        }
    ).reindex(total.index)
    return frame.sort_values("ST", ascending=False, kind="stable")


def _ranking_warning(
    output: str,
    frame: pd.DataFrame,
    n: int,
    symbol: str,
    sample: str,
    power_of_two: bool,
    runs_per_sample: int,
) -> Finding | None:
    """The too-wide-interval warning for one output, or None when the ranking holds.

    `frame` holds `value`, `conf` and `floor` per parameter, sorted by `value`."""
    names = list(frame.index)
    pairs = [  # positions in `frame`; the larger of the two must be ranked
        (i, j)
        for i, j in overlapping_neighbours(frame["value"], frame["conf"])
        if frame["value"].iloc[i] >= frame["floor"].iloc[i]
    ]
    if not pairs:
        return None
    chains: list[list[int]] = []
    for i, j in pairs:
        if chains and chains[-1][-1] == i:
            chains[-1].append(j)
        else:
            chains.append([i, j])
    clauses = [
        " – ".join(
            f"{_name(names[k])} ({_index(frame['value'].iloc[k], frame['conf'].iloc[k])})"
            for k in chain
        )
        for chain in chains
    ]
    needed = [
        suggested_n(
            n,
            frame["value"].iloc[i] - frame["value"].iloc[j],
            frame["conf"].iloc[i] + frame["conf"].iloc[j],
            power_of_two,
        )
        for i, j in pairs
    ]
    if any(value is None for value in needed):
        advice = (
            f"at least one pair is too close to separate with under {MAX_SUGGESTED_N} {sample}: "
            "as far as this study can tell, those two are equally important"
        )
    else:
        m = max(needed)
        advice = f"about {m} {sample} would separate them ({m * runs_per_sample} runs; now {n})"
    text = (
        f"The sample is too small to rank the parameters of the {_name(output)}: the 95 % "
        f"intervals of {symbol} of neighbours in the ranking overlap along {'; '.join(clauses)}. "
        f"Intervals shrink as 1/√n, so {advice}."
    )
    return Finding("sensitivity", text, output, warning=True)


def _sobol_output(sobol: pd.DataFrame, output: str) -> list[Finding]:
    frame = _sobol_wide(sobol, output)
    second_order = bool(((sobol["output"] == output) & (sobol["index"] == "S2")).any())
    block = sobol_block_size(len(frame), second_order)  # runs per base sample
    n = int(sobol.loc[sobol["output"] == output, "n"].iloc[0])
    if frame["ST"].isna().all():
        text = f"The {_name(output)} does not vary over the Sobol' sample: it has no indices."
        return [Finding("sensitivity", text, output)]
    frame = frame.dropna(subset=["ST"])
    major = frame[frame["ST"] >= NEGLIGIBLE_ST]
    minor = frame[frame["ST"] < NEGLIGIBLE_ST]
    out = []
    if not major.empty:
        first, *rest = list(major.itertuples())
        text = (
            f"{_name(first.Index)} explains {_index(first.ST, first.c_ST)} of the variance "
            f"of the {_name(output)}"
        )
        if rest:
            text += ", " + _join([f"{_name(r.Index)} {_index(r.ST, r.c_ST)}" for r in rest])
        text += f" (total Sobol' index ST with its 95 % interval, N = {n} base samples)."
    else:
        text = f"No parameter explains {NEGLIGIBLE_ST} or more of the {_name(output)}'s variance."
    if not minor.empty:
        names = _join([_name(p) for p in minor.index])
        verb = "explains" if len(minor) == 1 else "each explain"
        text += f" {_sentence(names)} {verb} less than {NEGLIGIBLE_ST} (ST)."
    out.append(Finding("sensitivity", _sentence(text), output))
    out += _sobol_interactions(sobol, output, major)
    warning = _ranking_warning(
        output,
        frame.assign(value=frame["ST"], conf=frame["c_ST"], floor=NEGLIGIBLE_ST),
        n,
        "ST",
        "base samples",
        power_of_two=True,
        runs_per_sample=block,
    )
    if warning is not None:
        out.append(warning)
    elif len(major) > 1:
        text = (
            f"The ranking for the {_name(output)} holds: no two neighbours' 95 % intervals of "
            "ST overlap."
        )
        out.append(Finding("sensitivity", text, output))
    return out


def _sobol_interactions(sobol: pd.DataFrame, output: str, major: pd.DataFrame) -> list[Finding]:
    gap = major["ST"] - major["S1"]
    interacting = major[(gap >= INTERACTION_MIN) & (gap > major["c_ST"] + major["c_S1"])]
    second = sobol[(sobol["output"] == output) & (sobol["index"] == "S2")]
    pairs = second[(second["value"] >= INTERACTION_MIN) & (second["value"] > second["conf_95"])]
    pairs = pairs.sort_values("value", ascending=False)
    if interacting.empty and pairs.empty:
        return []
    parts = [f"{_name(p)} (ST − S1 = {row.ST - row.S1:.2f})" for p, row in interacting.iterrows()]
    text = (
        f"Interactions carry part of the variance of the {_name(output)}: "
        f"{_join(parts)} act{'s' if len(parts) == 1 else ''} partly through other parameters"
        if parts
        else f"Interactions carry part of the variance of the {_name(output)}"
    )
    if not pairs.empty:
        named = [
            f"{_name(r.parameter)} × {_name(r.parameter_2)} ({_index(r.value, r.conf_95)})"
            for r in pairs.itertuples()
        ]
        text += f"; second-order index S2 of {_join(named)}"
    return [Finding("sensitivity", text + ".", output)]


def sobol_findings(config: dict, results: pd.DataFrame, tables: dict) -> list[Finding]:
    """Per output: the ST ranking, interactions and the too-wide-interval warning."""
    sobol = tables.get("sobol")
    if sobol is None or sobol.empty:
        return []
    out = []
    for output in dict.fromkeys(sobol["output"]):
        out += _sobol_output(sobol, output)
    morris = tables.get("morris")
    if morris is not None and not morris.empty:
        out += _morris_agreement(sobol, morris)
    return out


def _morris_agreement(sobol: pd.DataFrame, morris: pd.DataFrame) -> list[Finding]:
    """Whether Morris screening puts the same parameter first as Sobol' ST, per output."""
    agree, differ = [], []
    for output in dict.fromkeys(sobol["output"]):
        total = sobol[(sobol["output"] == output) & (sobol["index"] == "ST")]
        total = total.dropna(subset=["value"])
        screen = morris[morris["output"] == output].dropna(subset=["mu_star"])
        if total.empty or screen.empty:
            continue
        top_sobol = total.loc[total["value"].idxmax(), "parameter"]
        top_morris = screen.loc[screen["mu_star"].idxmax(), "parameter"]
        if top_sobol == top_morris:
            agree.append(f"{_name(top_sobol)} for the {_name(output)}")
        else:
            differ.append(
                f"for the {_name(output)} Morris ranks {_name(top_morris)} first where Sobol' "
                f"ranks {_name(top_sobol)}"
            )
    out = []
    if agree:
        text = f"Morris screening puts the same parameter first: {_join(agree)}."
        out.append(Finding("sensitivity", text))
    if differ:
        text = f"Morris screening disagrees on the first parameter: {'; '.join(differ)}."
        out.append(Finding("sensitivity", _sentence(text)))
    return out


def _morris_output(morris: pd.DataFrame, output: str) -> list[Finding]:
    rows = morris[morris["output"] == output].set_index("parameter")
    rows = rows.sort_values("mu_star", ascending=False, kind="stable")
    r = int(rows["trajectories"].iloc[0])
    top = rows["mu_star"].max()
    if not np.isfinite(top) or top == 0:
        text = f"The {_name(output)} does not change along the Morris trajectories."
        return [Finding("sensitivity", text, output)]
    floor = NEGLIGIBLE_MU_STAR_SHARE * top
    major = rows[rows["mu_star"] >= floor]
    minor = rows[rows["mu_star"] < floor]
    effects = [
        f"{_name(p)} by {_with_unit(_index(row.mu_star, row.mu_star_conf_95), output)}"
        for p, row in major.iterrows()
    ]
    text = (
        f"Over its full range, {effects[0]} on average moves the {_name(output)}"
        + (f"; then {_join(effects[1:])}" if len(effects) > 1 else "")
        + f" (Morris μ* with its 95 % interval, {r} trajectories)."
    )
    if not minor.empty:
        text += f" {_sentence(_join([_name(p) for p in minor.index]))}: under 5 % of that."
    out = [Finding("sensitivity", text, output)]
    curved = major[major["sigma"] > major["mu_star"]]
    if not curved.empty:
        names = _join([_name(p) for p in curved.index])
        text = (
            f"For the {_name(output)}, σ exceeds μ* for {names}: an effect that is "
            "non-linear or depends on the other parameters."
        )
        out.append(Finding("sensitivity", text, output))
    warning = _ranking_warning(
        output,
        rows.assign(value=rows["mu_star"], conf=rows["mu_star_conf_95"], floor=floor),
        r,
        "μ*",
        "trajectories",
        power_of_two=False,
        runs_per_sample=len(rows) + 1,
    )
    if warning is not None:
        out.append(warning)
    return out


def morris_findings(config: dict, results: pd.DataFrame, tables: dict) -> list[Finding]:
    """Per output, when the study has no Sobol' indices: the μ* ranking, σ and the warning."""
    morris = tables.get("morris")
    if morris is None or morris.empty or tables.get("sobol") is not None:
        return []
    out = []
    for output in dict.fromkeys(morris["output"]):
        out += _morris_output(morris, output)
    return out


# --- critical speeds -----------------------------------------------------------------------


def _grid_speeds(config: dict, results: pd.DataFrame) -> tuple[float, float]:
    speeds = config.get("designs", {}).get("grid", {}).get("factors", {}).get("speed_kmh")
    if not speeds:
        speeds = results.loc[results["design"] == "grid", "speed_kmh"]
    return float(min(speeds)), float(max(speeds))


def _combo_text(values: dict, other: list[str]) -> str:
    return _join([f"{_name(f)} = {_with_unit(_g(values[f]), f)}" for f in other])


def _critical_body(line: pd.DataFrame, fit: pd.DataFrame | None, span: tuple[float, float]):
    """The critical speeds of one speed line per wavelength, and its f_res fit."""
    interior = line[~line["on_edge"].astype(bool)]
    edge = line[line["on_edge"].astype(bool)]
    parts = [
        f"{row.speed_critical_kmh:.0f} km/h at λ = {_g(row.wavelength_m)} m "
        f"({row.resonance_frequency_hz:.1f} Hz)"
        for row in interior.itertuples()
    ]
    clauses = [_join(parts)] if parts else []
    for top in (False, True):
        rows = edge[(edge["speed_critical_kmh"] >= span[1]) == top]
        if rows.empty:
            continue
        speed = rows["speed_critical_kmh"].iloc[0]
        clauses.append(
            f"at λ = {_join([_g(w) for w in rows['wavelength_m']])} m the largest response sits "
            f"at the grid's {'top' if top else 'bottom'} speed ({speed:.0f} km/h), so the "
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
            name = f"the {_name(output)}"
            if len(other) == 1:
                factor = other[0]
                levels_text = _join([_g(v[factor]) for v in levels])
                name += f" at {_name(factor)} = {_with_unit(levels_text, factor)}"
            elif other:
                name += " at " + _join([_combo_text(v, other) for v in levels])
            names.append(name)
        text = f"Critical speeds of {_join(names)}: {body}."
        out.append(Finding("critical_speed", text, next(iter(by_output))))
    return out


# --- where in the inputs --------------------------------------------------------------------


def _input_names(config: dict, results: pd.DataFrame) -> list[str]:
    designs = config.get("designs", {})
    names = [*config.get("parameters", {}), *config.get("base", {})]
    names += [*designs.get("grid", {}).get("factors", {})]
    names += [*designs.get("oat", {}).get("levels", {})]
    names += [c for c in results.columns if "." in c]
    numeric = []
    for name in dict.fromkeys(names):
        if name in results.columns and pd.api.types.is_numeric_dtype(results[name]):
            if results[name].nunique(dropna=True) > 1:
                numeric.append(name)
    return numeric


def _best_split(values: np.ndarray, flag: np.ndarray) -> tuple[float, float, bool]:
    """The threshold on `values` that best separates `flag`: (balanced accuracy, threshold,
    above) with `flag` predicted where `values >= threshold` (above) or `<=` (not above)."""
    best = (0.5, np.nan, True)
    n_pos, n_neg = flag.sum(), (~flag).sum()
    if n_pos == 0 or n_neg == 0:
        return best
    levels = np.unique(values)
    for threshold in levels[1:]:
        upper = values >= threshold
        score = 0.5 * ((upper & flag).sum() / n_pos + (~upper & ~flag).sum() / n_neg)
        if score > best[0]:
            best = (score, float(threshold), True)
    for threshold in levels[:-1]:
        lower = values <= threshold
        score = 0.5 * ((lower & flag).sum() / n_pos + (~lower & ~flag).sum() / n_neg)
        if score > best[0]:
            best = (score, float(threshold), False)
    return best


def _where(rows: pd.DataFrame, flag: np.ndarray, names: list[str], what: str) -> str:
    """One sentence on the input region where `flag` holds (the best one-input split)."""
    splits = []
    for name in names:
        values = rows[name].to_numpy(float)
        keep = np.isfinite(values)
        if keep.sum() < 2:
            continue
        score, threshold, above = _best_split(values[keep], flag[keep])
        if np.isfinite(threshold):
            splits.append((score, name, threshold, above))
    if not splits:
        return ""
    score, name, threshold, above = max(splits, key=lambda s: s[0])
    values = rows[name].to_numpy(float)
    inside = values >= threshold if above else values <= threshold
    region = f"{_name(name)} {'≥' if above else '≤'} {_with_unit(f'{threshold:.3g}', name)}"
    counts = (
        f"{int((inside & flag).sum())} of {int(inside.sum())} runs there against "
        f"{int((~inside & flag).sum())} of {int((~inside).sum())} elsewhere"
    )
    if score >= CLEAR_SPLIT:
        return f"They lie mostly at {region}: {what} in {counts}."
    return f"No single input bounds them; they are most frequent at {region} ({what} in {counts})."


def contact_loss_findings(config: dict, results: pd.DataFrame, tables: dict) -> list[Finding]:
    """The share of successful runs that lose contact, by design, and where in the inputs."""
    if "contact_loss" not in results.columns:
        return []
    ok = results[results["status"] == "ok"]
    if "run_id" in ok.columns:
        ok = ok.drop_duplicates("run_id")
    if ok.empty:
        return []
    lost = ok["contact_loss"].fillna(False).to_numpy(bool)
    if not lost.any():
        text = f"The wheels keep contact with the rail in all {len(ok)} successful runs."
        return [Finding("contact_loss", text)]
    by_design = ok.assign(lost=lost).groupby("design", sort=True)["lost"].agg(["sum", "count"])
    designs = _join([f"{d} {int(r['sum'])} of {int(r['count'])}" for d, r in by_design.iterrows()])
    text = (
        f"A wheel loses contact in {int(lost.sum())} of {len(ok)} successful runs "
        f"({_pct(int(lost.sum()), len(ok))}; {designs})."
    )
    where = _where(ok, lost, _input_names(config, ok), "contact is lost")
    return [Finding("contact_loss", f"{text} {where}".strip())]


# --- runs ---------------------------------------------------------------------------------


def _run_inputs(row: pd.Series, names: list[str]) -> str:
    return ", ".join(f"{_name(n)} = {_with_unit(_g(float(row[n])), n)}" for n in names)


def run_findings(config: dict, results: pd.DataFrame, tables: dict) -> list[Finding]:
    """How many runs failed, in which designs, with which errors and where in the inputs."""
    unique = results.drop_duplicates("run_id") if "run_id" in results.columns else results
    failed_mask = (unique["status"] != "ok").to_numpy()
    n, n_failed = len(unique), int(failed_mask.sum())
    if not n_failed:
        return [Finding("runs", f"All {n} runs succeeded.")]
    failed = unique[failed_mask]
    designs = _join([f"{d} {k}" for d, k in failed["design"].value_counts(sort=False).items()])
    errors = failed["error"] if "error" in failed.columns else pd.Series("", failed.index)
    errors = errors.fillna("").astype(str).str.slice(0, MAX_ERROR_CHARS)
    messages = _join([f"“{e}” ({k}×)" for e, k in errors.value_counts().items()])
    text = f"{n_failed} of {n} runs failed ({_pct(n_failed, n)}; {designs}): {messages}."
    names = _input_names(config, unique)
    if n_failed <= MAX_LISTED_RUNS:
        listed = "; ".join(_run_inputs(row, names) for _, row in failed.iterrows())
        text += f" Their inputs: {listed}."
    else:
        text += " " + _where(unique, failed_mask, names, "runs fail")
    out = [Finding("runs", text.strip(), warning=True)]
    out += _dropped_samples(config, tables)
    return out


def _dropped_samples(config: dict, tables: dict) -> list[Finding]:
    sobol = tables.get("sobol")
    planned = config.get("designs", {}).get("sobol", {}).get("n")
    if sobol is None or sobol.empty or not planned:
        return []
    used = int(sobol["n"].min())
    if used >= planned:
        return []
    text = (
        f"The Sobol' indices use {used} of the {planned} base samples: every block that "
        "holds a failed run was dropped."
    )
    return [Finding("runs", text, warning=True)]


FINDERS: list[Finder] = [
    sobol_findings,
    morris_findings,
    critical_speed_findings,
    contact_loss_findings,
    run_findings,
]


def findings(
    config: dict,
    results: pd.DataFrame,
    tables: dict[str, pd.DataFrame],
    extra: Iterable[Finding | str] = (),
) -> list[Finding]:
    """Every finder's sentences in `FINDERS` order, then `extra` (a `str` goes under
    the topic "study")."""
    out = [finding for finder in FINDERS for finding in finder(config, results, tables)]
    out += [e if isinstance(e, Finding) else Finding("study", str(e)) for e in extra]
    return out


def reading_rules(items: list[Finding]) -> str:
    """The rules behind the sentences, for the topics `items` cover, in one paragraph."""
    topics = {f.topic for f in items}
    sobol = any("Sobol'" in f.text for f in items if f.topic == "sensitivity")
    rules = []
    if "sensitivity" in topics and sobol:
        rules.append(
            "ST is the share of an output's variance a parameter accounts for, alone and "
            "through interactions; parameters are ranked by ST, those below "
            f"{NEGLIGIBLE_ST} are not ranked; two neighbours in the ranking are told apart "
            "when their 95 % intervals do not overlap, and the n suggested otherwise is "
            "n·((c_i + c_j)/(ST_i − ST_j))², from the 1/√n shrinking of the intervals, "
            f"rounded up to a power of two; ST − S1 ≥ {INTERACTION_MIN}, beyond its "
            "uncertainty, counts as an interaction."
        )
    elif "sensitivity" in topics:
        rules.append(
            "μ* is the mean absolute change of the output over a parameter's full range "
            "(Morris); parameters under 5 % of the largest μ* are not ranked; neighbours are "
            "told apart when their 95 % intervals do not overlap; σ > μ* marks a non-linear "
            "or interacting effect."
        )
    if "critical_speed" in topics:
        rules.append(
            "A critical speed is the speed of the largest response per wavelength, refined "
            "by a parabola; f_res is the least-squares fit v_cr = f_res·λ over the interior "
            f"maxima, called poor when its RMS residual passes {100 * POOR_FIT_SHARE:.0f} % "
            "of the mean critical speed."
        )
    if "contact_loss" in topics or "runs" in topics:
        rules.append(
            "Where runs lose contact or fail is the one input threshold that best separates "
            "them from the others (balanced accuracy; “mostly” above "
            f"{CLEAR_SPLIT})."
        )
    return " ".join(rules)


def topic_title(topic: str) -> str:
    """The heading a topic's findings sit under."""
    return TOPIC_TITLES.get(topic, topic.replace("_", " ").capitalize())


def grouped(items: list[Finding]) -> list[tuple[str, list[Finding]]]:
    """`(heading, findings)` per topic, in the order topics first appear."""
    topics = dict.fromkeys(f.topic for f in items)
    return [(topic_title(t), [f for f in items if f.topic == t]) for t in topics]
