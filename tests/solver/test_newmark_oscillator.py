"""Newmark average acceleration on an undamped oscillator: its exact period elongation."""

import numpy as np
import pytest

from corrugation.solver.reference import newmark_linear


@pytest.mark.parametrize("omega_dt", [0.05, 0.3, 1.0, 2.5])
def test_period_elongation_is_the_closed_form(omega_dt):
    omega = 2 * np.pi * 3.0
    dt = omega_dt / omega
    y = newmark_linear(1.0, 0.0, omega**2, lambda t: np.zeros(1), 1.0, 0.0, dt, 400)[:, 0]
    # The discrete solution is a pure sinusoid of frequency ω̄, so every three consecutive
    # samples obey y[n+1] + y[n-1] = 2 cos(ω̄Δt) y[n]; least squares over the run.
    cos_wdt = np.dot(y[2:] + y[:-2], y[1:-1]) / (2 * np.dot(y[1:-1], y[1:-1]))
    omega_bar = np.arccos(cos_wdt) / dt
    elongation = omega / omega_bar
    expected = omega_dt / (2 * np.arctan(omega_dt / 2))
    assert elongation == pytest.approx(expected, abs=1e-6)
    assert np.abs(y).max() == pytest.approx(1.0, rel=1e-12)  # no numerical damping
