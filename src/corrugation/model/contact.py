"""Wheel-rail contact: the paper's linearised Hertz spring (eq. 9) or full Hertz."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from corrugation.jit import njit

__all__ = [
    "CONTACT_LAWS",
    "LAW_CODES",
    "ContactParameters",
    "contact_force",
    "contact_force_into",
    "contact_force_in_series",
    "linearised_stiffness",
]

CONTACT_LAWS = ("linear", "hertz")
LAW_CODES = {"linear": 0, "hertz": 1}  # the laws' numbers in compiled code


@dataclass(frozen=True)
class ContactParameters:
    """Contact law and its constants (per wheel, not halved).

    `linear_stiffness_n_per_m = None` linearises Hertz at the static wheel load:
    `K_H = 1.5 P_0^(1/3) / G`.
    """

    hertz_coefficient_m_per_n23: float = 5.18e-8
    linear_stiffness_n_per_m: float | None = None


def linearised_stiffness(contact: ContactParameters, static_wheel_load_n: float) -> float:
    """`K_H` of the linear law: the given value, or Hertz's tangent at `P_0`."""
    if contact.linear_stiffness_n_per_m is not None:
        return float(contact.linear_stiffness_n_per_m)
    return 1.5 * static_wheel_load_n ** (1.0 / 3.0) / contact.hertz_coefficient_m_per_n23


def contact_force(
    compression_m: np.ndarray, law: str, stiffness: float, hertz_coefficient: float
) -> tuple[np.ndarray, np.ndarray]:
    """Contact force `P(δ)` (positive in compression) and its tangent `dP/dδ`.

    linear: `P = K_H δ` (tension allowed and reported); hertz: `P = (max(δ,0)/G)^(3/2)`.
    """
    delta = np.asarray(compression_m, dtype=float)
    if law == "linear":
        return stiffness * delta, np.full_like(delta, stiffness)
    positive = np.maximum(delta, 0.0)
    root = np.sqrt(positive / hertz_coefficient)
    return root**3, 1.5 * root / hertz_coefficient


def contact_force_in_series(
    approach_m: np.ndarray,
    law: str,
    stiffness: float,
    hertz_coefficient: float,
    flexibility_m_per_n: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Contact force and its tangent `dP/ds` when a flexibility `g` (m/N, per wheel)
    acts in series with the contact: `P = P(δ)` with `δ = s - g P`, `s` the approach
    of wheel and (interpolated) rail. With `g = 0` it is `contact_force(s)`.

    The Timoshenko rail's shear kink under the wheel is such a flexibility
    (`model/rail.shear_kink_flexibility`). Hertz: `δ + g P(δ) = s` by Newton's method,
    monotone from `δ = s` (the left side is increasing and convex).
    """
    s = np.asarray(approach_m, dtype=float)
    g = np.asarray(flexibility_m_per_n, dtype=float)
    if not g.any():
        return contact_force(s, law, stiffness, hertz_coefficient)
    if law == "linear":
        effective = stiffness / (1.0 + stiffness * g)
        return effective * s, effective
    delta = s.copy()
    for _ in range(100):
        force, tangent = contact_force(delta, law, stiffness, hertz_coefficient)
        step = (delta + g * force - s) / (1.0 + g * tangent)
        delta -= step
        if np.all(np.abs(step) <= 1e-18 + 1e-15 * np.abs(s)):
            break
    force, tangent = contact_force(delta, law, stiffness, hertz_coefficient)
    return force, tangent / (1.0 + g * tangent)


@njit
def contact_force_into(delta, law, kh, g, force, tangent):
    """`contact_force` for compiled callers: forces and tangents into `force`, `tangent`;
    `law` is `LAW_CODES[name]`."""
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
