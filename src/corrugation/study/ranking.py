"""Which estimator ranks each output: the study's verdict over its sensitivity tables.

A study may hold several estimates of the same total-order indices: Sobol' (Saltelli)
on its own sample, and a polynomial-chaos surrogate on another. Each is judged per
output by the rule that stops the Sobol' rounds (`study.rounds.output_status`,
`ranked`): among the inputs with `ST >= NEGLIGIBLE_ST`, no two neighbours' 95 %
intervals overlap, unless both are `width` or narrower (then the two are tied). The
verdict takes, in this order:

1. Sobol' ST when its ranking resolves: model-free, its intervals are honest;
2. else the surrogate's ST when its leave-one-out Q² is `Q2_TRUSTED` or more (the
   surrogate reproduces the output) and its bootstrap intervals resolve the ranking;
3. else none, with every estimator's reason: which neighbours overlap and the n the
   1/√n trend asks for, or the surrogate's Q².

Nothing here draws or words a sentence (`report/findings/ranking.py` does).
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from corrugation.study.rounds import NEGLIGIBLE_ST, UNTIL_DEFAULTS, OutputStatus, output_status
from corrugation.study.sensitivity import sobol_block_size
from corrugation.study.surrogate import Q2_TRUSTED

__all__ = ["ESTIMATORS", "Judged", "Verdict", "judge", "ranking_groups", "verdicts"]

ESTIMATORS = ("sobol", "surrogate")


@dataclass(frozen=True)
class Judged:
    """One estimator's ST of one output, judged: its runs, status, ranking groups (tied
    inputs share a group, by descending ST, inputs under `NEGLIGIBLE_ST` left out), and
    for the surrogate its Q² (None for Sobol')."""

    estimator: str
    runs: int
    n: int
    status: OutputStatus
    groups: tuple[tuple[str, ...], ...]
    q2: float | None = None

    @property
    def trusted(self) -> bool:
        return self.q2 is None or self.q2 >= Q2_TRUSTED

    @property
    def ranks(self) -> bool:
        return self.trusted and self.status.resolved


@dataclass(frozen=True)
class Verdict:
    """The estimator that ranks `output` (None when none does) and every estimator's
    judgement, in `ESTIMATORS` order."""

    output: str
    chosen: Judged | None
    judged: tuple[Judged, ...]


def ranking_groups(table: pd.DataFrame, output: str, status: OutputStatus) -> tuple:
    """The inputs with `ST >= NEGLIGIBLE_ST` by descending ST, tied neighbours grouped."""
    rows = table[(table["output"] == output) & (table["index"] == "ST")]
    rows = rows.dropna(subset=["value"]).sort_values("value", ascending=False, kind="stable")
    major = rows.loc[rows["value"] >= NEGLIGIBLE_ST, "parameter"]
    tied = {frozenset(pair) for pair in status.tied}
    groups: list[list[str]] = []
    for name in major:
        if groups and frozenset((groups[-1][-1], name)) in tied:
            groups[-1].append(name)
        else:
            groups.append([name])
    return tuple(tuple(g) for g in groups)


def judge(
    table: pd.DataFrame, output: str, estimator: str, runs_per_sample: int, width: float
) -> Judged | None:
    """One estimator's table (`sobol.parquet`'s or `surrogate.parquet`'s columns) judged
    for `output`; None when the table holds no ST of it or every ST is NaN (a constant
    output)."""
    rows = table[(table["output"] == output) & (table["index"] == "ST")]
    if rows.empty or rows["value"].isna().all():
        return None
    status = output_status(table[table["output"] == output].dropna(subset=["value"]),
                           output, "ranked", width)  # fmt: skip
    n = int(rows["n"].max())
    q2 = float(rows["q2"].iloc[0]) if "q2" in rows else None
    return Judged(estimator, n * runs_per_sample, n, status,
                  ranking_groups(table, output, status), q2)  # fmt: skip


def verdicts(
    outputs: list[str],
    sobol: pd.DataFrame | None,
    surrogate: pd.DataFrame | None,
    *,
    num_vars: int,
    second_order: bool = False,
    width: float = UNTIL_DEFAULTS["width"],
) -> list[Verdict]:
    """The verdict of every output (module docstring) from the study's Sobol' table
    (one design's rows: `num_vars` inputs, `second_order` as sampled) and its surrogate
    table, either of them None when the study has no such design."""
    out = []
    for output in outputs:
        judged = []
        if sobol is not None and not sobol.empty:
            block = sobol_block_size(num_vars, second_order)
            judged.append(judge(sobol, output, "sobol", block, width))
        if surrogate is not None and not surrogate.empty:
            judged.append(judge(surrogate, output, "surrogate", 1, width))
        judged = tuple(j for j in judged if j is not None)
        chosen = next((j for j in judged if j.ranks), None)
        out.append(Verdict(output, chosen, judged))
    return out
