"""The fast solver: Newmark average acceleration with the contact as a rank-4 coupling.

Without the contact springs the effective matrix `A = K + a0 M + a1 C` is constant and
block diagonal: a banded rail block (half-bandwidth 3) and a dense 10x10 vehicle block.
Each step solves the rail once with the factorised band, condenses the system onto the
four contact compressions `δ` (`δ + F P(δ) = δ0`, `F = Bᵀ A⁻¹ B`, 4x4), solves that
small system (one solve for the linear law, Newton for Hertz), and corrects the rail
with a second band solve. This is the reference solver's algebra, reordered.
"""

from __future__ import annotations

import numba as nb
import numpy as np
import scipy.linalg as sla

from corrugation.model.system import TrackSystem
from corrugation.solver.history import History, newmark_constants
from corrugation.solver.static import NEWTON_MAX_ITERATIONS, static_equilibrium

__all__ = ["DivergenceError", "solve_fast"]

LAW_CODES = {"linear": 0, "hertz": 1}
NEWTON_TOLERANCE_M = 1e-16
HALF_BANDWIDTH = 3
INFLUENCE_TOLERANCE = 1e-17


class DivergenceError(RuntimeError):
    """The state became non-finite, or Newton's iteration failed."""


def lower_band(matrix, half_bandwidth: int = HALF_BANDWIDTH) -> np.ndarray:
    """Lower band storage `ab[k, i] = A[i + k, i]` of a symmetric sparse matrix."""
    dense_diagonals = np.zeros((half_bandwidth + 1, matrix.shape[0]))
    for k in range(half_bandwidth + 1):
        d = matrix.diagonal(-k)
        dense_diagonals[k, : d.size] = d
    return dense_diagonals


