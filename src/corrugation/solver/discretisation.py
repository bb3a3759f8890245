"""Choosing the time step and the mesh: the `paper` and `converged` discretisations.

The `converged` rule (docs/model.md, "Time integration") resolves the highest frequency the
run is driven at,

    f_max = max(v/λ if d > 0, v/a, F_SYSTEM_HZ)

with STEPS_PER_PERIOD steps per period, and a mesh whose element length is at most
1/ELEMENTS_PER_BENDING_WAVE of the free rail's bending wavelength at `f_max`
(`λ_b = 2π (EI / (m̄ ω²))^(1/4)`), with at least MIN_ELEMENTS_PER_BAY per bay.

`v/a` is the sleeper-passing frequency; F_SYSTEM_HZ covers the system's own response
(the wheel-on-track resonance near 80 Hz) for a smooth rail or long wavelengths. The
constants were found by halving Δt and the element length at the 16 corners of the
default design space (tests/solver/test_convergence.py proves it; the worst cases
are quoted in one place, docs/model.md, "Choices the specification leaves to the
code"). Two elements per bay instead of one matter because a wheel crossing element
boundaries excites the rail at `v/l`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from corrugation.model.rail import RailParameters

__all__ = ["DEFAULT_BUDGET", "Discretisation", "choose_discretisation", "run_size"]

STEPS_PER_PERIOD = 40
ELEMENTS_PER_BENDING_WAVE = 8
MIN_ELEMENTS_PER_BAY = 2
F_SYSTEM_HZ = 100.0
PAPER_DT_S = 0.005
FLOATS_PER_STEP = 26  # peak working memory per time step, see `run_size`
# The most one run may cost unless the caller says otherwise: `simulate(budget=...)`,
# `corrugation simulate --max-steps/--max-memory-mb`, and a study's `budget` (its
# schema, workflow/schemas/config.schema.yaml, has the same defaults).
DEFAULT_BUDGET = {"max_steps": 200_000, "max_memory_mb": 2000.0}


@dataclass(frozen=True)
class Discretisation:
    """A target time step (s) and a number of elements per sleeper bay."""

    dt_target_s: float
    elements_per_bay: int

    def steps(self, duration_s: float) -> tuple[float, int]:
        """The step actually used and the step count: the target, shortened so that a
        whole number of steps ends the run exactly when the front wheel arrives."""
        n_steps = max(1, math.ceil(duration_s / self.dt_target_s - 1e-9))
        return duration_s / n_steps, n_steps


def highest_frequency_hz(
    depth_m: float, wavelength_m: float, speed_m_per_s: float, rail: RailParameters
) -> float:
    excitation = speed_m_per_s / wavelength_m if depth_m > 0 else 0.0
    return max(excitation, speed_m_per_s / rail.sleeper_spacing_m, F_SYSTEM_HZ)


def bending_wavelength_m(frequency_hz: float, rail: RailParameters) -> float:
    omega = 2.0 * math.pi * frequency_hz
    return (
        2.0
        * math.pi
        * (rail.bending_stiffness_n_m2 / (rail.mass_per_length_kg_per_m * omega**2)) ** 0.25
    )


def choose_discretisation(
    name: str, depth_m: float, wavelength_m: float, speed_m_per_s: float, rail: RailParameters
) -> Discretisation:
    """The discretisation `name` ('paper' or 'converged') for one run."""
    if isinstance(name, Discretisation):  # an explicit step and mesh (the Δt sweep)
        return name
    if name == "paper":
        return Discretisation(PAPER_DT_S, 1)
    f_max = highest_frequency_hz(depth_m, wavelength_m, speed_m_per_s, rail)
    per_bay = (
        rail.sleeper_spacing_m * ELEMENTS_PER_BENDING_WAVE / bending_wavelength_m(f_max, rail)
    )
    return Discretisation(
        dt_target_s=1.0 / (STEPS_PER_PERIOD * f_max),
        elements_per_bay=max(MIN_ELEMENTS_PER_BAY, math.ceil(per_bay - 1e-9)),
    )


def run_size(
    name: str,
    depth_m: float,
    wavelength_m: float,
    speed_m_per_s: float,
    rail: RailParameters,
    travel_m: float,
) -> dict[str, int | float]:
    """Steps, DOF and the solver's working memory for one run, without running it.

    The fast solver holds the dense inverse of the rail's effective matrix (n_dof² floats)
    and 15 history channels per step; the metrics and the history frame add temporaries
    of the same length, so the peak is ~24 floats per step. Measured peak resident memory
    (`ru_maxrss` less that before the run) at 259,200 steps × 322 DOF: 48 MiB, and at
    270,000 steps × 3,042 DOF: 107 MiB; this estimate (26 floats per step) gives 52 and
    124 MiB, an upper bound (16 per step gave 32 MiB, 1.5× low, at the long run).
    """
    choice = choose_discretisation(name, depth_m, wavelength_m, speed_m_per_s, rail)
    _, n_steps = choice.steps(travel_m / speed_m_per_s)
    n_dof = 2 * (rail.n_bays * choice.elements_per_bay + 1)
    return {
        "n_steps": n_steps,
        "elements_per_bay": choice.elements_per_bay,
        "n_dof": n_dof,
        "memory_bytes": 8 * (n_dof**2 + FLOATS_PER_STEP * (n_steps + 1)),
    }
