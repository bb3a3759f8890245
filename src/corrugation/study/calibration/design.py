"""The calibration's design rows: every target scenario at every sample of the box."""

from __future__ import annotations

import pandas as pd

from corrugation.names import MODEL_INPUTS
from corrugation.study.space import from_unit

__all__ = ["DESIGN", "calibration_rows", "design_part", "sample_box", "target_inputs"]

DESIGN = "calibration"


_DESIGN_KEYS = ("parameters", "targets", "samples", "seed")


def design_part(section: dict) -> dict:
    """The part of `calibration:` that decides the design's rows."""
    return {key: section[key] for key in _DESIGN_KEYS}


def target_inputs(target: dict) -> dict:
    return {name: float(target[name]) for name in MODEL_INPUTS["vehicle_track"]}


def sample_box(section: dict) -> pd.DataFrame:
    """`samples` points of a scrambled Sobol' sequence (scipy), mapped onto the box."""
    from scipy.stats import qmc  # ~1 s of scipy.stats that parsing the workflow needs not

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
                {"design_index": index, "sweep": target["name"], **target_inputs(target), **point}
            )
    return pd.DataFrame(rows)
