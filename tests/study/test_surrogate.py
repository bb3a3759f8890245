"""Surrogate (PCE) indices against the Ishigami function's closed form, and the checks
of `designs.surrogate`."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from spec_helpers import as_spec

from corrugation.study import models
from corrugation.study.errors import ConfigError
from corrugation.study.models import ishigami
from corrugation.study.surrogate import (
    check_surrogate,
    pce_term_count,
    surrogate_design,
    surrogate_table,
)


def _minimal():
    return {"study": "t", "model": "ishigami", "parameters": {"x1": {"min": 0.0, "max": 1.0}},
            "base": {"x1": 0.5, "x2": 0.0, "x3": 0.0}, "outputs": ["y"],
            "designs": {"oat": {"levels": {"x1": [0.0, 1.0]}}}}  # fmt: skip


PI = math.pi
PARAMETERS = {name: {"min": -PI, "max": PI} for name in ("x1", "x2", "x3")}


def ishigami_indices():
    """Closed form as arrays over x1, x2, x3 (`study.models.ishigami_indices`)."""
    closed = models.ishigami_indices()
    return (np.array(list(closed["S1"].values())), np.array(list(closed["ST"].values())))


def ishigami_results(n: int, seed: int) -> pd.DataFrame:
    def frame(rows, base, names):
        return rows

    rows = surrogate_design(PARAMETERS, {}, (), n, seed, frame)
    rows["y"] = [ishigami(*xs) for xs in rows[["x1", "x2", "x3"]].to_numpy()]
    return rows.assign(design="surrogate", design_index=np.arange(n), status="ok")


@pytest.fixture(scope="module")
def ishigami_pce():
    return surrogate_table(ishigami_results(256, 5), PARAMETERS, ["y"], degree=8, seed=5)


def test_pce_at_256_runs_within_002_of_the_closed_form(ishigami_pce):
    first, total = ishigami_indices()
    for index, exact in (("S1", first), ("ST", total)):
        rows = ishigami_pce[ishigami_pce["index"] == index]
        np.testing.assert_allclose(rows["value"], exact, atol=0.02)
        assert (rows["conf_95"] < 0.05).all()
    assert (ishigami_pce["q2"] > 0.99).all()
    assert (ishigami_pce["n"] == 256).all() and (ishigami_pce["method"] == "pce").all()


def test_table_has_sobol_columns_then_q2_and_method(ishigami_pce):
    from corrugation.study.sensitivity import SOBOL_COLUMNS

    assert list(ishigami_pce.columns) == [*SOBOL_COLUMNS, "q2", "method"]


@pytest.mark.parametrize(
    ("section", "message"),
    [
        ({"method": "kriging", "n": 256, "degree": 4}, "method = 'kriging'; allowed: pce"),
        ({"method": "pce", "n": 256, "degree": 0}, "degree = 0 must be in [1, 20]"),
        ({"method": "pce", "n": 256, "degree": 21}, "degree = 21 must be in [1, 20]"),
        ({"method": "pce", "n": 100, "degree": 8}, "n = 100 is below the 165 terms"),
    ],
)
def test_bad_section_refused_in_one_line(section, message):
    with pytest.raises(ConfigError, match="designs.surrogate") as error:
        check_surrogate(section, PARAMETERS)
    assert message in str(error.value) and "\n" not in str(error.value)


def test_term_count_is_the_total_degree_basis():
    assert pce_term_count(3, 8) == 165 and pce_term_count(4, 6) == 210
    check_surrogate({"method": "pce", "n": 165, "degree": 8}, PARAMETERS)


def test_the_readme_study_example_has_its_surrogate_rows():
    from test_calibration import _readme_yaml
    from test_config import validated

    from corrugation.study.design import build_design

    (example,) = _readme_yaml("Writing a study")
    config = validated(example)
    design = build_design(as_spec(config))
    assert (design["design"] == "surrogate").sum() == config["designs"]["surrogate"]["n"]
    assert config["robust_indices"] is True
