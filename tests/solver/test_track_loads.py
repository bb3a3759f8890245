"""The track's loads against closed forms (solver/loads.py): the rail-seat loads carry
the wheel loads, and the bending moment under a wheel is the Winkler beam's
`M = P/(4β)`, `β = (k/(4EI))^{1/4}` with `k = k_s/a` the continuous-support equivalent
(Hetényi 1946), and under four wheels the superposition
`M(x) = P/(4β) e^{-β|x|}(cos β|x| - sin β|x|)`."""

import math

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from corrugation import ModelParameters, Scenario, simulate
from corrugation.model.rail import RAIL_DOF_PER_NODE, bending_moment_at, element_matrices
from corrugation.model.system import build_system
from corrugation.solver.loads import support_forces
from corrugation.solver.static import static_equilibrium

P = 72_960.0  # N, the nominal static wheel load


def _system(params=None, per_bay=2):
    params = ModelParameters.from_dict(params)
    return build_system(params, Scenario(depth_mm=0.0), per_bay, "linear")


def _static_moments(system, x_loads, x_at):
    """Rail deflection under point loads `P` at `x_loads` (static, the track alone) and
    the bending moment at each of `x_at` (loaded there if in `x_loads`)."""
    n_t, n_r = system.n_track_dof, system.n_rail_dof
    load = np.zeros(n_t)
    first, shapes = system.wheel_interpolation(np.asarray(x_loads))
    for i in range(len(x_loads)):
        load[first[i] : first[i] + 4] += shapes[i] * P
    q = spla.spsolve(system.track_stiffness.tocsc(), load)
    ke = np.ascontiguousarray(element_matrices(system.mesh)[1])
    out = []
    for x in x_at:
        element, local = system.mesh.locate(float(x))
        f = RAIL_DOF_PER_NODE * element
        force = P if any(abs(x - xl) < 1e-12 for xl in x_loads) else 0.0
        _, shape = system.wheel_interpolation(np.array([x]))
        out.append(bending_moment_at(q[:n_r], f, local, ke, shape[0], force))
    return np.array(out)


def _beta(params=None) -> float:
    params = ModelParameters.from_dict(params)
    k = params.supports.series_stiffness_n_per_m / params.rail.sleeper_spacing_m
    return (k / (4.0 * params.rail.bending_stiffness_n_m2)) ** 0.25


@pytest.mark.parametrize("model", ["single", "two_layer"])
def test_rail_seat_loads_sum_to_the_wheel_loads(model):
    system = _system({"supports": {"model": model}})
    y, force = static_equilibrium(system)
    seat, ballast = support_forces(system, y[: system.n_track_dof])
    assert seat.sum() == pytest.approx(force.sum(), rel=1e-6)
    assert ballast.sum() == pytest.approx(force.sum(), rel=1e-6)
    weight = system.vehicle_gravity_n.sum()
    assert force.sum() == pytest.approx(weight, rel=1e-6)


def _discrete_beam_moment(x_load: float, params=None, half_span_m: float = 12.0) -> float:
    """The bending moment under a load `P` at `x_load` on an Euler-Bernoulli beam on
    discrete springs `k_s` at the sleepers, by the force method and nothing of the
    package's finite elements: a beam pinned `half_span_m` either side of the load
    (`e^{-β 12 m} ~ 1e-5`: the ends do not matter), its influence functions in closed
    form (Timoshenko & Young, simply supported beam), the sleeper reactions `R` from
    `R_k / k_s + Σ_j g(x_k, x_j) R_j = P g(x_k, x_0)`, the moment by statics."""
    params = ModelParameters.from_dict(params)
    ei, a = params.rail.bending_stiffness_n_m2, params.rail.sleeper_spacing_m
    left, span = x_load - half_span_m, 2.0 * half_span_m
    sleepers = np.arange(math.ceil(left / a), math.floor((left + span) / a) + 1) * a - left
    sleepers = sleepers[(sleepers > 1e-9) & (sleepers < span - 1e-9)]
    x0 = half_span_m

    def deflection(x, xi):  # of a unit load at xi
        x, xi = np.broadcast_arrays(np.asarray(x, float), np.asarray(xi, float))
        near, far = np.minimum(x, xi), span - np.maximum(x, xi)
        return far * near * (span**2 - far**2 - near**2) / (6.0 * ei * span)

    def moment(x, xi):
        return np.where(x <= xi, (span - xi) * x / span, xi * (span - x) / span)

    flexibility = np.eye(sleepers.size) / params.supports.series_stiffness_n_per_m
    flexibility += deflection(sleepers[:, None], sleepers[None, :])
    reactions = np.linalg.solve(flexibility, P * deflection(sleepers, x0))
    return float(P * moment(x0, x0) - (reactions * moment(x0, sleepers)).sum())


