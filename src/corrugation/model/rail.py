"""The rail: a beam of two-DOF-per-node elements, Euler-Bernoulli (Hermite cubics, paper
eq. 4-7, the default) or Timoshenko (shear and rotary inertia).

The Timoshenko element is the interdependent interpolation element (IIE) of Friedman &
Kosmatka (1993, Computers & Structures 47:473) and Reddy (1997): cubic deflection and
quadratic rotation interpolations linked through `Φ = 12 EI / (κ G A l²)`, so that the
shear strain is constant over the element and the element is free of shear locking. It
reduces to the Hermite element at `Φ = 0`. DOF `2j` is the deflection `w` of node `j`,
DOF `2j + 1` its rotation (`θ = dw/dx` for Euler-Bernoulli; the cross-section's rotation
`ψ` for Timoshenko).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from corrugation.jit import njit

__all__ = [
    "RAIL_DOF_PER_NODE",
    "RAIL_THEORIES",
    "RailMesh",
    "RailParameters",
    "element_mass",
    "element_stiffness",
    "locate_element",
    "rail_matrices",
    "rotation_shape_functions",
    "shape_functions",
    "shape_functions_into",
    "shear_kink_flexibility",
    "timoshenko_element_matrices",
]

RAIL_THEORIES = ("euler_bernoulli", "timoshenko")
RAIL_DOF_PER_NODE = 2
QUADRATURE_POINTS = 4  # Gauss-Legendre: exact for the degree-6 integrands of the IIE


@dataclass(frozen=True)
class RailParameters:
    """Rail properties (paper Table 2); SI units as the field names say."""

    youngs_modulus_pa: float = 2.0e11
    second_moment_m4: float = 2.34e-5
    mass_per_length_kg_per_m: float = 55.0
    length_m: float = 48.0
    sleeper_spacing_m: float = 0.6
    theory: str = "euler_bernoulli"
    # Timoshenko only (a UIC54-like rail: 55 kg/m over 6.977e-3 m² is steel's 7,883 kg/m³).
    shear_modulus_pa: float = 7.7e10
    shear_coefficient: float = 0.34
    area_m2: float = 6.977e-3
    # the bending stress M/Z (an output only): UIC54's foot, whose I is this rail's
    section_modulus_m3: float = 2.79e-4

    @property
    def bending_stiffness_n_m2(self) -> float:
        return self.youngs_modulus_pa * self.second_moment_m4

    @property
    def is_timoshenko(self) -> bool:
        return self.theory == "timoshenko"

    @property
    def shear_stiffness_n(self) -> float:
        """`κ G A`, the Timoshenko rail's shear stiffness."""
        return self.shear_coefficient * self.shear_modulus_pa * self.area_m2

    @property
    def rotary_inertia_kg_m(self) -> float:
        """`ρ I = m̄ I / A`, the rotary inertia per length (Timoshenko)."""
        return self.mass_per_length_kg_per_m * self.second_moment_m4 / self.area_m2

    def shear_parameter(self, element_length_m: float) -> float:
        """`Φ = 12 EI / (κ G A l²)` of an element; 0 for Euler-Bernoulli."""
        if not self.is_timoshenko:
            return 0.0
        return 12.0 * self.bending_stiffness_n_m2 / (self.shear_stiffness_n * element_length_m**2)

    @property
    def n_bays(self) -> int:
        """Number of sleeper bays; the rail length must be a whole number of them."""
        return int(round(self.length_m / self.sleeper_spacing_m))

    def whole_bays_problem(self) -> str | None:
        """Why `length_m` is not a whole number of sleeper bays (one line naming it, its
        value and the nearest lengths that are), or None."""
        bays = self.length_m / self.sleeper_spacing_m
        if abs(bays - round(bays)) <= 1e-9 * max(bays, 1.0):
            return None
        below = math.floor(bays) * self.sleeper_spacing_m
        above = math.ceil(bays) * self.sleeper_spacing_m
        return (
            f"params.rail.length_m = {self.length_m:g} is {bays:.6g} sleeper bays of "
            f"rail.sleeper_spacing_m = {self.sleeper_spacing_m:g} m; it must be a whole "
            f"number of bays: the nearest are {below:.6g} and {above:.6g} m"
        )


