"""The converged rule's step count, measured: halving Δt and the element length for
candidate steps per period, with and without the extremes refined between samples.

    python benchmarks/converged_rule.py [--steps 40 30 24 20 16 12] [--out DIR]
    python benchmarks/converged_rule.py --rule [--between 417 556]
    python benchmarks/converged_rule.py --timing

For every candidate `N` steps per period of `f_max` (the mesh as today's rule), each
run of tests/solver/test_convergence.py (16 corners x linear/Hertz) and of
tests/solver/test_track_convergence.py (the 8 corners at 200 km/h x Timoshenko /
two-layer, linear) is integrated at the candidate step and again at half the step on
twice the elements; the extremes' change is measured in tolerances by the tests' own
`change_in_tolerances` (< 1 passes; < IMPACT_TOLERANCE for a Hertz run that loses
contact), from the same histories with the sampled extremes and with the refined ones
(`solver.metrics.refined_max`). Also measured: the halving change of the kernel's
running maxima (rail-seat load, ballast load, bending moment: `solver/loads.track_peaks`,
sampled, not in the tests' EXTREMES) relative to their value, and each extreme's change
against today's rule (`converged_v1`: 40 steps, sampled) in the same tolerances.

Writes DIR/converged_rule.md (the summary table and the worst corner of each group)
and DIR/converged_rule.json (every run's changes). `--rule` halves the chosen rule
(`converged`) itself at the same corners and between them (417, 556 and 833 Hz) and
compares it with `converged_v1` (DIR/rule.md; DIR/rule_between.md with `--between`);
`--timing` times `simulate` under both rules, taking turns (DIR/timing.md). Runs one
after another on one core.
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time
from pathlib import Path

from corrugation import ModelParameters, Scenario
from corrugation.model.system import build_system
from corrugation.simulation import static_rail_deflection_m
from corrugation.solver.discretisation import (
    V1_STEPS_PER_PERIOD,
    Discretisation,
    choose_discretisation,
)
from corrugation.solver.metrics import metrics_from_history
from corrugation.solver.newmark import solve_fast

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "solver"))
from test_convergence import EXTREMES, IMPACT_TOLERANCE, change_in_tolerances  # noqa: E402

PEAKS = ("rail_seat_load_max_kN", "ballast_load_max_kN", "rail_bending_moment_max_kNm")
OPTIONS = {
    "default": {},
    "timoshenko": {"rail": {"theory": "timoshenko"}},
    "two_layer": {"supports": {"model": "two_layer"}},
}
DEFAULT_CORNERS = list(itertools.product([0.05, 1.0], [0.05, 1.0], [10.0, 22.0], [50.0, 200.0]))
TRACK_CORNERS = list(itertools.product([0.05, 1.0], [0.05, 1.0], [10.0, 22.0], [200.0]))
CASES = [("default", law, c) for law in ("linear", "hertz") for c in DEFAULT_CORNERS] + [
    (option, "linear", c) for option in ("timoshenko", "two_layer") for c in TRACK_CORNERS
]


def runs(option, law, corner, steps_per_period):
    """Metrics (sampled, refined) at `steps_per_period` and at half its step on twice the
    mesh, and the coarse run's step count."""
    params = ModelParameters.from_dict(OPTIONS[option])
    scenario = Scenario(*corner)
    v1 = choose_discretisation(
        "converged_v1",
        scenario.depth_m,
        scenario.wavelength_m,
        scenario.speed_m_per_s,
        params.rail,
        params.supports,
    )
    out = []
    for refine in (1, 2):
        per_bay = v1.elements_per_bay * refine
        system = build_system(params, scenario, per_bay, law)
        target = v1.dt_target_s * V1_STEPS_PER_PERIOD / steps_per_period
        dt, n_steps = Discretisation(target, v1.elements_per_bay).steps(system.duration_s)
        history = solve_fast(system, dt / refine, n_steps * refine)
        static = static_rail_deflection_m(system)
        out.append(
            {
                name: metrics_from_history(history, system, static, per_bay, 0.0, refine=flag)
                for name, flag in (("sampled", False), ("refined", True))
            }
        )
        out[-1]["n_steps"] = n_steps * refine
    return out


def peak_changes(coarse, fine):
    return {name: abs(coarse[name] - fine[name]) / (0.01 * abs(fine[name])) for name in PEAKS}


def measure(steps_list):
    rows = []
    for option, law, corner in CASES:
        start = time.process_time()
        by_n = {n: runs(option, law, corner, n) for n in steps_list}
        static_kn = corner[2] * 9.81 / 2
        reference = by_n.get(V1_STEPS_PER_PERIOD)
        for n, (coarse, fine) in by_n.items():
            row = {"option": option, "law": law, "corner": corner, "steps_per_period": n}
            row["n_steps"] = coarse["n_steps"]
            row["contact_loss"] = bool(fine["refined"]["contact_loss"])
            for kind in ("sampled", "refined"):
                row[kind] = change_in_tolerances(coarse[kind], fine[kind], static_kn)
                if reference is not None:
                    # against today's rule (v1: 40 steps, sampled), in the same tolerances
                    row[kind + "_vs_v1"] = change_in_tolerances(
                        coarse[kind], reference[0]["sampled"], static_kn
                    )
                    # against the finest run: today's mesh and step halved, refined
                    row[kind + "_vs_finest"] = change_in_tolerances(
                        coarse[kind], reference[1]["refined"], static_kn
                    )
            row["peaks"] = peak_changes(coarse["sampled"], fine["sampled"])
            rows.append(row)
        print(
            f"{option:<11}{law:<7}{corner}  {time.process_time() - start:6.2f} s CPU",
            file=sys.stderr,
            flush=True,
        )
    return rows