@pytest.mark.parametrize("x", [24.0, 24.1, 24.3], ids=["sleeper", "quarter", "midspan"])
def test_moment_under_an_isolated_wheel_is_the_discretely_supported_beams(x):
    """The mesh's moment is the discrete-support beam's, to 1e-6: above a sleeper it is
    0.94 of Winkler's `P/(4β)` (the sleeper's reaction sits under the load), at midspan
    1.03, at βa = 0.60 (k_s 1.1e7 N/m, a = 0.6 m). That is the support, not the mesh
    (test_moment_is_the_same_on_a_finer_mesh); Winkler's continuous beam is the mean."""
    moment = _static_moments(_system(), [x], [x])[0]
    assert moment == pytest.approx(_discrete_beam_moment(x), rel=1e-6)


def test_moment_at_midspan_is_winklers():
    moment = _static_moments(_system(), [24.3], [24.3])[0]
    assert moment == pytest.approx(P / (4.0 * _beta()), rel=0.05)


def test_moment_averaged_over_a_bay_and_on_close_sleepers_is_winklers():
    """Within 5 % over sleeper and midspan together; within 1 % each where the
    sleepers are a quarter as far apart at the same track modulus (βa = 0.15)."""
    winkler = P / (4.0 * _beta())
    both = (
        _static_moments(_system(), [24.0], [24.0])[0]
        + _static_moments(_system(), [24.3], [24.3])[0]
    )
    assert 0.5 * both == pytest.approx(winkler, rel=0.05)
    close = {"rail": {"sleeper_spacing_m": 0.15}, "supports": {"stiffness_n_per_m": 2.75e6}}
    for x in (24.0, 24.075):
        moment = _static_moments(_system(close), [x], [x])[0]
        assert moment == pytest.approx(P / (4.0 * _beta(close)), rel=0.01)


def test_moment_is_the_same_on_a_finer_mesh():
    """The end-force recovery is exact in statics: the mesh does not change it."""
    coarse = _static_moments(_system(per_bay=2), [24.1], [24.1])[0]
    fine = _static_moments(_system(per_bay=6), [24.1], [24.1])[0]
    assert fine == pytest.approx(coarse, rel=1e-9)


def test_moment_under_four_wheels_is_the_superposition():
    system = _system()
    x = 24.0 + system.wheel_offsets_m
    moments = _static_moments(system, list(x), list(x))
    beta = _beta()

    def winkler(distance):
        b = beta * abs(distance)
        return P / (4.0 * beta) * math.exp(-b) * (math.cos(b) - math.sin(b))

    expected = [sum(winkler(xi - xj) for xj in x) for xi in x]
    assert moments == pytest.approx(expected, rel=0.05)
    singles = [_static_moments(system, [xj], [xi])[0] for xi in x for xj in x]
    assert moments == pytest.approx(np.reshape(singles, (4, 4)).sum(axis=1), rel=1e-9)


def test_a_run_reports_the_track_loads_and_both_solvers_agree():
    scenario = Scenario(depth_mm=0.3, wavelength_m=0.5, speed_kmh=80.0)
    params = {"rail": {"length_m": 30.0}, "supports": {"model": "two_layer"}}
    fast = simulate(scenario, params=params).metrics
    reference = simulate(scenario, params=params, solver="reference").metrics
    for name in (
        "rail_seat_load_max_kN",
        "ballast_load_max_kN",
        "rail_bending_moment_max_kNm",
        "rail_bending_stress_max_MPa",
    ):
        assert fast[name] == pytest.approx(reference[name], rel=1e-8), name
    assert fast["rail_bending_stress_max_MPa"] == pytest.approx(
        fast["rail_bending_moment_max_kNm"] / 2.79e-4 * 1e-3, rel=1e-12
    )
    # a wheel's load spreads over about three sleepers: the seat carries a share of it
    assert 0.2 < fast["rail_seat_load_max_kN"] / fast["contact_force_max_kN"] < 0.6
