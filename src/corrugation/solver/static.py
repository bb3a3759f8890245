"""Static equilibrium of the coupled system at the start position."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from corrugation.model.contact import contact_force
from corrugation.model.system import TrackSystem

__all__ = ["ConvergenceError", "full_matrices", "static_equilibrium"]

NEWTON_MAX_ITERATIONS = 60


class ConvergenceError(RuntimeError):
    """Newton's iteration on the contact did not converge."""


def full_matrices(system: TrackSystem) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix]:
    """Block-diagonal `(M, C, K)` of rail and vehicle, without the contact springs."""

    def block(rail, vehicle):
        return sp.block_diag([rail, sp.csr_matrix(vehicle)], format="csr")

    return (
        block(system.rail_mass, system.vehicle_mass),
        block(system.rail_damping, system.vehicle_damping),
        block(system.rail_stiffness, system.vehicle_stiffness),
    )


def external_load(system: TrackSystem) -> np.ndarray:
    """Gravity on the vehicle bodies; the rail carries no self-weight (docs/model.md, "Loads")."""
    f = np.zeros(system.n_rail_dof + 10)
    f[system.n_rail_dof :] = system.vehicle_gravity_n
    return f


def solve_contact_newton(matrix, rhs, b, roughness, system, y_start, tolerance_m):
    """Solve `matrix y + B P(Bᵀy - r) = rhs` by Newton's method on the full system."""
    y = y_start.copy()
    for _ in range(NEWTON_MAX_ITERATIONS):
        delta = b.T @ y - roughness
        force, tangent = contact_force(
            delta, system.law, system.contact_stiffness_n_per_m, system.hertz_coefficient
        )
        residual = matrix @ y + b @ force - rhs
        jacobian = (matrix + b @ sp.diags(tangent) @ b.T).tocsc()
        step = spla.spsolve(jacobian, -residual)
        y += step
        if np.max(np.abs(b.T @ step)) <= tolerance_m:
            return y
    raise ConvergenceError("Newton iteration on the contact forces did not converge")


def static_equilibrium(system: TrackSystem) -> tuple[np.ndarray, np.ndarray]:
    """Displacements `y` (rail then vehicle) and contact forces at rest at `t = 0`."""
    _, _, k = full_matrices(system)
    x = system.wheel_positions(0.0)
    b = system.contact_matrix(x)
    r = system.roughness(x)
    f = external_load(system)
    kh = system.contact_stiffness_n_per_m
    # The linear law is exact in one solve; it is also Hertz's Newton start.
    y = spla.spsolve((k + kh * (b @ b.T)).tocsc(), f + kh * (b @ r))
    if system.law == "hertz":
        y = solve_contact_newton(k, f, b, r, system, y, 1e-15)
    force, _ = contact_force(b.T @ y - r, system.law, kh, system.hertz_coefficient)
    return y, force
