"""Calibration against reported responses: which model parameters reproduce them?

A study's `calibration:` section names target responses (a scenario, an output and the
value reported for it), a box over model parameters (`group.field` factors) and how many
points of a scrambled Sobol' sequence sample it. Every target scenario runs for every
sample as an ordinary design row (design `calibration`, `design_index` the sample,
`sweep` the target), so the runs are sharded and cached like any study's.

The misfit of a parameter point is the relative RMS over the `T` targets,
`m = sqrt(mean_t ((y_t - y*_t) / |y*_t|)^2)`. `calibrate` ranks the samples by it and
refines the best with `scipy.optimize.least_squares` in the box's unit coordinates
(logarithmic for a log-uniform parameter), running each evaluation's targets through
the same run cache (`shard_run.cached_run`), so a rerun computes nothing. Where the section
gives `plausible` ranges, the search is repeated inside them, so that the report can say
whether a physically plausible track reproduces the targets, and at what misfit.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pandas as pd
from scipy.optimize import least_squares
from scipy.stats import qmc

from corrugation.names import NAMES
from corrugation.scenario import Scenario
from corrugation.study.cache import RunCache
from corrugation.study.config import (
    MODEL_INPUTS,
    MODEL_METRICS,
    NOT_OUTPUTS,
    ConfigError,
    bounding_corners,
    corner_travel_m,
    over_budget,
)
from corrugation.study.design import run_id, run_settings
from corrugation.study.factors import factor_label, is_factor, row_parameters, split_row
from corrugation.study.io import read_parquet_checked, write_parquet_atomic
from corrugation.study.shard_run import cached_run
from corrugation.study.space import DISTRIBUTIONS, from_unit, to_unit

__all__ = [
    "DESIGN",
    "TABLES",
    "calibrate",
    "calibration_rows",
    "check_calibration",
    "design_part",
    "influence",
    "misfit",
    "relative_residuals",
    "sample_box",
    "sample_misfits",
    "write_calibration_tables",
]

DESIGN = "calibration"
# The tables `calibrate` writes (analysis/<kind>.parquet), by kind.
TABLES = (
    "calibration_samples",
    "calibration_evaluations",
    "calibration_parameters",
    "calibration_targets",
    "calibration_summary",
)
SEARCHES = ("box", "plausible")
# least_squares works in unit coordinates: a 1e-3 step is 0.1 % of the box per parameter,
# far above the runs' rounding (1e-12) and small against the box.
DIFF_STEP = 1e-3
# A target scenario whose run fails gives this residual, so the search moves away from it.
FAILED_RESIDUAL = 10.0
_DESIGN_KEYS = ("parameters", "targets", "samples", "seed")
# The sizes a target may have, in its output's unit (mm, kN, m/s², or a ratio): far
# beyond any track's response either way, and small enough that a relative residual,
# squared, stays finite.
TARGET_MAGNITUDE = (1e-6, 1e6)
LOG = logging.getLogger("corrugation.calibration")


def design_part(section: dict) -> dict:
    """The part of `calibration:` that decides the design's rows."""
    return {key: section[key] for key in _DESIGN_KEYS}


# ---------------------------------------------------------------- checks


def check_calibration(config: dict) -> None:
    """`ConfigError` (one line naming the key) for what the schema cannot check."""
    section = config["calibration"]
    if config["model"] != "vehicle_track":
        raise ConfigError(
            f"config calibration: model {config['model']} has no model parameters to "
            "calibrate; use model vehicle_track"
        )
    box = section["parameters"]
    for name, spec in box.items():
        _check_box_entry(f"calibration.parameters.{name}", name, spec)
    targets = section["targets"]
    names = [t["name"] for t in targets]
    for i, target in enumerate(targets):
        _check_target(f"calibration.targets[{i}] ({target['name']})", target, names, config)
    if len(targets) < len(box):
        raise ConfigError(
            f"config calibration.targets: {len(targets)} target(s) cannot determine "
            f"{len(box)} parameters; give at least {len(box)} targets"
        )
    n = section["samples"]
    if n < 2 or n & (n - 1):
        lower = 2 ** max(1, int(math.log2(max(n, 2))))
        raise ConfigError(
            f"config calibration.samples = {n} must be a power of two >= 2 (a Sobol' "
            f"sequence is balanced only then); e.g. {lower} or {2 * lower}"
        )
    if section["best"] > n:
        raise ConfigError(
            f"config calibration.best = {section['best']} must be <= calibration.samples = {n}"
        )
    for name, spec in section.get("plausible", {}).items():
        where = f"config calibration.plausible.{name}"
        if name not in box:
            raise ConfigError(f"{where}: not a calibrated parameter; allowed: {', '.join(box)}")
        if not spec["min"] < spec["max"]:
            raise ConfigError(
                f"{where} = [{spec['min']}, {spec['max']}] is empty or reversed; min must be < max"
            )
        if spec["max"] <= box[name]["min"] or spec["min"] >= box[name]["max"]:
            raise ConfigError(
                f"{where} = [{spec['min']}, {spec['max']}] does not meet the box "
                f"[{box[name]['min']}, {box[name]['max']}]"
            )
    _check_corners(config)


