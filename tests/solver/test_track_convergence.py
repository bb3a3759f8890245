"""The `converged` discretisation with the track options: halving Δt and the element
length changes every extreme by less than docs/model.md's tolerance at the 200 km/h corners
of the default design space (the highest excitation and sleeper-passing frequencies,
where the options matter most), linear contact. The measure is
tests/solver/test_convergence.py's."""

import itertools

import pytest
from test_convergence import change_in_tolerances

from corrugation import ModelParameters, Scenario
from corrugation.model.system import build_system
from corrugation.simulation import static_rail_deflection_m
from corrugation.solver.discretisation import choose_discretisation
from corrugation.solver.metrics import metrics_from_history
from corrugation.solver.newmark import solve_fast

OPTIONS = {
    "timoshenko": {"rail": {"theory": "timoshenko"}},
    "two_layer": {"supports": {"model": "two_layer"}},
}
CORNERS = list(itertools.product([0.05, 1.0], [0.05, 1.0], [10.0, 22.0], [200.0]))


def run(params, scenario, refine):
    choice = choose_discretisation(
        "converged",
        scenario.depth_m,
        scenario.wavelength_m,
        scenario.speed_m_per_s,
        params.rail,
        params.supports,
    )
    per_bay = choice.elements_per_bay * refine
    system = build_system(params, scenario, per_bay, "linear")
    dt, n_steps = choice.steps(system.duration_s)
    history = solve_fast(system, dt / refine, n_steps * refine)
    static = static_rail_deflection_m(system)
    return metrics_from_history(history, system, static, per_bay, 0.0)


@pytest.mark.slow
@pytest.mark.parametrize("option", list(OPTIONS))
@pytest.mark.parametrize(("depth", "wavelength", "axle", "speed"), CORNERS)
def test_halving_changes_extremes_within_tolerance_with_each_option(
    depth, wavelength, axle, speed, option
):
    params = ModelParameters.from_dict(OPTIONS[option])
    scenario = Scenario(depth, wavelength, axle, speed)
    coarse, fine = run(params, scenario, 1), run(params, scenario, 2)
    changes = change_in_tolerances(coarse, fine, axle * 9.81 / 2)
    worst = max(changes, key=changes.get)
    assert changes[worst] < 1.0, f"{worst}: {changes[worst]:.2f} of its tolerance"