def group(row):
    if row["option"] != "default":
        return row["option"]
    if row["law"] == "hertz":
        return "hertz, contact loss" if row["contact_loss"] else "hertz"
    return "linear"


def bound(row):
    return IMPACT_TOLERANCE if row["law"] == "hertz" and row["contact_loss"] else 1.0


def worst(rows, key):
    """(value, metric, row) of the largest change under `key` among `rows`."""
    best = (-1.0, "", None)
    for row in rows:
        for name, value in row.get(key, {}).items():
            if value > best[0]:
                best = (value, name, row)
    return best


def describe(row):
    d, lam, axle, v = row["corner"]
    return f"{d:g} mm, λ {lam:g} m, {axle:g} t, {v:g} km/h"


def table(rows, steps_list):
    groups = ["linear", "hertz", "hertz, contact loss", "timoshenko", "two_layer"]
    lines = [
        "Halving change of the extremes in tolerances (tests/solver/test_convergence.py's "
        "measure; bound 1, or "
        f"{IMPACT_TOLERANCE:g} for Hertz runs with contact loss): the worst over each group "
        "of corners, sampled / refined extremes.",
        "",
        "| steps/period | "
        + " | ".join(groups)
        + " | all pass (sampled / refined) | track peaks' halving (% of value) "
        "| refined vs v1 (tol.) | refined vs finest (tol.) | steps, hardest corner |",
        "|---" * (len(groups) + 6) + "|",
    ]
    for n in steps_list:
        mine = [r for r in rows if r["steps_per_period"] == n]
        cells = []
        for g in groups:
            members = [r for r in mine if group(r) == g]
            if not members:
                cells.append("–")
                continue
            cells.append(
                f"{worst(members, 'sampled')[0]:.2f} / {worst(members, 'refined')[0]:.2f}"
            )
        passes = [
            all(max(r[kind].values()) < bound(r) for r in mine) for kind in ("sampled", "refined")
        ]
        peak = worst(mine, "peaks")
        vs_v1 = worst(mine, "refined_vs_v1")
        vs_finest = worst(mine, "refined_vs_finest")
        hardest = max(r["n_steps"] for r in mine)
        lines.append(
            f"| {n} | "
            + " | ".join(cells)
            + f" | {'yes' if passes[0] else 'no'} / {'yes' if passes[1] else 'no'} "
            f"| {peak[0]:.2f} ({peak[1]}) "
            f"| {vs_v1[0]:.2f} ({vs_v1[1]}) | {vs_finest[0]:.2f} ({vs_finest[1]}) "
            f"| {hardest:,} |"
        )
    lines += ["", "The worst corner of each group, refined extremes:", ""]
    lines += [
        "| steps/period | group | change (tol.) | metric | corner |",
        "|---|---|---|---|---|",
    ]
    for n in steps_list:
        mine = [r for r in rows if r["steps_per_period"] == n]
        for g in groups:
            members = [r for r in mine if group(r) == g]
            if members:
                value, name, row = worst(members, "refined")
                lines.append(f"| {n} | {g} | {value:.2f} | {name} | {describe(row)} |")
    return "\n".join(lines) + "\n"


# Between the corners: the excitation at 417 Hz (λ 0.05 m at 75 km/h, 0.1 m at 150 km/h),
# 556 Hz (λ 0.05 m at 100 km/h, 0.1 m at 200 km/h) and 833 Hz (λ 0.05 m at 150 km/h),
# where the rule's steps per period grow with f_max.
BETWEEN = [(0.05, 75.0), (0.1, 150.0), (0.05, 100.0), (0.1, 200.0), (0.05, 150.0)]
BETWEEN_CASES = [
    (option, law, (d, lam, axle, v))
    for option, laws in (
        ("default", ("linear", "hertz")),
        ("timoshenko", ("linear",)),
        ("two_layer", ("linear",)),
    )
    for law in laws
    for d, axle, (lam, v) in itertools.product([0.05, 1.0], [10.0, 22.0], BETWEEN)
]


def rule_run(option, law, corner, name, halve):
    params = ModelParameters.from_dict(OPTIONS[option])
    scenario = Scenario(*corner)
    choice = choose_discretisation(
        name,
        scenario.depth_m,
        scenario.wavelength_m,
        scenario.speed_m_per_s,
        params.rail,
        params.supports,
    )
    per_bay = choice.elements_per_bay * halve
    system = build_system(params, scenario, per_bay, law)
    dt, n_steps = choice.steps(system.duration_s)
    history = solve_fast(system, dt / halve, n_steps * halve)
    static = static_rail_deflection_m(system)
    metrics = metrics_from_history(history, system, static, per_bay, 0.0)
    return metrics, n_steps


