"""The `corrugation` command: one simulation from the shell."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from corrugation import __version__
from corrugation.model.contact import CONTACT_LAWS
from corrugation.scenario import DEFAULT_CONTACT, DISCRETISATIONS, MAX_SPEED_KMH, Scenario
from corrugation.solver.discretisation import DEFAULT_BUDGET

__all__ = ["main"]

UNITS = {
    "rail_disp_max_mm": "mm",
    "rail_disp_mid_max_mm": "mm",
    "static_rail_disp_mm": "mm",
    "contact_force_max_kN": "kN",
    "contact_force_min_kN": "kN",
    "dynamic_factor": "-",
    "contact_loss": "",
    "wheel_disp_max_mm": "mm",
    "carbody_acc_max_ms2": "m/s²",
    "dt_s": "s",
    "elements_per_bay": "",
    "n_steps": "",
    "wall_s": "s",
}


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="corrugation",
        description="Vehicle-track dynamics over corrugated rail (a half car on a "
        "discretely supported Euler-Bernoulli rail, docs/model.md).",
    )
    parser.add_argument("--version", action="version", version=f"corrugation {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    sim = sub.add_parser(
        "simulate",
        help="run one simulation and print its metrics",
        description="Run one simulation and print its metrics. Default study ranges: depth "
        "0.05-1.0 mm, wavelength 0.05-1.0 m, axle load 10-22 t, speed 50-200 km/h.",
    )
    sim.add_argument(
        "--depth-mm",
        type=float,
        required=True,
        help="corrugation depth, peak to trough, mm (>= 0; 0 is a smooth rail)",
    )
    sim.add_argument(
        "--wavelength-m", type=float, required=True, help="corrugation wavelength, m (> 0)"
    )
    sim.add_argument(
        "--axle-load-t",
        type=float,
        default=14.875,
        help="axle load, tonnes (> 2.5 t; default 14.875, the paper's car)",
    )
    sim.add_argument(
        "--speed-kmh",
        type=float,
        required=True,
        help=f"train speed, km/h (0 < v <= {MAX_SPEED_KMH:g})",
    )
    sim.add_argument(
        "--discretisation",
        default="converged",
        choices=DISCRETISATIONS,
        help="time step and mesh: 'converged' (default) or the paper's",
    )
    sim.add_argument(
        "--contact",
        default=DEFAULT_CONTACT,
        choices=CONTACT_LAWS,
        help=f"contact law: 'linear' (the paper's) or 'hertz' (default {DEFAULT_CONTACT})",
    )
    sim.add_argument("--json", action="store_true", help="print one JSON object of metrics")
    sim.add_argument(
        "--history",
        metavar="FILE.parquet",
        help="also write the time histories to this Parquet file",
    )
    sim.add_argument(
        "--max-steps",
        type=float,
        default=DEFAULT_BUDGET["max_steps"],
        help=f"refuse a run of more time steps (default {DEFAULT_BUDGET['max_steps']:g})",
    )
    sim.add_argument(
        "--max-memory-mb",
        type=float,
        default=DEFAULT_BUDGET["max_memory_mb"],
        help="refuse a run needing more working memory, MiB (default "
        f"{DEFAULT_BUDGET['max_memory_mb']:g})",
    )
    return parser


def _history_problem(path: str) -> str | None:
    """Why the history cannot be written to `path`, checked before the run."""
    target = Path(path)
    if target.is_dir():
        return f"--history {path} is a directory; give a file name"
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        return f"--history {path}: folder {folder} does not exist"
    if target.exists() and not os.access(target, os.W_OK):
        return f"--history {path} is not writable"
    if not target.exists() and not os.access(folder, os.W_OK | os.X_OK):
        return f"--history {path}: folder {folder} is not writable"
    return None


def _table(metrics: dict) -> str:
    width = max(len(k) for k in metrics)
    lines = []
    for name, value in metrics.items():
        shown = f"{value:.6g}" if isinstance(value, float) else str(value)
        lines.append(f"{name:<{width}}  {shown:>12}  {UNITS.get(name, '')}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.history is not None:
        problem = _history_problem(args.history)
        if problem is not None:
            print(f"corrugation: error: {problem}", file=sys.stderr)
            return 2
    from corrugation.simulation import SimulationError, simulate  # numba loads only here

    scenario = Scenario(
        depth_mm=args.depth_mm,
        wavelength_m=args.wavelength_m,
        axle_load_t=args.axle_load_t,
        speed_kmh=args.speed_kmh,
    )
    try:
        result = simulate(
            scenario,
            discretisation=args.discretisation,
            contact=args.contact,
            history=args.history is not None,
            budget={"max_steps": args.max_steps, "max_memory_mb": args.max_memory_mb},
        )
    except ValueError as error:
        print(f"corrugation: error: {error}", file=sys.stderr)
        return 2
    except SimulationError as error:
        print(f"corrugation: simulation failed: {error}", file=sys.stderr)
        return 1
    if args.history:
        result.history.to_parquet(args.history, index=False)
    if args.json:
        print(json.dumps(result.metrics))
    else:
        print(_table(result.metrics))
    return 0


if __name__ == "__main__":
    sys.exit(main())
