"""The `converged` discretisation and the order of the time integration.

Halving Δt and the element length changes every reported extreme by less than its
tolerance (docs/model.md, "Time integration") at the 16 corners of the default design
space (depth 0.05-1 mm, λ 0.05-1 m, 10-22 t, 50-200 km/h).

With Hertz contact, a wheel that leaves the rail and lands again repeatedly
(1 mm at λ = 0.05 m and 200 km/h) is a vibro-impact motion: its extremes depend on the
exact impact sequence and do not settle with refinement (docs/model.md, "Hertz
vibro-impact", quotes the measured changes). There the bound is IMPACT_TOLERANCE times
the tolerance; everywhere the wheel stays on the rail, and for every linear run, it is
the tolerance itself.

Newmark's average acceleration is second order: halving Δt divides the error by 4.
"""

import itertools

import numpy as np
import pytest

from corrugation import ModelParameters, Scenario
from corrugation.model.system import build_system
from corrugation.simulation import static_rail_deflection_m
from corrugation.solver.discretisation import choose_discretisation
from corrugation.solver.metrics import metrics_from_history
from corrugation.solver.newmark import solve_fast

EXTREMES = (
    "rail_disp_max_mm",
    "rail_disp_mid_max_mm",
    "contact_force_max_kN",
    "contact_force_min_kN",
    "wheel_disp_max_mm",
    "carbody_acc_max_ms2",
)
IMPACT_TOLERANCE = 10.0
CORNERS = list(itertools.product([0.05, 1.0], [0.05, 1.0], [10.0, 22.0], [50.0, 200.0]))


def run(scenario, law, refine):
    params = ModelParameters()
    choice = choose_discretisation(
        "converged", scenario.depth_m, scenario.wavelength_m, scenario.speed_m_per_s, params.rail
    )
    per_bay = choice.elements_per_bay * refine
    system = build_system(params, scenario, per_bay, law)
    dt, n_steps = choice.steps(system.duration_s)
    history = solve_fast(system, dt / refine, n_steps * refine)
    static = static_rail_deflection_m(system)
    return metrics_from_history(history, system, static, per_bay, 0.0)


def change_in_tolerances(coarse, fine, static_load_kn):
    """Each extreme's change as a fraction of its tolerance (< 1 passes; docs/model.md)."""
    out = {}
    for name in EXTREMES:
        diff = abs(coarse[name] - fine[name])
        if name == "contact_force_min_kN":
            out[name] = diff / (0.01 * max(abs(fine[name]), static_load_kn))
        elif name == "carbody_acc_max_ms2":
            out[name] = diff / max(0.05 * abs(fine[name]), 1e-3)
        else:
            out[name] = diff / (0.01 * abs(fine[name]))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("law", ["linear", "hertz"])
@pytest.mark.parametrize(("depth", "wavelength", "axle", "speed"), CORNERS)
def test_halving_step_and_element_changes_extremes_within_tolerance(
    depth, wavelength, axle, speed, law
):
    scenario = Scenario(depth, wavelength, axle, speed)
    coarse, fine = run(scenario, law, 1), run(scenario, law, 2)
    changes = change_in_tolerances(coarse, fine, axle * 9.81 / 2)
    worst = max(changes, key=changes.get)
    bound = IMPACT_TOLERANCE if law == "hertz" and fine["contact_loss"] else 1.0
    assert changes[worst] < bound, f"{worst}: {changes[worst]:.2f} of its tolerance"
    assert np.isfinite(list(coarse.values())).all()


ORDER_CHANNELS = ("contact_force_n", "rail_under_wheel_m", "wheel_disp_m", "rail_mid_m")


def history_error(history, reference, stride, ref_stride, name):
    """Largest deviation of channel `name` from the reference at the common sample times,
    relative to the reference's largest value."""
    coarse = getattr(history, name)[::stride]
    fine = getattr(reference, name)[::ref_stride]
    return np.max(np.abs(coarse - fine)) / np.max(np.abs(fine))


@pytest.mark.slow
def test_time_integration_is_second_order():
    """Halving Δt three times on one mesh divides each history's error by 4 (Newmark's
    average acceleration: error O(Δt²)), against a reference 64 times finer than the
    coarsest step (its own error, 1/64² of the coarsest one, biases a ratio by < 2 %).

    The hardest default corner, linear contact, starting from 10 steps per excitation
    period (4 x the converged step) so every error stays far above rounding; the
    measured ratios lie between 3.7 and 4.3. A first-order scheme would give 2.
    """
    scenario = Scenario(1.0, 0.05, 22.0, 200.0)
    params = ModelParameters()
    choice = choose_discretisation(
        "converged", scenario.depth_m, scenario.wavelength_m, scenario.speed_m_per_s, params.rail
    )
    system = build_system(params, scenario, choice.elements_per_bay, "linear")
    _, n_converged = choice.steps(system.duration_s)
    n_coarse = n_converged // 4
    assert n_coarse * 4 == n_converged
    dt_coarse = system.duration_s / n_coarse
    reference = solve_fast(system, dt_coarse / 64, n_coarse * 64)
    errors = np.array(
        [
            [
                history_error(
                    solve_fast(system, dt_coarse / 2**k, n_coarse * 2**k),
                    reference,
                    2**k,
                    64,
                    name,
                )
                for name in ORDER_CHANNELS
            ]
            for k in range(4)
        ]
    )
    ratios = errors[:-1] / errors[1:]
    by_channel = dict(zip(ORDER_CHANNELS, ratios.T, strict=True))
    assert np.all((ratios > 3.5) & (ratios < 4.5)), by_channel
