"""Static equilibrium at the start: forces balance and the two laws agree on the rail."""

import numpy as np
import pytest

from corrugation import ModelParameters, Scenario
from corrugation.model.system import build_system
from corrugation.solver.static import full_matrices, static_equilibrium


@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_contact_forces_carry_the_half_car_and_the_rail_carries_them(law):
    scenario = Scenario(depth_mm=0.5, wavelength_m=0.2, axle_load_t=18.0, speed_kmh=100.0)
    system = build_system(ModelParameters(), scenario, 2, law)
    y, force = static_equilibrium(system)
    half_car_weight = 2 * 18_000 * 9.81  # four wheels, each carrying half an axle load
    assert force.sum() == pytest.approx(half_car_weight, rel=1e-10)
    _, _, k = full_matrices(system)
    n_r = system.n_rail_dof
    support_reaction = (k @ y)[:n_r][0::2].sum()  # bending is self-equilibrated
    assert support_reaction == pytest.approx(half_car_weight, rel=1e-9)
    # Symmetric bogies over a corrugated rail still share the load almost equally.
    assert np.ptp(force) < 0.05 * force.mean()


def test_linear_and_hertz_give_the_same_static_rail_on_a_smooth_rail():
    scenario = Scenario(depth_mm=0.0, wavelength_m=0.2, axle_load_t=14.875, speed_kmh=100.0)
    params = ModelParameters()
    y_lin, f_lin = static_equilibrium(build_system(params, scenario, 2, "linear"))
    y_hz, f_hz = static_equilibrium(build_system(params, scenario, 2, "hertz"))
    n_r = 2 * (80 * 2 + 1)
    # The force on the rail is the vehicle's weight either way; only the contact's own
    # compression differs (Hertz: G P^(2/3); linearised: P/K_H = 2/3 of it).
    np.testing.assert_allclose(f_hz, f_lin, rtol=1e-6)
    np.testing.assert_allclose(y_hz[:n_r], y_lin[:n_r], rtol=1e-6, atol=1e-12)


def test_a_runs_two_static_solves_share_one_assembled_stiffness():
    """The smooth system of a run (its static deflection) reuses the run's `K`; a system
    of another mesh gets its own, equal to a fresh assembly."""
    from corrugation.solver.static import _block, full_stiffness

    scenario = Scenario(depth_mm=0.5, wavelength_m=0.2, axle_load_t=14.0, speed_kmh=100.0)
    system = build_system(ModelParameters(), scenario, 1, "linear")
    k = full_stiffness(system)
    assert full_stiffness(system.smooth()) is k
    finer = build_system(ModelParameters(), scenario, 2, "linear")
    other = full_stiffness(finer)
    assert other is not k and other.shape != k.shape
    fresh = _block(finer.track_stiffness, finer.vehicle_stiffness)
    assert (other != fresh).nnz == 0
    assert full_stiffness(system) is not k  # only the last one is kept
