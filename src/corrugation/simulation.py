"""One run: validate, discretise, solve, measure."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from corrugation.model.system import TrackSystem, build_system
from corrugation.scenario import ModelParameters, Scenario, validate_options
from corrugation.solver.discretisation import choose_discretisation
from corrugation.solver.metrics import history_frame, metrics_from_history
from corrugation.solver.newmark import DivergenceError, solve_fast
from corrugation.solver.reference import solve_reference
from corrugation.solver.static import ConvergenceError, static_equilibrium

__all__ = ["MODEL_VERSION", "SimulationError", "SimulationResult", "simulate"]

# Part of every run's content hash (run_id): bump it whenever a change to the physics or
# the discretisation rule changes any result, so that cached runs are not reused.
MODEL_VERSION = "1"

SOLVERS = {"fast": solve_fast, "reference": solve_reference}


class SimulationError(RuntimeError):
    """A run that diverged or whose contact iteration failed; names the scenario."""


@dataclass(frozen=True)
class SimulationResult:
    """`metrics`: MODEL.md's scalar outputs; `history`: a DataFrame when asked for."""

    scenario: Scenario
    metrics: dict
    history: pd.DataFrame | None = None


def static_rail_deflection_m(system: TrackSystem) -> float:
    """Largest `w(x_i)` over the wheels, smooth rail, static, at the start position."""
    system = replace(system, depth_m=0.0)
    y, force = static_equilibrium(system)
    return float(system.rail_under_wheels(y[: system.n_rail_dof], 0.0, force).max())


def simulate(
    scenario: Scenario,
    discretisation: str = "converged",
    contact: str = "linear",
    history: bool = False,
    params: ModelParameters | None = None,
    solver: str = "fast",
) -> SimulationResult:
    """Simulate the half car passing over the corrugated rail of `scenario`.

    Raises `ValueError` for bad input before any work, and `SimulationError` when the
    run diverges.
    """
    params = params or ModelParameters()
    params.validate()
    scenario.validate(params.vehicle)
    validate_options(discretisation, contact)
    if solver not in SOLVERS:
        raise ValueError(f"solver = {solver!r} is unknown; allowed: {', '.join(SOLVERS)}")
    start = time.perf_counter()
    choice = choose_discretisation(
        discretisation,
        scenario.depth_m,
        scenario.wavelength_m,
        scenario.speed_m_per_s,
        params.rail,
        params.supports,
    )
    system = build_system(params, scenario, choice.elements_per_bay, contact)
    dt, n_steps = choice.steps(system.duration_s)
    try:
        result = SOLVERS[solver](system, dt, n_steps)
    except (DivergenceError, ConvergenceError) as error:
        raise SimulationError(f"{scenario} ({discretisation}, {contact}): {error}") from error
    if not result.is_finite():
        raise SimulationError(f"{scenario} ({discretisation}, {contact}): non-finite state")
    static = static_rail_deflection_m(system)
    metrics = metrics_from_history(
        result, system, static, choice.elements_per_bay, time.perf_counter() - start
    )
    if not all(np.isfinite(v) for v in metrics.values()):
        raise SimulationError(f"{scenario} ({discretisation}, {contact}): non-finite metrics")
    return SimulationResult(
        scenario=scenario, metrics=metrics, history=history_frame(result) if history else None
    )