def ldl_band(band: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`A = L D Lᵀ` with unit `L` in lower band storage (`unit[k, i] = L[i+k, i]`)."""
    chol = sla.cholesky_banded(band, lower=True)
    unit = chol / chol[0][None, :]
    for k in range(1, HALF_BANDWIDTH + 1):  # column i of L scaled by its diagonal
        unit[k, : chol.shape[1] - k] = chol[k, : chol.shape[1] - k] / chol[0, : chol.shape[1] - k]
    return unit, 1.0 / chol[0] ** 2


@nb.njit(cache=True)
def _band_solve(unit, inv_d, b, out):
    """Solve `L D Lᵀ x = b` (half-bandwidth 3, n >= 4) into `out`.

    Each row's dependence on the previous one is a single multiply-add, kept last and
    in registers: the sweeps are latency bound, not flop bound.
    """
    n = b.size
    l1, l2, l3 = unit[1], unit[2], unit[3]
    y3 = b[0]
    y2 = b[1] - l1[0] * y3
    y1 = b[2] - l2[0] * y3 - l1[1] * y2
    out[0], out[1], out[2] = y3, y2, y1
    for i in range(3, n):
        s = b[i] - l3[i - 3] * y3 - l2[i - 2] * y2 - l1[i - 1] * y1
        out[i] = s
        y3, y2, y1 = y2, y1, s
    m = n - 1
    x3 = out[m] * inv_d[m]
    x2 = out[m - 1] * inv_d[m - 1] - l1[m - 1] * x3
    x1 = out[m - 2] * inv_d[m - 2] - l2[m - 2] * x3 - l1[m - 2] * x2
    out[m], out[m - 1], out[m - 2] = x3, x2, x1
    for i in range(n - 4, -1, -1):
        s = out[i] * inv_d[i] - l3[i] * x3 - l2[i] * x2 - l1[i] * x1
        out[i] = s
        x3, x2, x1 = x2, x1, s


@nb.njit(cache=True)
def band_inverse(unit, inv_d):
    """Dense `A⁻¹` column by column from the band factors (A is symmetric)."""
    n = inv_d.size
    inverse = np.empty((n, n))
    e = np.zeros(n)
    col = np.empty(n)
    for j in range(n):
        e[j] = 1.0
        _band_solve(unit, inv_d, e, col)
        inverse[j, :] = col
        e[j] = 0.0
    return inverse


@nb.njit(cache=True)
def _band_matvec(band, x, out):
    """`out = A x` for symmetric `A` in lower band storage (half-bandwidth 3)."""
    n = x.size
    d0, d1, d2, d3 = band[0], band[1], band[2], band[3]
    for i in range(n):
        s = d0[i] * x[i]
        if i >= 1:
            s += d1[i - 1] * x[i - 1]
        if i >= 2:
            s += d2[i - 2] * x[i - 2]
        if i >= 3:
            s += d3[i - 3] * x[i - 3]
        if i + 1 < n:
            s += d1[i] * x[i + 1]
        if i + 2 < n:
            s += d2[i] * x[i + 2]
        if i + 3 < n:
            s += d3[i] * x[i + 3]
        out[i] = s


@nb.njit(cache=True)
def _solve_small(m, x):
    """Solve `m y = x` in place (`x` becomes `y`, `m` is destroyed): Gaussian
    elimination with partial pivoting, for the 4x4 contact systems."""
    n = x.size
    for col in range(n):
        piv = col
        for r in range(col + 1, n):
            if abs(m[r, col]) > abs(m[piv, col]):
                piv = r
        if piv != col:
            for c in range(n):
                m[col, c], m[piv, c] = m[piv, c], m[col, c]
            x[col], x[piv] = x[piv], x[col]
        for r in range(col + 1, n):
            f = m[r, col] / m[col, col]
            for c in range(col, n):
                m[r, c] -= f * m[col, c]
            x[r] -= f * x[col]
    for r in range(n - 1, -1, -1):
        s = x[r]
        for c in range(r + 1, n):
            s -= m[r, c] * x[c]
        x[r] = s / m[r, r]


@nb.njit(cache=True)
def _contact_law(delta, law, kh, g, force, tangent):
    """Contact forces and tangents into `force`, `tangent` (see model/contact.py)."""
    for i in range(delta.size):
        if law == 0:
            force[i] = kh * delta[i]
            tangent[i] = kh
        elif delta[i] > 0.0:
            root = np.sqrt(delta[i] / g)
            force[i] = root * root * root
            tangent[i] = 1.5 * root / g
        else:
            force[i] = 0.0
            tangent[i] = 0.0


@nb.njit(cache=True)
def _time_loop(
    n_steps,
    dt,
    coeffs,
    rail_mass_band,
    rail_damping_diag,
    unit,
    inv_d,
    rail_inverse,
    veh_mass,
    veh_damping,
    veh_inverse,
    veh_load,
    z_static,
    q,
    qd,
    qdd,
    z,
    zd,
    zdd,
    x0,
    speed,
    offsets,
    element_length,
    n_elements,
    depth,
    wavelength,
    law,
    kh,
    g,
    mid,
    out_mid,
    out_under,
    out_force,
    out_wheel,
    out_acc,
    max_newton,
    tol,
    window,
):
    a0, a1, a2, a3, a4, a5, a6, a7 = coeffs
    n_r = q.size
    h = np.empty(n_r)
    rhs_r = np.empty(n_r)
    u_r = np.empty(n_r)
    q_new = np.empty(n_r)
    first = np.empty(4, dtype=np.int64)
    shapes = np.empty((4, 4))
    rough = np.empty(4)
    delta0 = np.empty(4)
    flex = np.empty((4, 4))
    rhs_v = np.empty(10)
    hv = np.empty(10)
    gv = np.empty(10)
    u_v = np.empty(10)
    delta = np.empty(4)
    delta_prev = np.empty(4)
    force = np.empty(4)
    tangent = np.empty(4)
    step = np.empty(4)
    jac = np.empty((4, 4))
    for i in range(4):  # previous compressions start Newton
        delta[i] = (
            z_static[6 + i]
            + z[6 + i]
            - out_under[0, i]
            - 0.5 * depth * (1.0 - np.cos(2.0 * np.pi * (x0 + offsets[i]) / wavelength))
        )
    delta_prev[:] = delta
    two_pi = 2.0 * np.pi
    for n in range(1, n_steps + 1):
        t = n * dt
        x_v = x0 + speed * t
        for i in range(4):
            x = x_v + offsets[i]
            e = int(x // element_length)
            e = min(max(e, 0), n_elements - 1)
            loc = x - e * element_length
            s = loc / element_length
            first[i] = 2 * e
            shapes[i, 0] = 1.0 - 3.0 * s * s + 2.0 * s * s * s
            shapes[i, 1] = loc * (1.0 - 2.0 * s + s * s)
            shapes[i, 2] = 3.0 * s * s - 2.0 * s * s * s
            shapes[i, 3] = loc * (s * s - s)
            rough[i] = 0.5 * depth * (1.0 - np.cos(two_pi * x / wavelength))
        # Effective loads (Newmark predictor terms).
        for j in range(n_r):
            h[j] = a0 * q[j] + a2 * qd[j] + a3 * qdd[j]
        _band_matvec(rail_mass_band, h, rhs_r)
        for j in range(n_r):
            rhs_r[j] += rail_damping_diag[j] * (a1 * q[j] + a4 * qd[j] + a5 * qdd[j])
        for k in range(10):
            hv[k] = a0 * z[k] + a2 * zd[k] + a3 * zdd[k]
            gv[k] = a1 * z[k] + a4 * zd[k] + a5 * zdd[k]
        for j in range(10):
            s = veh_load[j]
            for k in range(10):
                s += veh_mass[j, k] * hv[k] + veh_damping[j, k] * gv[k]
            rhs_v[j] = s
        for j in range(10):
            s = 0.0
            for k in range(10):
                s += veh_inverse[j, k] * rhs_v[k]
            u_v[j] = s
        _band_solve(unit, inv_d, rhs_r, u_r)
        # Condense onto the four contact compressions.
        for i in range(4):
            w = 0.0
            for k in range(4):
                w += shapes[i, k] * u_r[first[i] + k]
            delta0[i] = z_static[6 + i] + u_v[6 + i] - w - rough[i]
        for i in range(4):
            for j in range(4):
                s = 0.0
                for p in range(4):
                    for r in range(4):
                        s += shapes[i, p] * rail_inverse[first[i] + p, first[j] + r] * shapes[j, r]
                flex[i, j] = s + veh_inverse[6 + i, 6 + j]
        if law == 0:
            for i in range(4):
                for j in range(4):
                    jac[i, j] = flex[i, j]
                jac[i, i] += 1.0 / kh
                force[i] = delta0[i]
            _solve_small(jac, force)
        else:
            for i in range(4):  # start from the compressions extrapolated in time
                guess = 2.0 * delta[i] - delta_prev[i]
                delta_prev[i] = delta[i]
                delta[i] = guess
            converged = False
            for _ in range(max_newton):
                _contact_law(delta, law, kh, g, force, tangent)
                for i in range(4):
                    s = delta[i] - delta0[i]
                    for j in range(4):
                        s += flex[i, j] * force[j]
                        jac[i, j] = flex[i, j] * tangent[j]
                    jac[i, i] += 1.0
                    step[i] = -s
                _solve_small(jac, step)
                worst = 0.0
                for i in range(4):
                    delta[i] += step[i]
                    worst = max(worst, abs(step[i]))
                if worst <= tol:
                    converged = True
                    break
            if not converged:
                return n
            _contact_law(delta, law, kh, g, force, tangent)
        # Correct the rail with the contact forces: q = u + A⁻¹ Nᵀ P, over the window
        # where the rows of A⁻¹ are not negligible.
        for j in range(n_r):
            q_new[j] = u_r[j]
        for i in range(4):
            lo = max(first[i] - window, 0)
            hi = min(first[i] + 4 + window, n_r)
            for k in range(4):
                c = shapes[i, k] * force[i]
                row = rail_inverse[first[i] + k]
                for j in range(lo, hi):
                    q_new[j] += c * row[j]
        for j in range(n_r):
            acc = a0 * (q_new[j] - q[j]) - a2 * qd[j] - a3 * qdd[j]
            qd[j] += a6 * qdd[j] + a7 * acc
            qdd[j] = acc
            q[j] = q_new[j]
        for j in range(10):
            s = u_v[j]
            for i in range(4):
                s -= veh_inverse[j, 6 + i] * force[i]
            acc = a0 * (s - z[j]) - a2 * zd[j] - a3 * zdd[j]
            zd[j] += a6 * zdd[j] + a7 * acc
            zdd[j] = acc
            z[j] = s
        finite = True
        for i in range(4):
            w = 0.0
            for k in range(4):
                w += shapes[i, k] * q[first[i] + k]
            out_under[n, i] = w
            out_force[n, i] = force[i]
            out_wheel[n, i] = z_static[6 + i] + z[6 + i]
            if not np.isfinite(force[i]) or not np.isfinite(w):
                finite = False
        out_mid[n] = q[mid]
        out_acc[n] = zdd[0]
        if not finite:
            return n
    return 0


@nb.njit(cache=True)
def influence_half_width(inverse: np.ndarray, tolerance: float = INFLUENCE_TOLERANCE) -> int:
    """DOFs beyond which every row of `A⁻¹` has fallen below `tolerance` of its peak.

    `A = K + a0 M + a1 C` is dominated by `a0 M` (`a0 = 4/Δt²`), so its inverse decays
    away from the diagonal: a load's one-step influence is local, and dropping what lies
    below 1e-17 of a row's peak changes nothing at double precision. Each row is scanned
    from its ends inward, so the cost is the rows' lengths, with no n x n temporaries.
    """
    n = inverse.shape[0]
    width = 0
    for j in range(n):
        row = inverse[j]
        threshold = tolerance * np.abs(row).max()
        for k in range(n - 1, j + width, -1):
            if abs(row[k]) > threshold:
                width = k - j
                break
        for k in range(0, j - width):
            if abs(row[k]) > threshold:
                width = j - k
                break
    return width


def solve_fast(system: TrackSystem, dt: float, n_steps: int) -> History:
    """Integrate the coupled system from static equilibrium over `n_steps` of `dt`."""
    coeffs = newmark_constants(dt).as_array
    n_r = system.n_rail_dof
    effective_rail = (
        system.rail_stiffness + coeffs[0] * system.rail_mass + coeffs[1] * system.rail_damping
    )
    unit, inv_d = ldl_band(lower_band(effective_rail))
    rail_inverse = band_inverse(unit, inv_d)
    effective_vehicle = (
        system.vehicle_stiffness
        + coeffs[0] * system.vehicle_mass
        + coeffs[1] * system.vehicle_damping
    )
    veh_inverse = np.linalg.inv(effective_vehicle)
    y, force = static_equilibrium(system)
    # The vehicle is integrated from its static equilibrium (see solver/reference.py).
    q, z_static = y[:n_r].copy(), y[n_r:].copy()
    vehicle_load = system.vehicle_gravity_n - system.vehicle_stiffness @ z_static
    time = np.arange(n_steps + 1) * dt
    out_mid = np.empty(n_steps + 1)
    out_under = np.empty((n_steps + 1, 4))
    out_force = np.empty((n_steps + 1, 4))
    out_wheel = np.empty((n_steps + 1, 4))
    out_acc = np.empty(n_steps + 1)
    out_mid[0] = q[system.mid_dof]
    out_under[0] = system.rail_under_wheels(q, 0.0)
    out_force[0] = force
    out_wheel[0] = z_static[6:]
    out_acc[0] = 0.0
    failed_at = _time_loop(
        n_steps,
        dt,
        coeffs,
        lower_band(system.rail_mass),
        np.ascontiguousarray(system.rail_damping.diagonal()),
        unit,
        inv_d,
        rail_inverse,
        system.vehicle_mass,
        system.vehicle_damping,
        veh_inverse,
        vehicle_load,
        z_static,
        q,
        np.zeros(n_r),
        np.zeros(n_r),
        np.zeros(10),
        np.zeros(10),
        np.zeros(10),
        system.start_position_m,
        system.speed_m_per_s,
        system.wheel_offsets_m,
        system.mesh.element_length_m,
        system.mesh.n_elements,
        system.depth_m,
        system.wavelength_m,
        LAW_CODES[system.law],
        system.contact_stiffness_n_per_m,
        system.hertz_coefficient,
        system.mid_dof,
        out_mid,
        out_under,
        out_force,
        out_wheel,
        out_acc,
        NEWTON_MAX_ITERATIONS,
        NEWTON_TOLERANCE_M,
        influence_half_width(rail_inverse),
    )
    if failed_at:
        raise DivergenceError(
            f"the solution became non-finite or Newton failed at step {failed_at} "
            f"(t = {failed_at * dt:.5f} s)"
        )
    return History(
        time_s=time,
        vehicle_position_m=system.start_position_m + system.speed_m_per_s * time,
        rail_mid_m=out_mid,
        rail_under_wheel_m=out_under,
        contact_force_n=out_force,
        wheel_disp_m=out_wheel,
        carbody_acc_m_per_s2=out_acc,
    )
