"""Surrogate (polynomial-chaos) Sobol' indices from a space-filling sample of its own.

`designs.surrogate: {method: pce, n, seed, degree}` adds `n` rows (design "surrogate")
on a scrambled Sobol' sequence in the unit cube (`space.from_unit` maps them as every
sampled design), run through the same shards and cache as every design. Each output
gets a sparse PCE (OpenTURNS: Legendre polynomials of total degree ≤ `degree` in the
unit-cube inputs, terms chosen by LARS with the corrected leave-one-out error, Blatman &
Sudret 2011), whose coefficients give the indices (Sudret 2008, eq. 32–33); the 95 %
intervals come from refitting on bootstrap resamples of the runs, and `q2` is the
leave-one-out Q² = 1 − Σ(y_i − ŷ_(−i))² / Σ(y_i − ȳ)² on the selected terms
(`FunctionalChaosValidation`). docs/surrogates.md says why OpenTURNS.
"""

from __future__ import annotations

import logging
import math
import os
import warnings

import numpy as np
import pandas as pd

from corrugation.study.errors import ConfigError
from corrugation.study.io import read_parquet_checked, write_parquet_atomic
from corrugation.study.space import from_unit, parameter_names, to_unit

__all__ = [
    "DEGREE_RANGE",
    "METHODS",
    "Q2_TRUSTED",
    "SURROGATE_COLUMNS",
    "SURROGATE_RESAMPLES",
    "check_surrogate",
    "fit_pce",
    "pce_indices",
    "pce_term_count",
    "surrogate_design",
    "surrogate_table",
    "write_surrogate_table",
]

log = logging.getLogger(__name__)

METHODS = ("pce",)
DEGREE_RANGE = (1, 20)
Q2_TRUSTED = 0.9  # below it, the findings call the surrogate untrusted for that output
SURROGATE_RESAMPLES = 20  # bootstrap refits (LARS included) per output
# sobol.parquet's columns (`sensitivity.SOBOL_COLUMNS`), then the fit's; the design module
# imports this one, and a shard job needs not SALib's import time.
SURROGATE_COLUMNS = ["output", "index", "parameter", "parameter_2", "value", "conf_95", "n",
                     "q2", "method"]  # fmt: skip


def pce_term_count(num_vars: int, degree: int) -> int:
    """Candidate terms of a total-degree-`degree` basis in `num_vars` inputs: C(d + p, p)."""
    return math.comb(num_vars + degree, degree)


def check_surrogate(raw: dict, parameters: dict) -> None:
    """Raise `ConfigError` (one line) for a `designs.surrogate` the fit cannot use.
    Validation stage (`config.check_config`): `raw` is the validated `designs.surrogate`
    section, before a spec exists."""
    where = "config designs.surrogate"
    if raw["method"] not in METHODS:
        raise ConfigError(f"{where}.method = {raw['method']!r}; allowed: {', '.join(METHODS)}")
    if not parameters:
        raise ConfigError(f"{where} samples the ranges of `parameters`, but none are given")
    degree, (lo, hi) = raw["degree"], DEGREE_RANGE
    if not lo <= degree <= hi:
        raise ConfigError(f"{where}.degree = {degree} must be in [{lo}, {hi}]")
    terms = pce_term_count(len(parameters), degree)
    if raw["n"] < terms:
        raise ConfigError(
            f"{where}.n = {raw['n']} is below the {terms} terms of a degree-{degree} "
            f"PCE in {len(parameters)} parameters; give n >= {terms} or a lower degree"
        )


def surrogate_design(
    parameters: dict, base: dict, names: tuple, n: int, seed: int, frame
) -> pd.DataFrame:
    """`n` rows of a scrambled Sobol' sequence (scipy), through `frame` (the design's
    `_frame`: every input column, those not varied at `base`)."""
    from scipy.stats import qmc

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # n not a power of two: still fills
        unit = qmc.Sobol(len(parameters), scramble=True, seed=seed).random(n)
    return frame(from_unit(unit, parameters), base, names)


def _openturns():
    import openturns as ot

    ot.Log.Show(ot.Log.NONE)
    return ot


