"""The study's parameter space, as SALib sees it.

SALib samples and analyses in the unit hypercube (`unit_problem`); `from_unit` maps
those samples to the parameters' own units and distributions, and `to_unit` maps them
back (for Morris, whose elementary effects are taken in the sampled space).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["DISTRIBUTIONS", "from_unit", "parameter_names", "to_unit", "unit_problem"]

DISTRIBUTIONS = ("uniform", "loguniform")


def parameter_names(parameters: dict) -> list[str]:
    """The varied parameters in config order."""
    return list(parameters)


def unit_problem(parameters: dict) -> dict:
    """SALib problem over [0, 1] for each varied parameter."""
    names = parameter_names(parameters)
    return {"num_vars": len(names), "names": names, "bounds": [[0.0, 1.0]] * len(names)}


def from_unit(unit: np.ndarray, parameters: dict) -> pd.DataFrame:
    """Map unit-cube samples (rows) to parameter values by each parameter's distribution."""
    out = {}
    for j, (name, spec) in enumerate(parameters.items()):
        lo, hi, dist = float(spec["min"]), float(spec["max"]), spec.get("distribution", "uniform")
        u = unit[:, j]
        if dist == "uniform":
            out[name] = lo + u * (hi - lo)
        elif dist == "loguniform":
            out[name] = np.exp(np.log(lo) + u * (np.log(hi) - np.log(lo)))
        else:
            raise ValueError(
                f"parameters.{name}.distribution = {dist!r}; allowed: {', '.join(DISTRIBUTIONS)}"
            )
    return pd.DataFrame(out)


def to_unit(frame: pd.DataFrame, parameters: dict) -> np.ndarray:
    """The inverse of `from_unit`: parameter columns back to the unit cube."""
    cols = []
    for name, spec in parameters.items():
        lo, hi, dist = float(spec["min"]), float(spec["max"]), spec.get("distribution", "uniform")
        x = frame[name].to_numpy(dtype=float)
        if dist == "loguniform":
            cols.append((np.log(x) - np.log(lo)) / (np.log(hi) - np.log(lo)))
        else:
            cols.append((x - lo) / (hi - lo))
    return np.column_stack(cols)
