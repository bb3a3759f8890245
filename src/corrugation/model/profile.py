"""The corrugation profile on the rail head."""

from __future__ import annotations

import numpy as np

from corrugation.jit import njit

__all__ = ["corrugation_dip", "dip_at"]


def corrugation_dip(x_m, depth_m: float, wavelength_m: float):
    """Sinusoidal dip `r(x) = (d/2)(1 - cos(2πx/λ))`, positive downward
    (docs/model.md, "Wheel–rail contact and corrugation")."""
    return 0.5 * depth_m * (1.0 - np.cos(2.0 * np.pi * np.asarray(x_m) / wavelength_m))


@njit
def dip_at(x_m, depth_m, wavelength_m):
    """`r(x)` at one point, for the fast solver's kernel (same formula)."""
    return 0.5 * depth_m * (1.0 - np.cos(2.0 * np.pi * x_m / wavelength_m))
