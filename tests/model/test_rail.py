"""Rail mesh, Hermite element matrices, and the static point load on discrete supports."""

import numpy as np
import pytest
import scipy.sparse.linalg as spla
from numpy.testing import assert_allclose

from corrugation.model.rail import (
    RailMesh,
    RailParameters,
    element_mass,
    element_stiffness,
    rail_matrices,
    shape_functions,
)
from corrugation.model.supports import SupportParameters, support_matrices

RAIL = RailParameters()


def test_mesh_sizes_follow_elements_per_bay():
    mesh = RailMesh(RAIL, 1)
    assert (mesh.n_elements, mesh.n_nodes, mesh.n_dof) == (80, 81, 162)  # the paper's mesh
    mesh4 = RailMesh(RAIL, 4)
    assert mesh4.n_dof == 2 * (320 + 1)
    assert mesh4.sleeper_nodes.size == 81
    assert_allclose(mesh4.node_x_m[mesh4.sleeper_nodes], np.arange(81) * 0.6, atol=1e-12)


@pytest.mark.parametrize("e", [0.0, 0.07, 0.3, 0.6])
def test_shape_functions_interpolate_cubics_exactly(e):
    length = 0.6
    n = shape_functions(e, length)
    # A cubic w(x) = 1 + 2x - 3x^2 + 0.5x^3 is reproduced from its nodal values/slopes.
    w = lambda x: 1 + 2 * x - 3 * x**2 + 0.5 * x**3  # noqa: E731
    dw = lambda x: 2 - 6 * x + 1.5 * x**2  # noqa: E731
    nodal = np.array([w(0.0), dw(0.0), w(length), dw(length)])
    assert n @ nodal == pytest.approx(w(e), abs=1e-12)


def test_element_mass_sums_to_beam_mass_and_stiffness_has_rigid_modes():
    m = element_mass(55.0, 0.6)
    rigid_translation = np.array([1.0, 0.0, 1.0, 0.0])
    assert rigid_translation @ m @ rigid_translation == pytest.approx(55.0 * 0.6)
    k = element_stiffness(4.68e6, 0.6)
    rigid_rotation = np.array([0.0, 1.0, 0.6, 1.0])
    assert_allclose(k @ rigid_translation, 0.0, atol=1e-6)
    assert_allclose(k @ rigid_rotation, 0.0, atol=1e-6)


def test_assembled_mass_is_the_rail_mass():
    mesh = RailMesh(RAIL, 2)
    m, _ = rail_matrices(mesh)
    ones = np.zeros(mesh.n_dof)
    ones[0::2] = 1.0
    assert ones @ (m @ ones) == pytest.approx(RAIL.mass_per_length_kg_per_m * RAIL.length_m)


def discrete_support_flexibility_solution(load_n, load_x, rail, supports):
    """Exact Euler-Bernoulli statics of a free beam on discrete springs (force method).

    The beam is described by its left end's displacement and slope plus the deflection
    of a cantilever clamped there under the point load and the spring reactions
    `-k w_j`; overall force and moment equilibrium replace the clamp's reactions.
    Independent of the finite-element code.
    """
    ei = rail.bending_stiffness_n_m2
    k = supports.stiffness_n_per_m
    xs = np.arange(rail.n_bays + 1) * rail.sleeper_spacing_m

    def cantilever(s, x):  # deflection at x under a unit load at s, clamped at 0
        a, b = np.minimum(s, x), np.maximum(s, x)
        return a**2 * (3 * b - a) / (6 * ei)

    n = xs.size
    # Unknowns: w_j (n), w0, theta0.
    a = np.zeros((n + 2, n + 2))
    rhs = np.zeros(n + 2)
    for j, xj in enumerate(xs):
        a[j, j] += 1.0
        a[j, :n] += k * cantilever(xs, xj)
        a[j, n] = -1.0
        a[j, n + 1] = -xj
        rhs[j] = load_n * cantilever(load_x, xj)
    a[n, :n] = k  # vertical equilibrium
    rhs[n] = load_n
    a[n + 1, :n] = k * xs  # moment equilibrium about x = 0
    rhs[n + 1] = load_n * load_x
    return xs, np.linalg.solve(a, rhs)[:n]


def test_static_point_load_matches_exact_discrete_support_solution_and_winkler():
    supports = SupportParameters()
    load = 72_963.0
    mesh = RailMesh(RAIL, 1)
    m, k_r = rail_matrices(mesh)
    k_s = support_matrices(mesh, supports).stiffness
    f = np.zeros(mesh.n_dof)
    mid = mesh.node_at(24.0)
    f[2 * mid] = load
    w = spla.spsolve((k_r + k_s).tocsc(), f)[0::2]
    xs, exact = discrete_support_flexibility_solution(load, 24.0, RAIL, supports)
    # Hermite cubics are exact for a beam loaded only at nodes: agreement to rounding.
    assert_allclose(w, exact, rtol=0, atol=1e-6 * exact.max())
    assert abs(w[mid] - exact[40]) <= 1e-6 * exact[40]
    # Continuous Winkler foundation k = k_s/a: w0 = P β / 2k, β = (k / 4EI)^(1/4).
    k_found = supports.stiffness_n_per_m / RAIL.sleeper_spacing_m
    beta = (k_found / (4 * RAIL.bending_stiffness_n_m2)) ** 0.25
    winkler = load * beta / (2 * k_found)
    assert w[mid] == pytest.approx(winkler, rel=0.03)
