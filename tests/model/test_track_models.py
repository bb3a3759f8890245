"""The track options' building blocks: the Timoshenko (IIE) element, the two-layer
supports, and the string-valued model parameters with their run identity."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from corrugation import ModelParameters
from corrugation.model.rail import (
    RailMesh,
    RailParameters,
    element_mass,
    element_stiffness,
    rotation_shape_functions,
    shape_functions,
    timoshenko_element_matrices,
)
from corrugation.model.supports import SupportParameters, n_support_dof
from corrugation.model.system import track_matrices

TIMOSHENKO = RailParameters(theory="timoshenko")


@pytest.mark.parametrize("length", [0.6, 0.15, 0.05])
def test_iie_stiffness_is_friedman_kosmatka_closed_form(length):
    """K = EI/((1+Φ) l³) [[12, 6l, -12, 6l], [6l, (4+Φ)l², -6l, (2-Φ)l²], ...] (1993, eq. 20)."""
    _, k = timoshenko_element_matrices(TIMOSHENKO, length)
    phi = TIMOSHENKO.shear_parameter(length)
    el = length
    closed = (TIMOSHENKO.bending_stiffness_n_m2 / ((1 + phi) * el**3)) * np.array(
        [
            [12, 6 * el, -12, 6 * el],
            [6 * el, (4 + phi) * el**2, -6 * el, (2 - phi) * el**2],
            [-12, -6 * el, 12, -6 * el],
            [6 * el, (2 - phi) * el**2, -6 * el, (4 + phi) * el**2],
        ]
    )
    assert_allclose(k, closed, rtol=1e-12, atol=1e-12 * np.abs(closed).max())


def test_iie_mass_carries_the_beam_mass_and_rotary_inertia():
    length = 0.15
    m, _ = timoshenko_element_matrices(TIMOSHENKO, length)
    translation = np.array([1.0, 0.0, 1.0, 0.0])
    assert translation @ m @ translation == pytest.approx(55.0 * length, rel=1e-12)
    # A rigid rotation by 1 rad about the element's middle: ∫ρA x² + ρI over the length.
    rotation = np.array([-0.5 * length, 1.0, 0.5 * length, 1.0])
    expected = 55.0 * length**3 / 12 + TIMOSHENKO.rotary_inertia_kg_m * length
    assert rotation @ m @ rotation == pytest.approx(expected, rel=1e-12)


def test_iie_reduces_to_hermite_without_shear_flexibility_or_rotary_inertia():
    rigid = RailParameters(theory="timoshenko", area_m2=1e6)  # κGA huge, ρI = m̄I/A tiny
    m, k = timoshenko_element_matrices(rigid, 0.3)
    assert_allclose(k, element_stiffness(4.68e6, 0.3), rtol=1e-6, atol=1e-6 * k.max())
    assert_allclose(m, element_mass(55.0, 0.3), rtol=1e-6, atol=1e-6 * m.max())
    assert_allclose(shape_functions(0.1, 0.3, 0.0), shape_functions(0.1, 0.3, 1e-14), atol=1e-12)


def test_iie_shear_strain_is_constant_over_the_element():
    """What makes the element free of shear locking: γ = w' - ψ is constant."""
    length, phi = 0.2, 3.0
    e = np.linspace(0.0, length, 7)
    h = 1e-7
    dw = np.stack(
        [(shape_functions(x + h, length, phi) - shape_functions(x - h, length, phi)) / (2 * h)
         for x in e[1:-1]], axis=1
    )  # fmt: skip
    gamma = dw - rotation_shape_functions(e[1:-1], length, phi)
    assert_allclose(gamma, gamma[:, :1].repeat(gamma.shape[1], axis=1), atol=1e-6)


def test_two_layer_track_adds_one_sleeper_per_support_and_its_static_stiffness():
    supports = SupportParameters(model="two_layer")
    mesh = RailMesh(RailParameters(), 2)
    m, c, k = track_matrices(mesh, supports)
    n_s = n_support_dof(mesh, supports)
    assert n_s == 81 and m.shape == (mesh.n_dof + 81,) * 2
    assert m.diagonal()[mesh.n_dof :].sum() == pytest.approx(81 * supports.sleeper_mass_kg)
    # A rigid unit deflection of rail and sleepers loads only the ballast.
    y = np.zeros(m.shape[0])
    y[0 : mesh.n_dof : 2] = 1.0
    y[mesh.n_dof :] = 1.0
    assert (k @ y).sum() == pytest.approx(81 * supports.ballast_stiffness_n_per_m)
    assert (c @ y).sum() == pytest.approx(81 * supports.ballast_damping_n_s_per_m)
    assert supports.series_stiffness_n_per_m == pytest.approx(1.1e7, rel=2e-3)


