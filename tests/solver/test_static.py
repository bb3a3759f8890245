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


def test_runs_on_one_mesh_share_one_assembled_stiffness():
    """The smooth system of a run (its static deflection) and another run on the same
    mesh (another speed and axle load) reuse the run's `K`; a system of another mesh gets
    its own, equal to a fresh assembly; only the last KEPT_STIFFNESS are kept."""
    from corrugation.solver.static import _STIFFNESS, KEPT_STIFFNESS, _block, full_stiffness

    _STIFFNESS.clear()  # what earlier tests of this process assembled would be hits below
    scenario = Scenario(depth_mm=0.5, wavelength_m=0.2, axle_load_t=14.0, speed_kmh=100.0)
    system = build_system(ModelParameters(), scenario, 1, "linear")
    k = full_stiffness(system)
    assert full_stiffness(system.smooth()) is k
    other_run = Scenario(depth_mm=1.0, wavelength_m=0.1, axle_load_t=20.0, speed_kmh=150.0)
    assert full_stiffness(build_system(ModelParameters(), other_run, 1, "hertz")) is k
    finer = build_system(ModelParameters(), scenario, 2, "linear")
    other = full_stiffness(finer)
    assert other is not k and other.shape != k.shape
    fresh = _block(finer.track_stiffness, finer.vehicle_stiffness)
    assert (other != fresh).nnz == 0
    assert full_stiffness(system) is k  # a shard's runs take turns between meshes
    for per_bay in range(3, 3 + KEPT_STIFFNESS):
        full_stiffness(build_system(ModelParameters(), scenario, per_bay, "linear"))
    again = full_stiffness(system)
    assert again is not k and (again != k).nnz == 0


TRACK_OPTIONS = {"rail": {"theory": "timoshenko"}, "supports": {"model": "two_layer"}}


@pytest.mark.parametrize("options", [{}, TRACK_OPTIONS], ids=["default", "track_options"])
@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_statics_on_four_unknowns_solve_the_whole_system(law, options):
    """The contact's four approaches solved through one factorisation (docs/model.md,
    "Loads, start and end of a run") satisfy `K y + B P(Bᵀy - r) = f` on every DOF, and
    equal Newton's method on the whole system (the reference solver's) to 1e-12; the
    Timoshenko rail's shear kink in series with each contact included."""
    from corrugation.model.contact import contact_force_in_series
    from corrugation.solver.static import external_load, full_stiffness, solve_contact_newton

    scenario = Scenario(depth_mm=1.0, wavelength_m=0.05, axle_load_t=22.0, speed_kmh=200.0)
    system = build_system(ModelParameters.from_dict(options), scenario, 3, law)
    y, force = static_equilibrium(system)
    k, f = full_stiffness(system), external_load(system)
    x = system.wheel_positions(0.0)
    b, r, kink = system.contact_matrix(x), system.roughness(x), system.kink_flexibility(x)
    assert kink.any() == bool(options)
    p, _ = contact_force_in_series(
        b.T @ y - r, law, system.contact_stiffness_n_per_m, system.hertz_coefficient, kink
    )
    np.testing.assert_allclose(p, force, rtol=1e-13)
    residual = k @ y + b @ p - f
    assert np.abs(residual).max() < 1e-9 * force.max()
    whole = solve_contact_newton(k, f, b, r, system, y * (1 + 1e-6), 1e-15, 0.0)
    np.testing.assert_allclose(y, whole, rtol=1e-12, atol=1e-12 * np.abs(whole).max())


def test_a_runs_two_static_solves_share_one_factorisation():
    """The run's system and its smooth twin put the wheels on the same track at the same
    places: one factorisation; another contact stiffness gets its own."""
    from corrugation.solver import static

    scenario = Scenario(depth_mm=0.5, wavelength_m=0.2, axle_load_t=14.0, speed_kmh=100.0)
    system = build_system(ModelParameters(), scenario, 2, "hertz")
    static_equilibrium(system)
    factor = static._LAST_FACTOR[2]
    static_equilibrium(system.smooth())
    assert static._LAST_FACTOR[2] is factor
    heavier = build_system(ModelParameters(), Scenario(0.5, 0.2, 20.0, 100.0), 2, "hertz")
    static_equilibrium(heavier)  # K_H follows the static wheel load
    assert static._LAST_FACTOR[2] is not factor