def fit_pce(x_unit: np.ndarray, y: np.ndarray, degree: int):
    """The sparse PCE of `y` over the unit cube: OpenTURNS' `FunctionalChaosResult`."""
    ot = _openturns()
    d = x_unit.shape[1]
    uniform = ot.Uniform(0.0, 1.0)
    enumerate_function = ot.LinearEnumerateFunction(d)
    factory = ot.StandardDistributionPolynomialFactory(uniform)
    basis = ot.OrthogonalProductPolynomialFactory([factory] * d, enumerate_function)
    terms = enumerate_function.getStrataCumulatedCardinal(degree)
    selection = ot.LeastSquaresMetaModelSelectionFactory(ot.LARS(), ot.CorrectedLeaveOneOut())
    x, out = ot.Sample(x_unit), ot.Sample(np.asarray(y, float)[:, None])
    algo = ot.FunctionalChaosAlgorithm(
        x,
        out,
        ot.JointDistribution([uniform] * d),
        ot.FixedStrategy(basis, terms),
        ot.LeastSquaresStrategy(x, out, selection),
    )
    algo.run()
    return algo.getResult()


def pce_indices(result) -> tuple[np.ndarray, np.ndarray]:
    """First-order and total indices from the PCE's coefficients."""
    ot = _openturns()
    sobol = ot.FunctionalChaosSobolIndices(result)
    d = result.getDistribution().getDimension()
    first = np.array([sobol.getSobolIndex(j) for j in range(d)])
    total = np.array([sobol.getSobolTotalIndex(j) for j in range(d)])
    return first, total


def loo_q2(result) -> float:
    """Leave-one-out Q² of the PCE on its selected terms (the closed-form LOO of least
    squares, `FunctionalChaosValidation`)."""
    ot = _openturns()
    result.setInvolvesModelSelection(False)  # the LOO of the kept terms' refit
    return float(ot.FunctionalChaosValidation(result).computeR2Score()[0])


def _output_records(
    x_unit: np.ndarray, y: np.ndarray, names: list[str], output: str, degree: int, seed
) -> list[dict]:
    result = fit_pce(x_unit, y, degree)
    first, total = pce_indices(result)
    q2 = loo_q2(result)
    rng = np.random.default_rng(seed)
    boot = np.empty((SURROGATE_RESAMPLES, 2, len(names)))
    for b in range(SURROGATE_RESAMPLES):
        rows = rng.integers(0, len(y), len(y))
        boot[b] = pce_indices(fit_pce(x_unit[rows], y[rows], degree))
    from corrugation.study.sensitivity import CONF_LEVEL

    z = _normal_quantile(0.5 + CONF_LEVEL / 2)
    conf = z * boot.std(axis=0, ddof=1)
    return _records(output, names, np.stack([first, total]), conf, len(y), q2)


def _records(output, names, values, conf, n, q2) -> list[dict]:
    """`surrogate.parquet`'s rows of one output: S1 then ST (`values[0]`, `values[1]`,
    with their half-widths `conf`) per parameter."""
    return [
        {
            "output": output,
            "index": index,
            "parameter": name,
            "parameter_2": "",
            "value": float(values[i, j]),
            "conf_95": float(conf[i, j]),
            "n": n,
            "q2": q2,
            "method": "pce",
        }
        for i, index in enumerate(("S1", "ST"))
        for j, name in enumerate(names)
    ]


def _normal_quantile(p: float) -> float:
    from scipy import stats

    return float(stats.norm.ppf(p))


def surrogate_table(
    results: pd.DataFrame, parameters: dict, outputs: list[str], *, degree: int, seed: int
) -> pd.DataFrame:
    """S1 and ST of every output from its PCE over the surrogate design's ok runs (`n`
    the runs used), with the output's LOO `q2`; an output constant over the runs has
    NaN indices."""
    rows = results[results["design"] == "surrogate"].sort_values("design_index")
    if rows.empty:
        raise ValueError("results hold no rows with design = 'surrogate'")
    from corrugation.study.sensitivity import failed_runs_mask

    rows = rows[~failed_runs_mask(rows, outputs)]
    names = parameter_names(parameters)
    x_unit = to_unit(rows, parameters)
    records = []
    for output in outputs:
        y = rows[output].to_numpy(dtype=float)
        if np.ptp(y) == 0.0:  # constant: no indices
            nan = np.full((2, len(names)), np.nan)
            records += _records(output, names, nan, nan, len(y), np.nan)
            continue
        records += _output_records(x_unit, y, names, output, degree, seed)
    return pd.DataFrame.from_records(records, columns=SURROGATE_COLUMNS)


def write_surrogate_table(
    results_path: str | os.PathLike,
    surrogate_path: str | os.PathLike,
    *,
    parameters: dict,
    outputs: list[str],
    degree: int,
    seed: int,
    made_from: str | None = None,
) -> None:
    """Read the results table, write `surrogate.parquet` (kind "surrogate")."""
    results = read_parquet_checked(results_path, "results")
    table = surrogate_table(results, parameters, outputs, degree=degree, seed=seed)
    write_parquet_atomic(table, surrogate_path, "surrogate", made_from)
    log.info("surrogate indices:\n%s", table.to_string(index=False))
