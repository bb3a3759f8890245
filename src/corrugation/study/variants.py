"""Variants: several settings of the model inside one study.

A study's config may hold `variants: {name: {fixed: ..., base: ..., designs: ...}}`.
Each variant is the study's config with those keys overridden: `fixed` key by key
(`params` merged group by group, field by field), `base` merged, and `designs` replaced
when given (else the study's designs). The design table holds every variant's rows, in
the order the config names them, with a `variant` column; each run's `run_id` hashes its
variant's settings, so two variants share a run exactly when their settings agree.

`fixed.discretisation` may be `paper`, `converged` or an explicit step and mesh,
`{dt_s: 0.001, elements_per_bay: 1}` (`as_discretisation`), e.g. for a Δt sweep.
"""

from __future__ import annotations

import pandas as pd

from corrugation.solver.discretisation import Discretisation
from corrugation.study.factors import merged_overrides

__all__ = [
    "VARIANT",
    "as_discretisation",
    "primary_variant",
    "study_designs",
    "study_grid_factors",
    "variant_config",
    "variant_configs",
    "variant_fixed",
]

VARIANT = "variant"
# Designs whose analysis assumes one setting: not offered inside a study with variants.
SINGLE_SETTING_DESIGNS = ("sobol", "morris", "surrogate")


def as_discretisation(value) -> str | Discretisation:
    """`fixed.discretisation` as `simulate` takes it: a name, or a `Discretisation`."""
    if isinstance(value, dict):
        return Discretisation(float(value["dt_s"]), int(value["elements_per_bay"]))
    return value


def variant_config(config: dict, spec: dict) -> dict:
    """The study's config as one variant sees it (without `variants`)."""
    override = dict(spec.get("fixed") or {})
    params = merged_overrides(config["fixed"].get("params"), override.pop("params", {}) or {})
    out = {key: value for key, value in config.items() if key != "variants"}
    out["fixed"] = {**config["fixed"], **override, "params": params}
    out["base"] = {**config["base"], **(spec.get("base") or {})}
    if "designs" in spec:
        out["designs"] = spec["designs"]
    return out


def variant_configs(config: dict) -> dict[str, dict]:
    """{variant name: its config}; empty for a study without variants."""
    variants = config.get("variants") or {}
    return {name: variant_config(config, spec or {}) for name, spec in variants.items()}


def variant_fixed(config: dict) -> dict[str, dict]:
    """{variant name: its `fixed` settings}, what a simulate job needs per row."""
    return {name: vc["fixed"] for name, vc in variant_configs(config).items()}


def study_designs(config: dict) -> dict[str, dict]:
    """Every design the study runs, by name (a variant's design if the study's lacks it)."""
    configs = list(variant_configs(config).values()) or [config]
    designs: dict[str, dict] = {}
    for one in configs:
        for name, spec in one["designs"].items():
            designs.setdefault(name, spec)
    return designs


def study_grid_factors(config: dict) -> list[str]:
    """The grid factors of every variant (in config order), then `variant` if any."""
    configs = variant_configs(config)
    grids = [vc["designs"].get("grid", {}).get("factors", {}) for vc in configs.values()]
    if not configs:
        grids = [config["designs"].get("grid", {}).get("factors", {})]
    names = list(dict.fromkeys(name for grid in grids for name in grid))
    return [*names, VARIANT] if configs else names


def primary_variant(
    config: dict, results: pd.DataFrame, tables: dict[str, pd.DataFrame]
) -> tuple[pd.DataFrame, dict[str, pd.DataFrame]]:
    """The rows and tables of the study's first variant (all of them without variants):
    what the generic figures draw, since they show one setting at a time."""
    if not config.get("variants") or VARIANT not in results:
        return results, tables
    first = next(iter(config["variants"]))

    def pick(frame: pd.DataFrame) -> pd.DataFrame:
        if VARIANT not in frame:
            return frame
        keep = frame[frame[VARIANT] == first].drop(columns=VARIANT)
        return keep.reset_index(drop=True)

    return pick(results), {kind: pick(frame) for kind, frame in tables.items()}