def _check_box_entry(where: str, name: str, spec: dict) -> None:
    if not is_factor(name):
        raise ConfigError(
            f"config {where}: a calibration varies model parameters written group.field "
            "(e.g. supports.stiffness_n_per_m); scenario inputs belong in the targets"
        )
    lo, hi = spec["min"], spec["max"]
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo <= 0:
        raise ConfigError(f"config {where} = [{lo}, {hi}] must be finite and > 0")
    if lo >= hi:
        raise ConfigError(f"config {where} = [{lo}, {hi}] is empty or reversed; min must be < max")
    if spec.get("distribution", "uniform") not in DISTRIBUTIONS:
        raise ConfigError(f"config {where}.distribution: allowed: {', '.join(DISTRIBUTIONS)}")


def _check_target(where: str, target: dict, names: list[str], config: dict) -> None:
    if names.count(target["name"]) > 1:
        raise ConfigError(f"config {where}: name {target['name']!r} is used twice")
    metrics = [m for m in MODEL_METRICS["vehicle_track"] if m not in NOT_OUTPUTS]
    responses = [m for m in metrics if NAMES[m].response]
    output = target["output"]
    if output not in metrics:
        raise ConfigError(
            f"config {where}.output = {output!r} is not a metric; allowed: {', '.join(responses)}"
        )
    if output not in responses:
        raise ConfigError(
            f"config {where}.output = {output!r} is a setting or count of the run, not a "
            f"response of the track; allowed: {', '.join(responses)}"
        )
    value = target["value"]
    if isinstance(value, bool) or not math.isfinite(value) or value == 0:
        raise ConfigError(
            f"config {where}.value = {value!r} must be a finite non-zero number "
            "(the misfit is relative to it)"
        )
    unit = NAMES[output].unit.replace("–", "").strip()
    unit = f" {unit}" if unit else ""
    minimum = NAMES[output].minimum
    if minimum is not None and value < minimum:
        raise ConfigError(
            f"config {where}.value = {value!r}: {output} is never below {minimum:g}{unit}; "
            f"give a value > {minimum:g}"
        )
    low, high = TARGET_MAGNITUDE
    if not low <= abs(value) <= high:
        raise ConfigError(
            f"config {where}.value = {value!r} is no physical value of {output}: its size "
            f"must lie between {low:g} and {high:g}{unit}"
        )


def _check_corners(config: dict) -> None:
    """Every target at the corners of the box that bound its runs (`bounding_corners`:
    1 + n + 4 of them for n parameters, not 2^n): a valid run within the budget."""
    section = config["calibration"]
    box = section["parameters"]
    discretisation = config["fixed"]["discretisation"]
    for i, target in enumerate(section["targets"]):
        where = f"config calibration.targets[{i}] ({target['name']})"
        inputs = _target_inputs(target)
        levels = {n: [v] for n, v in inputs.items()}
        levels |= {n: [float(s["min"]), float(s["max"])] for n, s in box.items()}
        for point in bounding_corners(levels, config):
            corner = {n: point[n] for n in box}
            _, overrides = split_row(corner)
            try:
                params = row_parameters(config["fixed"]["params"], overrides)
            except ValueError as error:
                raise ConfigError(f"config calibration.parameters: {error}") from None
            travel = corner_travel_m(params, "calibration.parameters", corner, config)
            try:
                Scenario(**inputs).validate(params.vehicle)
            except ValueError as error:
                raise ConfigError(f"{where}: {error}") from None
            problem = over_budget(inputs, discretisation, params, config["budget"], travel)
            if problem is not None:
                at = ", ".join(f"{k} = {v:g}" for k, v in corner.items())
                raise ConfigError(f"{where} at the box corner {at}: {problem}")


