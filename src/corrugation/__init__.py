"""corrugation: how rail corrugation, axle load and speed drive the track's response.

The public API is `Scenario` and `simulate`; see README.md.
"""

from importlib.metadata import PackageNotFoundError, version

from corrugation.scenario import ModelParameters, Scenario
from corrugation.simulation import MODEL_VERSION, SimulationError, SimulationResult, simulate

try:
    __version__ = version("corrugation")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

__all__ = [
    "MODEL_VERSION",
    "ModelParameters",
    "Scenario",
    "SimulationError",
    "SimulationResult",
    "__version__",
    "simulate",
]