@dataclass(frozen=True)
class RailMesh:
    """A uniform mesh with `elements_per_bay` elements in every sleeper bay.

    DOF `2j` is the deflection `w` of node `j`, DOF `2j + 1` its rotation.
    """

    rail: RailParameters
    elements_per_bay: int

    @property
    def n_elements(self) -> int:
        return self.rail.n_bays * self.elements_per_bay

    @property
    def n_nodes(self) -> int:
        return self.n_elements + 1

    @property
    def n_dof(self) -> int:
        return RAIL_DOF_PER_NODE * self.n_nodes

    @property
    def element_length_m(self) -> float:
        return self.rail.sleeper_spacing_m / self.elements_per_bay

    @property
    def shear_parameter(self) -> float:
        """`Φ` of every element (uniform mesh); 0 for Euler-Bernoulli."""
        return self.rail.shear_parameter(self.element_length_m)

    @property
    def node_x_m(self) -> np.ndarray:
        return np.arange(self.n_nodes) * self.element_length_m

    @property
    def sleeper_nodes(self) -> np.ndarray:
        return np.arange(0, self.n_nodes, self.elements_per_bay)

    def node_at(self, x_m: float) -> int:
        """Index of the node at `x_m`, which must lie on a node."""
        j = int(round(x_m / self.element_length_m))
        if abs(j * self.element_length_m - x_m) > 1e-9 * self.rail.length_m:
            raise ValueError(f"x = {x_m} m is not on a node of the mesh")
        return j

    def locate(self, x_m: float) -> tuple[int, float]:
        """Element holding `x_m` and the local coordinate `e` from its left node."""
        return locate_element(x_m, self.element_length_m, self.n_elements)