def _target_inputs(target: dict) -> dict:
    return {name: float(target[name]) for name in MODEL_INPUTS["vehicle_track"]}


# ---------------------------------------------------------------- design


def sample_box(section: dict) -> pd.DataFrame:
    """`samples` points of a scrambled Sobol' sequence (scipy), mapped onto the box."""
    box = section["parameters"]
    sampler = qmc.Sobol(d=len(box), scramble=True, seed=section["seed"])
    return from_unit(sampler.random(section["samples"]), box)


def calibration_rows(section: dict) -> pd.DataFrame:
    """Every target scenario at every sample, sample by sample: `design_index` (the
    sample), `sweep` (the target's name), the scenario inputs and the box's factors."""
    samples = sample_box(section)
    rows = []
    for index, point in enumerate(samples.to_dict("records")):
        for target in section["targets"]:
            rows.append(
                {"design_index": index, "sweep": target["name"], **_target_inputs(target), **point}
            )
    return pd.DataFrame(rows)


# ---------------------------------------------------------------- misfit


def relative_residuals(values: np.ndarray, reported: np.ndarray) -> np.ndarray:
    """`(y - y*) / |y*|` along the last axis (the targets)."""
    return (np.asarray(values, float) - reported) / np.abs(reported)


def misfit(residuals: np.ndarray) -> np.ndarray:
    """Relative RMS over the targets (the last axis)."""
    return np.sqrt(np.mean(np.square(residuals), axis=-1))


def target_matrix(results: pd.DataFrame, section: dict) -> pd.DataFrame:
    """The model's value of each target (columns) at each sample (rows, by
    `design_index`); NaN where the run failed."""
    rows = results[results["design"] == DESIGN]
    columns = {}
    for target in section["targets"]:
        mine = rows[rows["sweep"] == target["name"]].set_index("design_index")
        value = mine[target["output"]].astype(float)
        columns[target["name"]] = value.where(mine["status"] == "ok")
    return pd.DataFrame(columns).sort_index()


def sample_misfits(results: pd.DataFrame, section: dict) -> pd.DataFrame:
    """One row per sample: `design_index`, the parameters, `misfit`, `rank` (1 = best),
    and `plausible` (inside every `plausible` range)."""
    box = section["parameters"]
    values = target_matrix(results, section)
    reported = np.array([t["value"] for t in section["targets"]], float)
    rows = results[results["design"] == DESIGN].drop_duplicates("design_index")
    frame = rows.set_index("design_index").loc[values.index, list(box)].reset_index()
    frame["misfit"] = misfit(relative_residuals(values.to_numpy(), reported))
    frame["rank"] = frame["misfit"].rank(method="first", na_option="bottom").astype("int64")
    frame["plausible"] = _inside(frame, section.get("plausible", {}))
    return frame


def _inside(frame: pd.DataFrame, ranges: dict) -> np.ndarray:
    inside = np.ones(len(frame), dtype=bool)
    for name, spec in ranges.items():
        x = frame[name].to_numpy(float)
        inside &= (x >= spec["min"]) & (x <= spec["max"])
    return inside


def influence(samples: pd.DataFrame, box: dict, bins: int | None = None) -> pd.Series:
    """How much of the variance of `log10 misfit` over the samples each parameter
    explains on its own: the correlation ratio `η² = Var(E[y | x_j bin]) / Var(y)` over
    equal-width bins of the unit coordinate (a Sobol' sample fills them evenly)."""
    ok = samples[np.isfinite(samples["misfit"]) & (samples["misfit"] > 0)]
    y = np.log10(ok["misfit"].to_numpy())
    bins = bins or max(2, int(round(math.sqrt(len(ok)) / 2)))
    unit = to_unit(ok, box)
    shares = {}
    for j, name in enumerate(box):
        which = np.minimum((unit[:, j] * bins).astype(int), bins - 1)
        means = pd.Series(y).groupby(which).transform("mean").to_numpy()
        total = np.var(y)
        shares[name] = float(np.var(means) / total) if total > 0 else 0.0
    return pd.Series(shares)


