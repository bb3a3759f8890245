"""The rail: an Euler-Bernoulli beam of Hermite (cubic) elements (paper eq. 4-7)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

__all__ = [
    "RailMesh",
    "RailParameters",
    "element_mass",
    "element_stiffness",
    "rail_matrices",
    "shape_functions",
]


@dataclass(frozen=True)
class RailParameters:
    """Rail properties (paper Table 2); SI units as the field names say."""

    youngs_modulus_pa: float = 2.0e11
    second_moment_m4: float = 2.34e-5
    mass_per_length_kg_per_m: float = 55.0
    length_m: float = 48.0
    sleeper_spacing_m: float = 0.6

    @property
    def bending_stiffness_n_m2(self) -> float:
        return self.youngs_modulus_pa * self.second_moment_m4

    @property
    def n_bays(self) -> int:
        """Number of sleeper bays; the rail length must be a whole number of them."""
        return int(round(self.length_m / self.sleeper_spacing_m))


@dataclass(frozen=True)
class RailMesh:
    """A uniform mesh with `elements_per_bay` elements in every sleeper bay.

    DOF `2j` is the deflection `w` of node `j`, DOF `2j + 1` its rotation `θ = dw/dx`.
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
        return 2 * self.n_nodes

    @property
    def element_length_m(self) -> float:
        return self.rail.sleeper_spacing_m / self.elements_per_bay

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
        e = min(max(int(x_m // self.element_length_m), 0), self.n_elements - 1)
        return e, x_m - e * self.element_length_m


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


def shape_functions(e: float, length: float) -> np.ndarray:
    """Cubic Hermite shape functions `N(e)` at local coordinate `e` (paper eq. 5).

    The paper prints `N_2 = e[1 - 2(e/l) + 2(e/l)^2]`; the Hermite function (and the one
    consistent with eq. 6-7) is `e[1 - 2(e/l) + (e/l)^2]`, used here.
    """
    s = e / length
    return np.array(
        [
            1.0 - 3.0 * s**2 + 2.0 * s**3,
            e * (1.0 - 2.0 * s + s**2),
            3.0 * s**2 - 2.0 * s**3,
            e * (s**2 - s),
        ]
    )


def rail_matrices(mesh: RailMesh) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Assembled rail mass and bending stiffness matrices `(M_r, K_r)`, free ends."""
    rail = mesh.rail
    me = element_mass(rail.mass_per_length_kg_per_m, mesh.element_length_m)
    ke = element_stiffness(rail.bending_stiffness_n_m2, mesh.element_length_m)
    first_dof = 2 * np.arange(mesh.n_elements)
    dofs = first_dof[:, None] + np.arange(4)[None, :]
    rows = np.repeat(dofs, 4, axis=1).ravel()
    cols = np.tile(dofs, (1, 4)).ravel()
    n = mesh.n_dof
    m = sp.coo_matrix((np.tile(me.ravel(), mesh.n_elements), (rows, cols)), shape=(n, n))
    k = sp.coo_matrix((np.tile(ke.ravel(), mesh.n_elements), (rows, cols)), shape=(n, n))
    return m.tocsr(), k.tocsr()