@njit
def locate_element(x_m, element_length_m, n_elements):
    """Element holding `x_m` (clamped to the rail) and the local coordinate from its left node."""
    e = min(max(int(x_m // element_length_m), 0), n_elements - 1)
    return e, x_m - e * element_length_m


def element_mass(mass_per_length: float, length: float) -> np.ndarray:
    """Consistent mass matrix of one Hermite element (paper eq. 6)."""
    el = length
    return (mass_per_length * el / 420.0) * np.array(
        [
            [156.0, 22 * el, 54.0, -13 * el],
            [22 * el, 4 * el**2, 13 * el, -3 * el**2],
            [54.0, 13 * el, 156.0, -22 * el],
            [-13 * el, -3 * el**2, -22 * el, 4 * el**2],
        ]
    )


def element_stiffness(bending_stiffness: float, length: float) -> np.ndarray:
    """Bending stiffness matrix of one Hermite element (paper eq. 7)."""
    el = length
    return (bending_stiffness / el**3) * np.array(
        [
            [12.0, 6 * el, -12.0, 6 * el],
            [6 * el, 4 * el**2, -6 * el, 2 * el**2],
            [-12.0, -6 * el, 12.0, -6 * el],
            [6 * el, 2 * el**2, -6 * el, 4 * el**2],
        ]
    )


@njit
def shape_functions_into(e, length, phi, out):
    """Deflection shape functions `N(e)` at local coordinate `e` into `out` (4,).

    `phi = 0`: the cubic Hermite functions of paper eq. 5 (the paper prints
    `N_2 = e[1 - 2(e/l) + 2(e/l)^2]`; the Hermite function, consistent with eq. 6-7, is
    `e[1 - 2(e/l) + (e/l)^2]`). `phi > 0`: the IIE's deflection functions (Friedman &
    Kosmatka 1993), e.g. `N_1 = (1 + Φ - Φs - 3s² + 2s³) / (1 + Φ)`, `s = e/l`.
    The Hermite branch keeps its own arithmetic so that default results stay bit for bit.
    """
    s = e / length
    if phi == 0.0:
        out[0] = 1.0 - 3.0 * s * s + 2.0 * s * s * s
        out[1] = e * (1.0 - 2.0 * s + s * s)
        out[2] = 3.0 * s * s - 2.0 * s * s * s
        out[3] = e * (s * s - s)
        return
    ss = s * s
    sss = ss * s
    scale = 1.0 / (1.0 + phi)
    out[0] = ((1.0 + phi) - phi * s - 3.0 * ss + 2.0 * sss) * scale
    out[1] = length * (sss - (2.0 + 0.5 * phi) * ss + (1.0 + 0.5 * phi) * s) * scale
    out[2] = (3.0 * ss - 2.0 * sss + phi * s) * scale
    out[3] = length * (sss - (1.0 - 0.5 * phi) * ss - 0.5 * phi * s) * scale


def shape_functions(e: float, length: float, phi: float = 0.0) -> np.ndarray:
    """Deflection shape functions `N(e)` (4,), as `shape_functions_into` computes them.

    The Hermite case (`phi = 0`) keeps the arithmetic MODEL_VERSION 1 used on this path
    (`s**2`, `s**3`), which rounds differently from the compiled kernel's `s*s*s` in the
    last bit; contact-loss runs amplify such differences, and default results must not
    change.
    """
    if phi == 0.0:
        s = e / length
        return np.array(
            [
                1.0 - 3.0 * s**2 + 2.0 * s**3,
                e * (1.0 - 2.0 * s + s**2),
                3.0 * s**2 - 2.0 * s**3,
                e * (s**2 - s),
            ]
        )
    out = np.empty(4)
    shape_functions_into(float(e), float(length), float(phi), out)
    return out


def rotation_shape_functions(e, length: float, phi: float) -> np.ndarray:
    """The IIE's rotation functions `ψ = N_ψ(e) q_e` (Friedman & Kosmatka 1993), (4, ...).

    At `phi = 0` they are the derivatives of the Hermite functions.
    """
    s = np.asarray(e, dtype=float) / length
    scale = 1.0 / (1.0 + phi)
    return scale * np.array(
        [
            6.0 * (s**2 - s) / length,
            3.0 * s**2 - (4.0 + phi) * s + 1.0 + phi,
            -6.0 * (s**2 - s) / length,
            3.0 * s**2 - (2.0 - phi) * s,
        ]
    )


def _deflection_derivatives(e, length: float, phi: float) -> np.ndarray:
    """`dN/dx` of the deflection functions at `e` (4, ...)."""
    s = np.asarray(e, dtype=float) / length
    scale = 1.0 / (1.0 + phi)
    return scale * np.array(
        [
            (6.0 * s**2 - 6.0 * s - phi) / length,
            3.0 * s**2 - (4.0 + phi) * s + 1.0 + 0.5 * phi,
            (-6.0 * s**2 + 6.0 * s + phi) / length,
            3.0 * s**2 - (2.0 - phi) * s - 0.5 * phi,
        ]
    )


def timoshenko_element_matrices(rail: RailParameters, length: float) -> tuple:
    """Consistent mass (translation and rotary inertia) and stiffness of one IIE element.

    `M = ∫ (ρA N_wᵀN_w + ρI N_ψᵀN_ψ) dx`, `K = ∫ (EI N_ψ'ᵀN_ψ' + κGA γᵀγ) dx` with the shear
    strain `γ = N_w' - N_ψ` (constant: no shear locking), by Gauss-Legendre quadrature.
    `K` equals the closed form of Friedman & Kosmatka (1993, eq. 20).
    """
    phi = rail.shear_parameter(length)
    points, weights = np.polynomial.legendre.leggauss(QUADRATURE_POINTS)
    e = 0.5 * length * (points + 1.0)
    w = 0.5 * length * weights
    n_w = np.stack([shape_functions(x, length, phi) for x in e], axis=1)
    n_psi = rotation_shape_functions(e, length, phi)
    s = e / length
    scale = 1.0 / (1.0 + phi)
    d_psi = (
        scale
        * np.array(
            [
                6.0 * (2.0 * s - 1.0) / length,
                6.0 * s - (4.0 + phi),
                -6.0 * (2.0 * s - 1.0) / length,
                6.0 * s - (2.0 - phi),
            ]
        )
        / length
    )
    gamma = _deflection_derivatives(e, length, phi) - n_psi
    mass = (
        rail.mass_per_length_kg_per_m * (n_w * w) @ n_w.T
        + rail.rotary_inertia_kg_m * (n_psi * w) @ n_psi.T
    )
    stiffness = (
        rail.bending_stiffness_n_m2 * (d_psi * w) @ d_psi.T
        + rail.shear_stiffness_n * (gamma * w) @ gamma.T
    )
    return mass, stiffness


def element_matrices(mesh: RailMesh) -> tuple[np.ndarray, np.ndarray]:
    """`(M_e, K_e)` of the mesh's elements (all alike), for its beam theory."""
    rail = mesh.rail
    if rail.is_timoshenko:
        return timoshenko_element_matrices(rail, mesh.element_length_m)
    return (
        element_mass(rail.mass_per_length_kg_per_m, mesh.element_length_m),
        element_stiffness(rail.bending_stiffness_n_m2, mesh.element_length_m),
    )


@njit
def bending_moment_at(q, first, local, ke, shapes, force):
    """The rail's bending moment (sagging positive) under a wheel at local coordinate
    `local` of the element whose first DOF is `first`, loaded by `force` (downward):
    the element's end forces from its neighbours, `r = K_e q_e - Nᵀ P`, taken about
    the wheel, `M = r_θ1 - r_w1 e` (the left part's equilibrium; exact in statics, where
    a Hermite mesh's nodal values are; the element's own inertia is left out)."""
    r0 = -shapes[0] * force
    r1 = -shapes[1] * force
    for k in range(4):
        r0 += ke[0, k] * q[first + k]
        r1 += ke[1, k] * q[first + k]
    return r1 - r0 * local


def rail_matrices(mesh: RailMesh) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Assembled rail mass and bending stiffness matrices `(M_r, K_r)`, free ends."""
    me, ke = element_matrices(mesh)
    first_dof = RAIL_DOF_PER_NODE * np.arange(mesh.n_elements)
    dofs = first_dof[:, None] + np.arange(4)[None, :]
    rows = np.repeat(dofs, 4, axis=1).ravel()
    cols = np.tile(dofs, (1, 4)).ravel()
    n = mesh.n_dof
    m = sp.coo_matrix((np.tile(me.ravel(), mesh.n_elements), (rows, cols)), shape=(n, n))
    k = sp.coo_matrix((np.tile(ke.ravel(), mesh.n_elements), (rows, cols)), shape=(n, n))
    return m.tocsr(), k.tocsr()


@njit
def _iie_stiffness(ei, kga, length, out):
    """Friedman & Kosmatka's IIE stiffness of one element (their closed form) into `out`."""
    phi = 12.0 * ei / (kga * length * length)
    c = ei / ((1.0 + phi) * length**3)
    el = length
    out[0, 0], out[0, 1], out[0, 2], out[0, 3] = 12.0, 6.0 * el, -12.0, 6.0 * el
    out[1, 1], out[1, 2], out[1, 3] = (4.0 + phi) * el * el, -6.0 * el, (2.0 - phi) * el * el
    out[2, 2], out[2, 3] = 12.0, -6.0 * el
    out[3, 3] = (4.0 + phi) * el * el
    for i in range(4):
        for j in range(i, 4):
            out[i, j] *= c
            out[j, i] = out[i, j]


@njit
def _iie_end_stiffness(ei, kga, length):
    """`(k_ww, k_wθ, k_θθ)` of one end of an IIE element, as `_iie_stiffness` computes
    them (`[0,0], [0,1], [1,1]`; the other end's `k_wθ` is the negative): no matrix to
    allocate where a kernel calls it every step."""
    phi = 12.0 * ei / (kga * length * length)
    c = ei / ((1.0 + phi) * length**3)
    el = length
    return 12.0 * c, 6.0 * el * c, (4.0 + phi) * el * el * c


@njit
def shear_kink_flexibility(e, length, ei, kga):
    """What a Timoshenko rail deflects under a point load at `e` beyond the IIE's cubic
    interpolation of its nodal values, per newton (m/N); 0 when `kga = 0` (an
    Euler-Bernoulli rail).

    Under a point load the Timoshenko beam's slope jumps by `P/κGA` (a shear kink) that
    no cubic in the element holds, so `N(e) q` alone misses a local deflection of order
    `P l/κGA` and converges only linearly with the element length. The exact static
    deflection under the load is `N(e) q + g_T(e) P`, `g_T` the element's own point
    flexibility with its ends held (the element split at `e` into two IIE elements,
    exact in statics, their common node condensed). Returned is `g_T` less its
    Euler-Bernoulli part `a³b³/(3 EI l³)` (`a = e`, `b = l - e`), which the default
    model leaves out too (it converges as `l³`), so that a Timoshenko rail of huge shear
    stiffness is the default model. About `a b/(κGA l)`; the load point's inertia is
    neglected.
    """
    a = e
    b = length - e
    if kga == 0.0 or a <= 1e-9 * length or b <= 1e-9 * length:
        return 0.0
    # The common node's entries: the left element's right end, the right one's left end.
    a_w, a_wt, a_tt = _iie_end_stiffness(ei, kga, a)
    b_w, b_wt, b_tt = _iie_end_stiffness(ei, kga, b)
    k00 = a_w + b_w
    k01 = -a_wt + b_wt
    k11 = a_tt + b_tt
    timoshenko = k11 / (k00 * k11 - k01 * k01)
    return timoshenko - a**3 * b**3 / (3.0 * ei * length**3)
