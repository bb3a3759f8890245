"""Harmonic steady state: time-domain contact forces against frequency-domain receptances.

A vehicle creeping over sinusoidal roughness (the wheels move a few centimetres) is in
steady state at `f = v/λ`. With unit complex roughness `r̂_i` under wheel i, the contact
forces solve `(α_C I + α_W + α_R) P̂ = -r̂`, where `α_R` is the rail receptance matrix
between the wheel positions, from the same FE matrices (`N (K - ω²M + iωC)⁻¹ Nᵀ`), `α_W`
the vehicle's receptance at the wheels and `α_C = 1/K_H` - the matrix form of
`F = r / |α_R + α_W + α_C|` for four wheels coupled through the rail.
"""

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from corrugation import ModelParameters, Scenario
from corrugation.model.system import build_system
from corrugation.solver.newmark import solve_fast

SPEED_M_PER_S = 0.05
DEPTH_MM = 0.01


def frequency_domain_forces(system, frequency_hz, x_wheels):
    omega = 2 * np.pi * frequency_hz
    n_r = system.n_rail_dof
    dyn_rail = (
        system.track_stiffness - omega**2 * system.track_mass + 1j * omega * system.track_damping
    ).tocsc()
    b = system.contact_matrix(x_wheels).toarray()
    n_mat = -b[:n_r].T  # rows N_i
    alpha_r = n_mat @ spla.spsolve(dyn_rail, n_mat.T.astype(complex))
    dyn_veh = (
        system.vehicle_stiffness
        - omega**2 * system.vehicle_mass
        + 1j * omega * system.vehicle_damping
    )
    alpha_w = np.linalg.inv(dyn_veh)[6:, 6:]
    alpha_c = np.eye(4) / system.contact_stiffness_n_per_m
    # r_i(t) = d/2 - d/2 cos(ω t + φ_i): complex amplitude -d/2 e^{iφ_i}.
    phase = 2 * np.pi * x_wheels / system.wavelength_m
    r_hat = -0.5 * system.depth_m * np.exp(1j * phase)
    return np.linalg.solve(alpha_c + alpha_w + alpha_r, -r_hat)


def time_domain_amplitudes(history, frequency_hz, start_s):
    t = history.time_s
    keep = t >= start_s
    tt = t[keep] - t[keep].mean()
    omega = 2 * np.pi * frequency_hz
    # Slow vehicle modes (< 4 Hz) appear as a smooth drift: a cubic absorbs it.
    basis = np.column_stack([np.cos(omega * tt), np.sin(omega * tt)] + [tt**k for k in range(4)])
    coef, *_ = np.linalg.lstsq(basis, history.contact_force_n[keep], rcond=None)
    return np.hypot(coef[0], coef[1])


@pytest.mark.parametrize("frequency_hz", [20.0, 45.0, 80.0, 160.0])
def test_contact_force_amplitude_matches_receptance_prediction(frequency_hz):
    scenario = Scenario(DEPTH_MM, SPEED_M_PER_S / frequency_hz, 14.875, SPEED_M_PER_S * 3.6)
    system = build_system(ModelParameters(), scenario, 2, "linear")
    dt = 1.0 / (100 * frequency_hz)
    duration = 1.2
    history = solve_fast(system, dt, int(duration / dt))
    measured = time_domain_amplitudes(history, frequency_hz, start_s=0.6)
    x_mid = system.wheel_positions(0.9)
    predicted = np.abs(frequency_domain_forces(system, frequency_hz, x_mid))
    np.testing.assert_allclose(measured, predicted, rtol=0.05)


def test_frequencies_span_the_wheel_on_track_resonance():
    scenario = Scenario(DEPTH_MM, 0.01, 14.875, SPEED_M_PER_S * 3.6)
    system = build_system(ModelParameters(), scenario, 2, "linear")
    x = system.wheel_positions(0.0)
    freqs = np.linspace(10, 100, 91)
    amp = [np.abs(frequency_domain_forces(system, f, x))[0] for f in freqs]
    # Roughness-driven force grows with frequency overall; the wheel-on-track (P2)
    # resonance is the local maximum below 100 Hz, followed by an anti-resonance dip.
    peak = freqs[int(np.argmax(amp))]
    assert 20.0 < peak < 80.0  # the tested frequencies lie on both sides of it
    assert amp[int(np.argmin(np.abs(freqs - 80.0)))] < amp[int(np.argmax(amp))]