# ---------------------------------------------------------------- refinement


class CachedTargets:
    """The targets at one parameter point, each an ordinary run through the run cache."""

    def __init__(self, study: dict, cache_dir):
        self.section = study["calibration"]
        self.fixed = study["fixed"]
        self.budget = study.get("budget")
        self.settings = run_settings(study)
        self.cache = RunCache(cache_dir)
        self.reported = np.array([t["value"] for t in self.section["targets"]], float)
        self.counts = {"computed": 0, "reused": 0, "failed": 0}

    def values(self, point: dict) -> np.ndarray:
        """Each target's output at `point` ({factor: value}); NaN for a failed run."""
        _, overrides = split_row(point)
        params = row_parameters(self.fixed.get("params"), overrides)
        values = []
        for target in self.section["targets"]:
            inputs = _target_inputs(target)
            key = run_id(inputs | point, self.settings)
            record, outcome = cached_run(
                key, inputs, "vehicle_track", self.fixed, params, self.cache, self.budget
            )
            self.counts[outcome] += 1
            values.append(
                record.get(target["output"], math.nan) if outcome != "failed" else math.nan
            )
        return np.array(values, float)

    def residuals(self, point: dict) -> np.ndarray:
        res = relative_residuals(self.values(point), self.reported)
        return np.where(np.isfinite(res), res, FAILED_RESIDUAL)


def _point(unit: np.ndarray, box: dict) -> dict:
    return {k: float(v) for k, v in from_unit(np.atleast_2d(unit), box).iloc[0].items()}


def refine(
    targets: CachedTargets, box: dict, start: dict, bounds: dict, max_evaluations: int
) -> tuple[dict, list[dict], object]:
    """`least_squares` (trust-region reflective, 2-point Jacobian) on the relative
    residuals in the box's unit coordinates, from `start`, within `bounds`
    ({name: (min, max)} in parameter units). Returns the optimum, every evaluation
    (parameters and misfit, Jacobian steps included) and scipy's result."""
    lower = to_unit(pd.DataFrame({k: [v[0]] for k, v in bounds.items()}), box)[0]
    upper = to_unit(pd.DataFrame({k: [v[1]] for k, v in bounds.items()}), box)[0]
    lower, upper = np.clip(lower, 0.0, 1.0), np.clip(upper, 0.0, 1.0)
    x0 = np.clip(to_unit(pd.DataFrame({k: [v] for k, v in start.items()}), box)[0], lower, upper)
    evaluations: list[dict] = []

    def fun(unit: np.ndarray) -> np.ndarray:
        point = _point(unit, box)
        res = targets.residuals(point)
        evaluations.append({**point, "misfit": float(misfit(res))})
        return res

    solution = least_squares(
        fun,
        x0,
        bounds=(lower, upper),
        method="trf",
        diff_step=DIFF_STEP,
        max_nfev=max_evaluations,
    )
    return _point(solution.x, box), evaluations, solution


