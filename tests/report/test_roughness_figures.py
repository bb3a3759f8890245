"""The roughness and contact-force spectrum figures draw from history tables."""

from corrugation import Scenario, simulate
from corrugation.report.figures.roughness import (
    contact_force_spectrum_figure,
    roughness_spectrum_figure,
)
from corrugation.solver.discretisation import Discretisation


def test_spectrum_figures_draw_a_spectrum_run_against_the_limit():
    history = simulate(
        Scenario(depth_mm=0.1, wavelength_m=0.2),
        Discretisation(dt_target_s=1e-4, elements_per_bay=2),
        params={"rail": {"length_m": 30.0}, "profile": {"kind": "spectrum", "seed": 1}},
        history=True,
    ).history
    assert "roughness_wheel_1_mm" in history
    ((name, fig),) = roughness_spectrum_figure({"spectrum": history})
    assert name == "roughness_spectrum" and len(fig.axes[0].lines) == 2
    ((name, fig),) = contact_force_spectrum_figure({"spectrum": history})
    assert name == "contact_force_spectrum" and len(fig.axes[0].lines) == 1
    assert roughness_spectrum_figure({}) == [] == contact_force_spectrum_figure({})
