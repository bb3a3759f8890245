"""Static equilibrium of the coupled system at the start position."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from corrugation.model.contact import contact_force_in_series
from corrugation.model.system import N_VEHICLE_DOF, TrackSystem

__all__ = ["ConvergenceError", "full_matrices", "full_stiffness", "static_equilibrium"]

NEWTON_MAX_ITERATIONS = 60


class ConvergenceError(RuntimeError):
    """Newton's iteration on the contact did not converge."""


def _block(track, vehicle) -> sp.csr_matrix:
    return sp.block_diag([track, sp.csr_matrix(vehicle)], format="csr")


def full_matrices(system: TrackSystem) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix]:
    """Block-diagonal `(M, C, K)` of track and vehicle, without the contact springs."""
    return (
        _block(system.track_mass, system.vehicle_mass),
        _block(system.track_damping, system.vehicle_damping),
        full_stiffness(system),
    )


# The `K`s assembled lately, by the content of the blocks they were made from: a run's
# two static solves (its system and the same system smooth) share both blocks, and so do
# a study's runs on one mesh (`shared_track_matrices` hands each run a copy of the same
# track block, the vehicle's 10x10 block is the same numbers), while a shard's runs take
# turns between a few meshes; the assembly was a third of each solve.
_STIFFNESS: dict = {}
KEPT_STIFFNESS = 8


def _content(matrix) -> tuple:
    """A key equal for two blocks of equal shape and entries: a sparse block's CSR
    arrays, a dense one's values."""
    if sp.issparse(matrix):
        csr = matrix.tocsr()
        return matrix.shape, csr.data.tobytes(), csr.indices.tobytes(), csr.indptr.tobytes()
    return matrix.shape, np.ascontiguousarray(matrix).tobytes()


def full_stiffness(system: TrackSystem) -> sp.csr_matrix:
    """`K` of `full_matrices` alone: statics needs no mass or damping (a run does two
    static solves, and assembling `M` and `C` as well was most of each). The same
    matrix object again for blocks of the same content: callers must not change it in
    place."""
    key = (_content(system.track_stiffness), _content(system.vehicle_stiffness))
    if key in _STIFFNESS:
        return _STIFFNESS[key]
    stiffness = _block(system.track_stiffness, system.vehicle_stiffness)
    if len(_STIFFNESS) >= KEPT_STIFFNESS:
        del _STIFFNESS[next(iter(_STIFFNESS))]  # the oldest
    _STIFFNESS[key] = stiffness
    return stiffness


def external_load(system: TrackSystem) -> np.ndarray:
    """Gravity on the vehicle bodies; the rail carries no self-weight (docs/model.md, "Loads")."""
    f = np.zeros(system.n_track_dof + N_VEHICLE_DOF)
    f[system.n_track_dof :] = system.vehicle_gravity_n
    return f


def solve_contact_newton(matrix, rhs, b, roughness, system, y_start, tolerance_m, time_s):
    """Solve `matrix y + B P(Bᵀy - r) = rhs` by Newton's method on the full system
    (`P` with any shear-kink flexibility in series, at the wheels' positions at `time_s`)."""
    y = y_start.copy()
    kink = system.kink_flexibility(system.wheel_positions(time_s))
    for _ in range(NEWTON_MAX_ITERATIONS):
        delta = b.T @ y - roughness
        force, tangent = contact_force_in_series(
            delta, system.law, system.contact_stiffness_n_per_m, system.hertz_coefficient, kink
        )
        residual = matrix @ y + b @ force - rhs
        jacobian = (matrix + b @ sp.diags(tangent) @ b.T).tocsc()
        step = spla.spsolve(jacobian, -residual)
        y += step
        if np.max(np.abs(b.T @ step)) <= tolerance_m:
            return y
    raise ConvergenceError("Newton iteration on the contact forces did not converge")


# The last factorised `A = K + B diag(e) Bᵀ` with its solves of `B`, keyed by the
# stiffness object and the bytes of `B` and `e`: a run's two static solves (its system
# and the same system smooth) put the wheels at the same places on the same track.
_LAST_FACTOR: list = []


def _contact_factor(k, b, effective):
    """`(lu, W, G)`: the LU factors of `A = K + B diag(e) Bᵀ`, `W = A⁻¹B` and `G = BᵀW`."""
    key = (b.data.tobytes(), b.indices.tobytes(), effective.tobytes())
    if _LAST_FACTOR and _LAST_FACTOR[0] is k and _LAST_FACTOR[1] == key:
        return _LAST_FACTOR[2]
    lu = spla.splu((k + (b @ sp.diags(effective)) @ b.T).tocsc())
    w = lu.solve(b.toarray())
    factor = (lu, w, b.T @ w)
    _LAST_FACTOR[:] = [k, key, factor]
    return factor


def static_equilibrium(system: TrackSystem) -> tuple[np.ndarray, np.ndarray]:
    """Displacements `y` (track then vehicle) and contact forces at rest at `t = 0`.

    `K y + B P(Bᵀy - r) = f`. `K` alone is singular (the vehicle rests on the contact
    only), so the contact's linear springs `e` (`K_H`, with any shear kink in series)
    join it: `A = K + B diag(e) Bᵀ`, factorised once. With `q = P(u - r) - e u` at the
    wheels' approaches `u = Bᵀy` the equation is `A y = f - B q`, so `y = A⁻¹f - W q`
    and the unknowns are the four approaches: `u = Bᵀ A⁻¹ f - G q(u)`, `G = Bᵀ A⁻¹ B`.
    The linear law has `q = -e r` and is exact in one solve; Hertz's Newton runs on
    those four unknowns (to 1e-15 m), from the linear solution."""
    k = full_stiffness(system)
    x = system.wheel_positions(0.0)
    b = system.contact_matrix(x)
    r = system.roughness(x)
    f = external_load(system)
    kh = system.contact_stiffness_n_per_m
    kink = system.kink_flexibility(x)
    effective = kh / (1.0 + kh * kink)
    lu, w, g = _contact_factor(k, b, effective)
    y_load = lu.solve(f)
    u_load = b.T @ y_load
    q = -effective * r
    if system.law == "hertz":
        q = _hertz_approaches(u_load, g, q, r, effective, system, kink)
    y = y_load - w @ q
    force, _ = contact_force_in_series(b.T @ y - r, system.law, kh, system.hertz_coefficient, kink)
    return y, force


def _hertz_approaches(u_load, g, q, r, effective, system, kink):
    """`q = P(u - r) - e u` at the `u` that solves `u = u_load - G q(u)`: Newton's method
    on the four approaches from the linear law's `q`."""
    kh, coefficient = system.contact_stiffness_n_per_m, system.hertz_coefficient

    def law(u):
        return contact_force_in_series(u - r, system.law, kh, coefficient, kink)

    eye = np.eye(q.size)
    u = u_load - g @ q
    for _ in range(NEWTON_MAX_ITERATIONS):
        force, tangent = law(u)
        q = force - effective * u
        step = np.linalg.solve(eye + g * (tangent - effective), u_load - g @ q - u)
        u += step
        if np.max(np.abs(step)) <= 1e-15:
            return law(u)[0] - effective * u
    raise ConvergenceError("Newton iteration on the static contact forces did not converge")
