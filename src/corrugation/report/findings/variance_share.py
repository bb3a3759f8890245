"""Findings on the variance share of the model-parameter factors (the track and the
vehicle) against the scenario inputs, from `variance_share` (rule `variance_share`,
`study.sensitivity.variance_share_table`)."""

from __future__ import annotations

import pandas as pd

from corrugation.report.findings.base import Finding
from corrugation.study.spec import StudySpec

__all__ = ["track_share_sentences", "variance_share_findings"]


def _pct(x: float) -> str:
    return f"{100 * min(max(x, 0.0), 1.0):.0f} %"


def _group_words(group: str) -> str:
    """What the factors of `group` ("a.b, c.d") are: the roughness's (all `profile.*`),
    or the track's and the vehicle's."""
    factors = [name.strip() for name in group.split(",")]
    if all(name.startswith("profile.") for name in factors):
        return "the roughness parameters"
    return "the track and vehicle parameters"


def track_share_sentences(shares: pd.DataFrame) -> list[str]:
    """One sentence per output: how much of its variance the model parameters varied
    as factors (the `group`) explain, against the scenario inputs."""
    return [
        f"Of the variance of {row.output}, {_group_words(row.group)} ({row.group}) "
        f"explain {_pct(row.group_s1)} on their own (ΣS1) and take part in at most "
        f"{_pct(row.group_st)} (ΣST); the scenario inputs {_pct(row.rest_s1)} and "
        f"{_pct(row.rest_st)}."
        for row in shares.itertuples()
    ]


def variance_share_findings(spec: StudySpec, results: pd.DataFrame, tables: dict) -> list[Finding]:
    """The share sentences under "variance share" (nothing without the table)."""
    shares = tables.get("variance_share")
    if shares is None or shares.empty:
        return []
    return [Finding("variance share", s) for s in track_share_sentences(shares)]