def verify_rule(cases):
    """The `converged` rule's own halving change at the corners and between them, its
    step count against `converged_v1`'s, and its extremes' change against v1's."""
    lines = [
        "The chosen rule (`converged`), halved, in tolerances (bound 1; "
        f"{IMPACT_TOLERANCE:g} for Hertz runs with contact loss), and against `converged_v1`:",
        "",
        "| option | law | corner | steps (v1) | halving change | metric | vs v1 | "
        "track peaks' halving (%) | contact loss |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for option, law, corner in cases:
        coarse, n_steps = rule_run(option, law, corner, "converged", 1)
        fine, _ = rule_run(option, law, corner, "converged", 2)
        v1, n_v1 = rule_run(option, law, corner, "converged_v1", 1)
        static_kn = corner[2] * 9.81 / 2
        change = change_in_tolerances(coarse, fine, static_kn)
        name = max(change, key=change.get)
        vs_v1 = max(change_in_tolerances(coarse, v1, static_kn).values())
        peaks = max(peak_changes(coarse, fine).values())
        flag = "yes" if fine["contact_loss"] else ""
        row = {"option": option, "law": law, "corner": corner}
        lines.append(
            f"| {option} | {law} | {describe(row)} | {n_steps:,} ({n_v1:,}) | "
            f"{change[name]:.2f} | {name} | {vs_v1:.2f} | {peaks:.2f} | {flag} |"
        )
        print(lines[-1], file=sys.stderr, flush=True)
    return "\n".join(lines) + "\n"


TIMED = {
    "canonical (0.5 mm, λ 0.2 m, 14 t, 100 km/h)": Scenario(0.5, 0.2, 14.0, 100.0),
    "λ 0.05 m at 50 km/h (1 mm, 14 t)": Scenario(1.0, 0.05, 14.0, 50.0),
    "hardest corner (1 mm, λ 0.05 m, 14 t, 200 km/h)": Scenario(1.0, 0.05, 14.0, 200.0),
}


def timing(repeats=5):
    """`simulate`'s CPU time under `converged` and `converged_v1`, taking turns."""
    from corrugation import simulate

    lines = [
        f"`simulate`, linear, CPU time, best of {repeats} taking turns, one process:",
        "",
        "| case | steps v1 → new | v1 [ms] | new [ms] | ratio |",
        "|---|---|---|---|---|",
    ]
    for label, scenario in TIMED.items():
        best, steps = {}, {}
        for _ in range(repeats + 1):  # the first turn loads the kernels
            for name in ("converged_v1", "converged"):
                start = time.process_time()
                metrics = simulate(scenario, discretisation=name).metrics
                cpu = time.process_time() - start
                best[name] = min(best.get(name, cpu), cpu) if name in steps else float("inf")
                steps[name] = metrics["n_steps"]
        v1, new = best["converged_v1"], best["converged"]
        lines.append(
            f"| {label} | {steps['converged_v1']:,} → {steps['converged']:,} | "
            f"{1e3 * v1:.1f} | {1e3 * new:.1f} | {new / v1:.2f} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, nargs="+", default=[40, 30, 24, 20, 16, 12])
    parser.add_argument("--out", type=Path, default=Path(__file__).parent / "converged_rule")
    parser.add_argument(
        "--rule", action="store_true", help="only verify the chosen rule (DIR/rule.md)"
    )
    parser.add_argument(
        "--between",
        type=float,
        nargs="*",
        help="with --rule: only the cases between the corners at these excitation "
        "frequencies, Hz (DIR/rule_between.md)",
    )
    parser.add_argument(
        "--timing", action="store_true", help="only time the rule against v1 (DIR/timing.md)"
    )
    args = parser.parse_args()
    start = time.process_time()
    if args.timing:
        args.out.mkdir(parents=True, exist_ok=True)
        text = timing()
        (args.out / "timing.md").write_text(text)
        print(text)
        return
    if args.rule:
        args.out.mkdir(parents=True, exist_ok=True)
        cases, name = CASES + BETWEEN_CASES, "rule.md"
        if args.between is not None:
            cases = [
                c
                for c in BETWEEN_CASES
                if any(abs(c[2][3] / 3.6 / c[2][1] - f) < 1.0 for f in args.between)
            ]
            name = "rule_between.md"
        text = verify_rule(cases) + f"\n{time.process_time() - start:.0f} s CPU\n"
        (args.out / name).write_text(text)
        print(text)
        return
    rows = measure(args.steps)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "converged_rule.json").write_text(json.dumps(rows, indent=1))
    text = table(rows, args.steps)
    text += f"\n{len(rows)} rows, {time.process_time() - start:.0f} s CPU; EXTREMES: "
    text += ", ".join(EXTREMES) + "\n"
    (args.out / "converged_rule.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
