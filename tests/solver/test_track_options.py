"""Full runs with the track options: the fast solver against the reference with each
option, and the limits in which each option is the default model."""

from dataclasses import replace

import numpy as np
import pytest

from corrugation import ModelParameters, Scenario, simulate
from corrugation.model.system import build_system
from corrugation.solver.discretisation import choose_discretisation
from corrugation.solver.metrics import metrics_from_history
from corrugation.solver.newmark import solve_fast
from corrugation.solver.reference import solve_reference

CHANNELS = (
    "rail_mid_m",
    "rail_under_wheel_m",
    "contact_force_n",
    "wheel_disp_m",
    "carbody_acc_m_per_s2",
)
OPTIONS = {
    "timoshenko": {"rail": {"theory": "timoshenko"}},
    "two_layer": {"supports": {"model": "two_layer"}},
    "both": {"rail": {"theory": "timoshenko"}, "supports": {"model": "two_layer"}},
}
COMPARED = (
    "rail_disp_max_mm",
    "rail_disp_mid_max_mm",
    "static_rail_disp_mm",
    "contact_force_max_kN",
    "contact_force_min_kN",
    "wheel_disp_max_mm",
    "carbody_acc_max_ms2",
)


def system_for(params, scenario, law, discretisation_params=None):
    chooser = discretisation_params or params
    choice = choose_discretisation(
        "converged",
        scenario.depth_m,
        scenario.wavelength_m,
        scenario.speed_m_per_s,
        chooser.rail,
        chooser.supports,
    )
    system = build_system(params, scenario, choice.elements_per_bay, law)
    dt, n_steps = choice.steps(system.duration_s)
    return system, dt, n_steps, choice


@pytest.mark.parametrize(
    ("option", "scenario", "law", "n_steps"),
    [
        ("timoshenko", Scenario(0.5, 0.2, 14.0, 100.0), "linear", 400),
        ("two_layer", Scenario(0.5, 0.2, 14.0, 100.0), "linear", 400),
        ("both", Scenario(0.5, 0.2, 14.0, 100.0), "hertz", 400),
        ("both", Scenario(1.0, 0.05, 22.0, 200.0), "hertz", 700),  # contact loss
    ],
)
def test_fast_solver_agrees_with_reference_with_each_option(option, scenario, law, n_steps):
    params = ModelParameters.from_dict(OPTIONS[option])
    system, dt, _, _ = system_for(params, scenario, law)
    fast = solve_fast(system, dt, n_steps)
    reference = solve_reference(system, dt, n_steps)
    for channel in CHANNELS:
        a, b = getattr(fast, channel), getattr(reference, channel)
        assert np.abs(a - b).max() <= 1e-8 * np.abs(b).max(), channel
    if scenario.depth_mm == 1.0:
        assert (reference.contact_force_n == 0).any()  # the case exercises contact loss


def relative_differences(a: dict, b: dict) -> dict:
    return {k: abs(a[k] - b[k]) / abs(b[k]) for k in COMPARED}


def metrics_on_default_mesh(params, scenario, law):
    """A full run's metrics on the default model's mesh and step."""
    from corrugation.simulation import static_rail_deflection_m

    system, dt, n_steps, choice = system_for(params, scenario, law, ModelParameters())
    history = solve_fast(system, dt, n_steps)
    static = static_rail_deflection_m(replace(system, depth_m=0.0))
    return metrics_from_history(history, system, static, choice.elements_per_bay, 0.0)


@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_stiff_timoshenko_rail_runs_like_euler_bernoulli(law):
    """κGA → ∞, ρI → 0 (a huge area): every metric within 0.1 % of the default model's,
    on the default model's mesh and step (the converged rule gives Timoshenko more)."""
    scenario = Scenario(0.5, 0.2, 14.0, 100.0)
    stiff = ModelParameters.from_dict({"rail": {"theory": "timoshenko", "area_m2": 1e3}})
    timo = metrics_on_default_mesh(stiff, scenario, law)
    eb = simulate(scenario, contact=law).metrics
    assert max(relative_differences(timo, eb).values()) <= 1e-3


@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_stiff_pad_and_light_sleeper_run_like_the_single_layer_support(law):
    """Pad 100x the ballast, both with the single support's c/k (so in series they are
    that support exactly), a 1 g sleeper: every metric within 0.1 % of the default's, on
    the default model's mesh and step (a 1 g sleeper's own frequency needs no resolving:
    it follows the rail quasi-statically)."""
    ratio, k_s, c_s = 100.0, 1.1e7, 2.0e4
    ballast = k_s * (1.0 + 1.0 / ratio)
    params = ModelParameters.from_dict(
        {"supports": {
            "model": "two_layer", "pad_stiffness_n_per_m": ratio * ballast,
            "pad_damping_n_s_per_m": c_s / k_s * ratio * ballast, "sleeper_mass_kg": 1e-3,
            "ballast_stiffness_n_per_m": ballast, "ballast_damping_n_s_per_m": c_s / k_s * ballast,
        }}
    )  # fmt: skip
    scenario = Scenario(0.5, 0.2, 14.0, 100.0)
    two = metrics_on_default_mesh(params, scenario, law)
    one = simulate(scenario, contact=law).metrics
    assert max(relative_differences(two, one).values()) <= 1e-3


def test_options_reach_simulate_and_change_the_results():
    scenario = Scenario(0.5, 0.05, 14.0, 150.0)  # v/λ = 833 Hz, near the Timoshenko pin-pin
    default = simulate(scenario).metrics
    both = simulate(scenario, params=ModelParameters.from_dict(OPTIONS["both"])).metrics
    assert both["elements_per_bay"] >= default["elements_per_bay"]
    assert abs(both["contact_force_max_kN"] / default["contact_force_max_kN"] - 1) > 0.01
    # Same static support stiffness; the Timoshenko rail adds its shear deflection (~3 %).
    assert both["static_rail_disp_mm"] == pytest.approx(default["static_rail_disp_mm"], rel=0.05)