def calibrate(study: dict, results: pd.DataFrame, cache_dir) -> dict:
    """Every table of the calibration (`TABLES`), from the gathered sample runs and the
    refinements (run through the cache)."""
    section = study["calibration"]
    box = section["parameters"]
    samples = sample_misfits(results, section)
    if not np.isfinite(samples["misfit"]).any():
        if target_matrix(results, section).isna().any(axis=1).all():
            raise ValueError("every calibration sample has a failed target run; nothing to refine")
        raise ValueError(
            "no calibration sample has a finite misfit though its runs succeeded: a "
            "target's value is too small against the model's (calibration.targets)"
        )
    targets = CachedTargets(study, cache_dir)
    plausible = section.get("plausible", {})
    searches = {"box": {name: (spec["min"], spec["max"]) for name, spec in box.items()}}
    if plausible:
        searches["plausible"] = {
            name: (max(spec["min"], plausible.get(name, spec)["min"]),
                   min(spec["max"], plausible.get(name, spec)["max"]))
            for name, spec in box.items()
        }  # fmt: skip
    optima, evaluations, summary = {}, [], []
    for search, bounds in searches.items():
        pool = samples if search == "box" else samples[samples["plausible"]]
        pool = pool if not pool.empty else samples
        best = pool.sort_values("misfit", na_position="last").iloc[0]
        start = {name: float(best[name]) for name in box}
        before = dict(targets.counts)
        optimum, evals, solution = refine(targets, box, start, bounds, section["max_evaluations"])
        optima[search] = optimum
        evaluations += [{"search": search, "evaluation": i, **e} for i, e in enumerate(evals)]
        final = float(misfit(targets.residuals(optimum)))
        summary.append(
            {
                "search": search,
                "start_sample": int(best["design_index"]),
                "start_misfit": float(best["misfit"]),
                "misfit": final,
                "evaluations": len(evals),
                "computed": targets.counts["computed"] - before["computed"],
                "reused": targets.counts["reused"] - before["reused"],
                "failed": targets.counts["failed"] - before["failed"],
                "status": int(solution.status),
                "message": str(solution.message),
            }
        )
        LOG.info(
            "%s: misfit %.4g at sample %d -> %.4g after %d evaluations (%s)",
            search, best["misfit"], best["design_index"], final, len(evals), solution.message,
        )  # fmt: skip
    LOG.info(
        "target runs: %(computed)d computed, %(reused)d reused from the cache, %(failed)d failed",
        targets.counts,
    )
    return {
        "calibration_samples": samples,
        "calibration_evaluations": pd.DataFrame(evaluations),
        "calibration_parameters": _parameter_table(section, samples, optima),
        "calibration_targets": _target_table(section, samples, targets, optima),
        "calibration_summary": pd.DataFrame(summary),
    }


def _parameter_table(section: dict, samples: pd.DataFrame, optima: dict) -> pd.DataFrame:
    box, plausible = section["parameters"], section.get("plausible", {})
    best = samples.sort_values("misfit", na_position="last").iloc[0]
    shares = influence(samples, box)
    rows = []
    for name, spec in box.items():
        label, unit = factor_label(name)
        rows.append(
            {
                "parameter": name,
                "unit": unit,
                "box_min": float(spec["min"]),
                "box_max": float(spec["max"]),
                "plausible_min": float(plausible[name]["min"]) if name in plausible else math.nan,
                "plausible_max": float(plausible[name]["max"]) if name in plausible else math.nan,
                "best_sample": float(best[name]),
                "optimum": optima["box"][name],
                "plausible_optimum": optima.get("plausible", {}).get(name, math.nan),
                "influence": float(shares[name]),
                "source": str(plausible.get(name, {}).get("source", "")),
            }
        )
    return pd.DataFrame(rows)


def _target_table(section, samples, targets: CachedTargets, optima: dict) -> pd.DataFrame:
    best = samples.sort_values("misfit", na_position="last").iloc[0]
    points = {"best_sample": {name: float(best[name]) for name in section["parameters"]}}
    points |= {"optimum" if k == "box" else "plausible_optimum": v for k, v in optima.items()}
    values = {key: targets.values(point) for key, point in points.items()}
    rows = []
    for t, target in enumerate(section["targets"]):
        row = {"target": target["name"], **_target_inputs(target), "output": target["output"]}
        row["reported"] = float(target["value"])
        for key, array in values.items():
            row[key] = float(array[t])
            row[f"{key}_residual_pct"] = (
                100.0 * (array[t] - target["value"]) / abs(target["value"])
            )
        row["note"] = str(target.get("note", ""))
        rows.append(row)
    return pd.DataFrame(rows)


def write_calibration_tables(
    study: dict,
    results_path,
    cache_dir,
    outputs: dict,
    made_from: str | None = None,
) -> dict:
    """rule calibrate: read `results.parquet`, write every table of `TABLES` to
    `outputs[kind]` (tagged `made_from`, the config hash of `config.made_from`)."""
    results = read_parquet_checked(results_path, "results")
    tables = calibrate(study, results, cache_dir)
    for kind, frame in tables.items():
        write_parquet_atomic(frame, outputs[kind], kind, made_from)
    return tables
