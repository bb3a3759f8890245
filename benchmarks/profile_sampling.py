"""The profile's acceptance-band rms (the `roughness_rms_*` metrics): MODEL_VERSION 1's
analysis (`np.polyfit`'s straight line, 40 samples per 10 mm) against today's (the line
in closed form, the grid's checks left out, `--samples` per 10 mm: the metrics' own by
default), on the same systems, in one run.

    python benchmarks/profile_sampling.py [--repeats 5] [--samples 40]

Harmonic profiles at wavelengths that do and do not fit the rail a whole number of
times, and ISO 3095 backgrounds at several seeds and levels. Prints, per band, the
largest change relative to the band's rms and in µm, and the time of each analysis
(CPU, best of `--repeats`, taken in turns).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from corrugation import ModelParameters, Scenario
from corrugation.roughness import GRASSIE_BANDS_MM, grassie_band_rms, grassie_band_rms_on_grid
from corrugation.simulation import discretised_system
from corrugation.solver.metrics import PROFILE_SAMPLES_PER_10MM

BEFORE_SAMPLES_PER_10MM = 40


def before(system) -> list[float]:
    """MODEL_VERSION 1's analysis: 40 samples per 10 mm, the trend by `np.polyfit`."""
    length = system.mesh.rail.length_m
    n = int(np.ceil(length / 0.010 * BEFORE_SAMPLES_PER_10MM))
    x = np.arange(n) * (length / n)
    r = system.roughness(x)
    j = np.arange(n)
    detrended = r - np.polyval(np.polyfit(j, r, 1), j)
    return list(grassie_band_rms(x, detrended).values())


def now(system, samples_per_10mm) -> list[float]:
    """Today's analysis (`solver.metrics.profile_band_rms`) at `samples_per_10mm`."""
    length = system.mesh.rail.length_m
    n = int(np.ceil(length / 0.010 * samples_per_10mm))
    spacing = length / n
    dip = system.roughness(np.arange(n) * spacing)
    return list(grassie_band_rms_on_grid(dip, spacing).values())


def systems():
    for wavelength in (0.05, 0.0731, 0.2, 0.347, 1.0):
        params = ModelParameters().as_floats()
        scenario = Scenario(0.5, wavelength, 14.0, 100.0).as_floats()
        system = discretised_system(scenario, "paper", params, "hertz")[0]
        yield f"harmonic λ {wavelength} m", system
    for seed, offset in ((0.0, 0.0), (17.0, -10.0), (503.0, 10.0)):
        profile = {"kind": "spectrum", "spectrum": "iso3095_limit", "seed": seed,
                   "level_offset_db": offset}  # fmt: skip
        params = ModelParameters.from_dict({"profile": profile}).as_floats()
        scenario = Scenario(0.5, 0.2, 14.0, 100.0).as_floats()
        name = f"ISO 3095 seed {seed:g} {offset:+g} dB"
        yield name, discretised_system(scenario, "paper", params, "hertz")[0]


def best_cpu(function, repeats):
    times = []
    for _ in range(repeats):
        start = time.process_time()
        function()
        times.append(time.process_time() - start)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--samples", type=int, default=PROFILE_SAMPLES_PER_10MM)
    args = parser.parse_args()
    bands = [f"{lo:g}-{hi:g} mm" for lo, hi, _ in GRASSIE_BANDS_MM]
    print(f"samples per 10 mm: before {BEFORE_SAMPLES_PER_10MM}, now {args.samples}\n")
    print(
        "| profile | band | rms before (µm) | change (µm) | change / rms | CPU before → now (ms) |"
    )  # noqa: E501
    print("|---|---|---|---|---|---|")
    for name, system in systems():
        old = before(system)
        new = now(system, args.samples)
        t_old = best_cpu(lambda s=system: before(s), args.repeats)
        t_new = best_cpu(lambda s=system: now(s, args.samples), args.repeats)
        for band, a, b in zip(bands, old, new, strict=True):
            if a < 1e-3:  # rounding and leakage far below a micrometre: no relative change
                relative = "—"
            else:
                relative = f"{abs(b - a) / a:.1e}"
            timing = f"{1e3 * t_old:.1f} → {1e3 * t_new:.1f}" if band == bands[0] else ""
            print(f"| {name} | {band} | {a:.4g} | {abs(b - a):.1e} | {relative} | {timing} |")


if __name__ == "__main__":
    main()
