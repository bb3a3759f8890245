"""The robust_indices figure: drawn beside ST when a robust or surrogate table exists."""

from __future__ import annotations

import pandas as pd
from test_robust_findings import robust, sobol

from corrugation.report.figures.robust import robust_figures

CONFIG = {"outputs": ["y"]}


def test_drawn_with_every_estimator_and_the_q2_in_the_title():
    tables = {
        "sobol": sobol([0.6, 0.4, 0.2]),
        "surrogate": sobol([0.5, 0.4, 0.2]).assign(q2=0.97, method="pce"),
        "robust": robust([0.3, 0.2, 0.1], 0.0, float("nan")),
    }
    ((name, fig),) = robust_figures(CONFIG["outputs"], tables)
    ax = fig.axes[0]
    assert name == "robust_indices" and "Q² = 0.97" in ax.get_title()
    assert len(ax.patches) == 4 * 3  # Sobol' ST, PCE ST, δ, PAWN per parameter


def test_not_drawn_without_robust_or_surrogate_tables():
    assert robust_figures(CONFIG["outputs"], {"sobol": sobol([0.6, 0.4, 0.2])}) == []
    assert robust_figures(CONFIG["outputs"], {"robust": pd.DataFrame()}) == []


def test_a_constant_output_gets_a_panel_that_says_so(tmp_path):
    from corrugation.report.figures.style import write_figure

    nan = float("nan")
    tables = {
        "sobol": sobol([nan, nan, nan]).assign(conf_95=nan),
        "surrogate": sobol([nan, nan, nan]).assign(conf_95=nan, q2=nan, method="pce"),
    }
    ((_, fig),) = robust_figures(CONFIG["outputs"], tables)
    assert any("no indices" in t.get_text() for t in fig.axes[0].texts)
    assert not fig.axes[0].patches
    write_figure(fig, tmp_path, "robust_indices")
