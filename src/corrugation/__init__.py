"""corrugation: how rail corrugation, axle load and speed drive the track's response.

The public API is `Scenario`, `simulate` and the track's `receptance`; see README.md.
"""

from corrugation._version import __version__
from corrugation.scenario import ModelParameters, Scenario
from corrugation.simulation import (
    MODEL_VERSION,
    SimulationError,
    SimulationResult,
    simulate,
)

__all__ = [
    "MODEL_VERSION",
    "ModelParameters",
    "Scenario",
    "SimulationError",
    "SimulationResult",
    "__version__",
    "receptance",
    "simulate",
]


def __getattr__(name: str):
    # `receptance` imports scipy.optimize, which a shard job (it only simulates) never
    # needs: loaded on first use.
    if name == "receptance":
        from corrugation.solver.receptance import receptance

        return receptance
    raise AttributeError(f"module 'corrugation' has no attribute {name!r}")