def test_string_fields_reach_from_dict_and_bad_ones_name_the_allowed_values():
    params = ModelParameters.from_dict(
        {"rail": {"theory": "timoshenko"}, "supports": {"model": "two_layer"}}
    )
    assert params.rail.is_timoshenko and params.supports.is_two_layer
    with pytest.raises(ValueError, match=r"params.rail.theory = 'bernoulli' is unknown; allowed: "
                       r"euler_bernoulli, timoshenko"):  # fmt: skip
        ModelParameters.from_dict({"rail": {"theory": "bernoulli"}})
    with pytest.raises(
        ValueError, match="supports.model = 2 is unknown; allowed: single, two_layer"
    ):
        ModelParameters.from_dict({"supports": {"model": 2}})
    with pytest.raises(ValueError, match="rail.area_m2 = 'big' must be a number"):
        ModelParameters.from_dict({"rail": {"area_m2": "big"}})


def test_identity_leaves_out_inactive_option_fields():
    default = ModelParameters().identity()
    assert set(default["rail"]) == {
        "youngs_modulus_pa", "second_moment_m4", "mass_per_length_kg_per_m", "length_m",
        "sleeper_spacing_m",
    }  # fmt: skip
    assert set(default["supports"]) == {"stiffness_n_per_m", "damping_n_s_per_m"}
    # Inactive fields do not change the identity; active ones do.
    # (given, as a study's grid over the option may: `from_dict` refuses it otherwise)
    assert ModelParameters.from_dict({"rail": {"area_m2": 1.0}}, unused="allow").identity() == (
        default
    )
    assert ModelParameters.from_dict({"rail": {"theory": "euler_bernoulli"}}).identity() == default
    timo = ModelParameters.from_dict({"rail": {"theory": "timoshenko"}}).identity()
    assert timo["rail"]["theory"] == "timoshenko" and timo["rail"]["area_m2"] == 6.977e-3
    two = ModelParameters.from_dict({"supports": {"model": "two_layer"}}).identity()
    assert "stiffness_n_per_m" not in two["supports"] and two["supports"]["sleeper_mass_kg"] == 150
    softer = ModelParameters.from_dict(
        {"supports": {"model": "two_layer", "stiffness_n_per_m": 2.0e7}}, unused="allow"
    )
    assert softer.identity() == two


def test_shear_kink_flexibility_is_the_condensed_split_element_less_its_bending_part():
    """Split an element at e into two IIE elements, hold its ends, condense the common
    node: the point flexibility there, less a³b³/(3EI l³), is a b/(κGA l)."""
    from corrugation.model.rail import shear_kink_flexibility

    length, e = 0.3, 0.07
    _, ka = timoshenko_element_matrices(TIMOSHENKO, e)
    _, kb = timoshenko_element_matrices(TIMOSHENKO, length - e)
    inner = ka[2:, 2:] + kb[:2, :2]
    flexibility = np.linalg.inv(inner)[0, 0]
    bending = e**3 * (length - e) ** 3 / (3 * TIMOSHENKO.bending_stiffness_n_m2 * length**3)
    ei, kga = TIMOSHENKO.bending_stiffness_n_m2, TIMOSHENKO.shear_stiffness_n
    kink = shear_kink_flexibility(e, length, ei, kga)
    assert kink == pytest.approx(flexibility - bending, rel=1e-9)
    assert kink == pytest.approx(e * (length - e) / (kga * length), rel=0.02)  # the shear span
    assert shear_kink_flexibility(e, length, ei, 0.0) == 0.0  # Euler-Bernoulli: no kink


def test_timoshenko_deflection_under_a_load_inside_an_element_is_statically_exact():
    """N(e) q + g(e) P on a coarse mesh, plus the bending part a³b³/(3EI l³) P that the
    default model leaves out too, equals the deflection on a mesh with a node under the
    load (both statically exact): the shear kink is carried, not smoothed."""
    import scipy.sparse.linalg as spla

    from corrugation.model.rail import shear_kink_flexibility

    supports = SupportParameters()
    x, load = 24.0 + 0.6 / 8, 7e4  # a quarter into an element of the 2-per-bay mesh
    values = []
    for per_bay in (2, 8):
        mesh = RailMesh(TIMOSHENKO, per_bay)
        _, _, k = track_matrices(mesh, supports)
        element, local = mesh.locate(x)
        n = shape_functions(local, mesh.element_length_m, mesh.shear_parameter)
        f = np.zeros(k.shape[0])
        f[2 * element : 2 * element + 4] = load * n
        q = spla.spsolve(k.tocsc(), f)
        el, ei = mesh.element_length_m, TIMOSHENKO.bending_stiffness_n_m2
        kink = shear_kink_flexibility(local, el, ei, TIMOSHENKO.shear_stiffness_n)
        bending = local**3 * (el - local) ** 3 / (3 * ei * el**3)
        values.append(n @ q[2 * element : 2 * element + 4] + (kink + bending) * load)
    assert values[0] == pytest.approx(values[1], rel=1e-9)
