"""Roughness backgrounds (model/profile.py) and the one-third-octave analysis
(corrugation/roughness.py): the synthesis reproduces its band levels, a measured file
gives the run it describes, bad input is refused with one line naming the field."""

import math

import numpy as np
import pandas as pd
import pytest

from corrugation import Scenario, simulate
from corrugation.model.profile import (
    CONTACT_FILTER_BAND_MM,
    ProfileParameters,
    background,
    shortest_wavelength_m,
    spectrum_bands,
)
from corrugation.roughness import (
    ISO3095_LIMIT_DB,
    NOMINAL_BANDS_MM,
    band_levels,
    grassie_band_rms,
)
from corrugation.scenario import ModelParameters
from corrugation.simulation import check_run_size
from corrugation.solver.discretisation import DEFAULT_BUDGET, Discretisation

SHORT_RAIL = {"rail": {"length_m": 30.0}}  # 9 m of travel: cheap runs
STEP = Discretisation(dt_target_s=2e-5, elements_per_bay=4)
USER_BANDS = [[250, 10.0], [200, 8.0], [160, 6.5], [125, 5.0], [100, 3.0], [80, 1.0], [63, 0.0]]


def _analysed(profile: ProfileParameters, length_m: float = 48.0) -> pd.DataFrame:
    spacing, samples = background(profile, length_m)
    x = spacing * np.arange(samples.size - 1)
    table = band_levels(x, samples[:-1])
    wanted = {NOMINAL_BANDS_MM[i]: level for i, level in spectrum_bands(profile)}
    table["wanted_db"] = table["band_mm"].map(wanted)
    return table.dropna(subset=["wanted_db"])


@pytest.mark.parametrize("seed", [0, 1, 7])
def test_iso3095_synthesis_reproduces_the_limit_within_half_a_db(seed):
    """Every band the rail resolves, 2000 mm down to the contact filter's 12.5 mm."""
    table = _analysed(ProfileParameters(kind="spectrum", seed=seed))
    assert table["band_mm"].max() == 2000 and table["band_mm"].min() == CONTACT_FILTER_BAND_MM
    assert len(table) == NOMINAL_BANDS_MM.index(CONTACT_FILTER_BAND_MM) + 1
    assert (table["level_db"] - table["wanted_db"]).abs().max() < 0.5
    assert dict(zip(table["band_mm"], table["wanted_db"], strict=True))[100] == 4.9


def test_user_table_and_offset_are_reproduced_within_half_a_db():
    profile = ModelParameters.from_dict(
        {"profile": {"kind": "spectrum", "spectrum": "user", "bands": USER_BANDS}}
    ).profile
    profile = ProfileParameters(**{**profile.__dict__, "level_offset_db": -3.0})
    table = _analysed(profile)
    assert list(table["band_mm"]) == [row[0] for row in USER_BANDS]
    assert np.allclose(table["wanted_db"], [row[1] - 3.0 for row in USER_BANDS])
    assert (table["level_db"] - table["wanted_db"]).abs().max() < 0.5


def test_the_seed_changes_the_phases_not_the_levels():
    a = background(ProfileParameters(kind="spectrum", seed=1), 48.0)[1]
    b = background(ProfileParameters(kind="spectrum", seed=2), 48.0)[1]
    assert np.abs(a - b).max() > 1e-6
    assert np.std(a) == pytest.approx(np.std(b), rel=0.05)


def test_band_levels_of_a_sinusoid_is_its_rms_in_its_own_band():
    """A 1 µm-rms sinusoid of 0.2 m: 0 dB in the 200 mm band, next to nothing elsewhere
    (the straight-line trend taken off first leaks -40 dB into the longest bands)."""
    x = np.linspace(0.0, 48.0, 48001)[:-1]
    dip = math.sqrt(2.0) * 1e-6 * np.sin(2.0 * np.pi * x / 0.2)
    table = band_levels(x, dip).set_index("band_mm")
    assert table.loc[200, "level_db"] == pytest.approx(0.0, abs=1e-3)
    assert table.drop(index=200)["level_db"].max() < -40.0
    rms = grassie_band_rms(x, dip)
    assert rms[100.0, 300.0] == pytest.approx(1.0, rel=1e-4)
    assert rms[30.0, 100.0] < 1e-3


def test_iso3095_limit_table_is_the_standards():
    assert ISO3095_LIMIT_DB[2000] == ISO3095_LIMIT_DB[400] == 17.1
    assert ISO3095_LIMIT_DB[31.5] == -5.0 and ISO3095_LIMIT_DB[25] == -5.6
    assert ISO3095_LIMIT_DB[1] == ISO3095_LIMIT_DB[0.8] == -14.0
    assert set(ISO3095_LIMIT_DB) == set(NOMINAL_BANDS_MM)


def _write(path, x, dip_m):
    table = pd.DataFrame({"position_m": x, "dip_mm": 1e3 * dip_m})
    if str(path).endswith(".parquet"):
        table.to_parquet(path)
    else:
        table.to_csv(path, index=False)
    return str(path)


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_a_synthesised_profile_written_and_read_back_gives_the_same_run(tmp_path, suffix):
    spectrum = SHORT_RAIL | {"profile": {"kind": "spectrum", "seed": 4}}
    spacing, samples = background(ModelParameters.from_dict(spectrum).profile, 30.0)
    x = spacing * np.arange(samples.size)
    x[-1] = 30.0
    file = _write(tmp_path / f"profile{suffix}", x, samples)
    measured = SHORT_RAIL | {"profile": {"kind": "measured", "file": file}}
    scenario = Scenario(depth_mm=0.0, speed_kmh=100.0)
    a = simulate(scenario, STEP, contact="hertz", params=spectrum).metrics
    b = simulate(scenario, STEP, contact="hertz", params=measured).metrics
    c = simulate(scenario, STEP, contact="hertz", params=measured).metrics
    for name in ("rail_disp_max_mm", "contact_force_max_kN", "contact_force_min_kN"):
        assert b[name] == c[name]
        assert b[name] == pytest.approx(a[name], rel=1e-9), name


def test_a_harmonic_profile_as_a_measured_file_gives_the_harmonic_metrics(tmp_path):
    """Within 0.1 % (the file is sampled every 1 mm and interpolated)."""
    depth_m, wavelength_m = 0.3e-3, 0.2
    x = np.linspace(0.0, 30.0, 30001)
    file = _write(
        tmp_path / "harmonic.csv", x, 0.5 * depth_m * (1 - np.cos(2 * np.pi * x / wavelength_m))
    )
    measured = SHORT_RAIL | {"profile": {"kind": "measured", "file": file}}
    harmonic = simulate(
        Scenario(depth_mm=1e3 * depth_m, wavelength_m=wavelength_m),
        STEP,
        params=SHORT_RAIL,
    ).metrics
    from_file = simulate(Scenario(depth_mm=0.0), STEP, params=measured).metrics
    for name in (
        "rail_disp_max_mm",
        "rail_disp_mid_max_mm",
        "contact_force_max_kN",
        "contact_force_min_kN",
        "wheel_disp_max_mm",
        "carbody_acc_max_ms2",
    ):
        assert from_file[name] == pytest.approx(harmonic[name], rel=1e-3), name


def test_harmonic_identity_has_no_profile_and_the_others_do(tmp_path):
    assert "profile" not in ModelParameters().identity()
    spectrum = ModelParameters.from_dict({"profile": {"kind": "spectrum", "seed": 2}}).identity()
    assert spectrum["profile"] == {
        "kind": "spectrum",
        "spectrum": "iso3095_limit",
        "seed": 2,
        "level_offset_db": 0.0,
    }
    x = np.linspace(0.0, 48.0, 101)
    file = _write(tmp_path / "p.csv", x, np.zeros(x.size))
    measured = {"profile": {"kind": "measured", "file": file}}
    identity = ModelParameters.from_dict(measured).identity()
    assert len(identity["profile"]["file_sha256"]) == 64
    assert ModelParameters.from_dict(identity).identity() == identity  # round trip
    _write(tmp_path / "p.csv", x, np.ones(x.size))
    with pytest.raises(ValueError, match="has changed"):
        ModelParameters.from_dict(identity)


def test_a_200_kmh_spectrum_run_resolves_the_contact_filter_within_the_budget():
    params = ModelParameters.from_dict({"profile": {"kind": "spectrum"}})
    size = check_run_size(Scenario(speed_kmh=200.0), "converged", params)
    shortest = shortest_wavelength_m(params.profile)
    assert 0.010 < shortest < 0.0125
    dt_needed = shortest / (200 / 3.6) / 40
    assert size["n_steps"] >= 27.0 / (200 / 3.6) / dt_needed - 1
    assert size["n_steps"] <= DEFAULT_BUDGET["max_steps"]


def _refused(profile: dict, match: str):
    with pytest.raises(ValueError, match=match) as error:
        ModelParameters.from_dict({"profile": profile})
    assert "\n" not in str(error.value)


@pytest.mark.parametrize(
    ("profile", "match"),
    [
        ({"kind": "noise"}, "params.profile.kind = 'noise' is unknown"),
        ({"kind": "spectrum", "spectrum": "fra6"}, "params.profile.spectrum"),
        ({"kind": "spectrum", "level_offset_db": 45.0}, "beyond ±60 dB"),
        ({"kind": "spectrum", "level_offset_db": float("nan")}, "level_offset_db"),
        ({"kind": "spectrum", "seed": -1}, "params.profile.seed"),
        ({"kind": "spectrum", "spectrum": "user"}, "params.profile.bands"),
        (
            {"kind": "spectrum", "spectrum": "user", "bands": [[250, 5], [160, 4]]},
            "gap: the 200 mm band is missing",
        ),
        ({"kind": "spectrum", "spectrum": "user", "bands": [[250, 61]]}, "beyond ±60 dB"),
        ({"kind": "spectrum", "spectrum": "user", "bands": [[260, 1]]}, "260 mm is no"),
        ({"kind": "spectrum", "spectrum": "user", "bands": "loud"}, "params.profile.bands"),
        ({"kind": "measured"}, "params.profile.file must name"),
        ({"kind": "measured", "file": "/no/such.csv"}, "params.profile.file = '/no/such.csv'"),
    ],
)
def test_bad_profiles_are_refused_with_one_line(profile, match):
    _refused(profile, match)


@pytest.mark.parametrize(
    ("x", "dip", "match"),
    [
        ([0.0, 24.0, 48.0], [0.0, float("nan"), 0.0], "NaN or infinite value in row 3"),
        ([0.0, 30.0, 20.0, 48.0], [0.0] * 4, "does not increase strictly"),
        ([0.0, 10.0, 20.0], [0.0] * 3, "must cover the rail"),
    ],
)
def test_bad_measured_files_are_refused_with_one_line(tmp_path, x, dip, match):
    file = _write(tmp_path / "bad.csv", np.array(x), np.array(dip))
    _refused({"kind": "measured", "file": file}, match)
    _refused({"kind": "measured", "file": file, "scale": 0.0}, "scale|" + match)


def test_a_file_without_the_columns_is_refused(tmp_path):
    (tmp_path / "bad.csv").write_text("x,y\n0,0\n48,0\n")
    _refused({"kind": "measured", "file": str(tmp_path / "bad.csv")}, "lacks the column")


def test_force_band_levels_put_a_sinusoid_in_its_band():
    """A 10 N-amplitude 100 Hz force on a 70 kN mean: 20 log10(10/√2) dB at 100 Hz."""
    from corrugation.roughness import force_band_levels

    t = np.arange(20000) * 5e-5  # 1 s
    force = 7e4 + 10.0 * np.sin(2 * np.pi * 100.0 * t)
    table = force_band_levels(t, np.column_stack([force, force])).set_index("band_hz")
    assert table.loc[100.0, "level_db"] == pytest.approx(20 * math.log10(10 / math.sqrt(2)))
    assert table.drop(index=100.0)["level_db"].max() < -100.0
    assert table.index[0] == 10.0 and table.index[-1] == 2000.0


@pytest.mark.parametrize("n", [4, 7, 1000, 192_000])
def test_detrend_is_numpys_polyfit_line(n):
    """The analysis's trend removal reuses the fit's matrix per length: the profile less
    `np.polyval(np.polyfit(j, r, 1), j)`, on profiles with a trend. The same solve on the
    same matrix, so on this machine the same bits; held to 1e-14 of the profile rather
    than to the bit, since the two calls' LAPACK paths may differ on another CPU (the
    arrays' alignment picks the kernels)."""
    from corrugation.roughness import _detrended

    rng = np.random.default_rng(n)
    j = np.arange(n)
    for _ in range(3):
        r = 1e-4 * rng.normal(size=n) + rng.uniform(-1, 1) * 1e-7 * j + rng.uniform(0, 1e-3)
        expected = r - np.polyval(np.polyfit(j, r, 1), j)
        assert np.abs(_detrended(r) - expected).max() <= 1e-14 * np.abs(r).max()
        assert abs(np.polyfit(j, _detrended(r), 1)[0]) < 1e-12 * np.abs(r).max()


# ------------------------------------------- files a run cannot use as given


def test_a_profile_longer_than_the_rail_is_refused_saying_how_much_is_used(tmp_path):
    x = np.linspace(0.0, 200.0, 4001)
    file = _write(tmp_path / "long.csv", x, np.zeros(x.size))
    _refused(
        {"kind": "measured", "file": file},
        r"covers 0-200 m, and a run uses only its first 48 m \(rail.length_m = 48\); to use "
        r"the rest, set rail.length_m to at least 200 m",
    )
    # one sample past the rail's end is what brackets it: accepted
    x = np.arange(0.0, 48.2, 0.15)
    ModelParameters.from_dict(
        {"profile": {"kind": "measured", "file": _write(tmp_path / "a.csv", x, 0 * x)}}
    )


def test_positions_in_millimetres_are_refused_naming_the_column(tmp_path):
    x = np.linspace(0.0, 48_000.0, 4801)  # mm, not m
    file = _write(tmp_path / "mm.csv", x, np.zeros(x.size))
    _refused({"kind": "measured", "file": file}, "position_m looks like millimetres")


def test_a_named_pipe_as_the_profile_file_is_refused_without_opening_it(tmp_path):
    import os

    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)  # opening it for reading would block until a writer comes
    _refused({"kind": "measured", "file": str(fifo)}, "is not a regular file")
    _refused({"kind": "measured", "file": str(tmp_path)}, "is not a regular file")


def test_a_user_spectrum_of_only_bands_below_the_contact_filter_is_refused():
    _refused(
        {"kind": "spectrum", "spectrum": "user", "bands": [[10, 5.0], [8, 4.0]]},
        "holds only bands shorter than the contact filter's 12.5 mm band",
    )


def test_a_background_under_the_papers_step_is_refused():
    with pytest.raises(ValueError, match="the paper's 5 ms step does not resolve"):
        simulate(Scenario(), "paper", params={"profile": {"kind": "spectrum"}})


# A parse of a measured profile in a fresh interpreter, its readers warmed on a small
# file first: the peak of Python's and numpy's allocations (tracemalloc) plus that of
# arrow's pool, which tracemalloc does not see.
_PARSE_MEMORY = """
import json, sys, tracemalloc
import pyarrow as pa, pyarrow.parquet  # noqa: F401
from corrugation.scenario import ModelParameters

def parse(file):
    params = ModelParameters.from_dict({"profile": {"kind": "measured", "file": file}})
    params.identity()

parse(sys.argv[2])
pool = pa.default_memory_pool()
arrow = pool.max_memory()
tracemalloc.start()
parse(sys.argv[1])
print(json.dumps(tracemalloc.get_traced_memory()[1] + pool.max_memory() - arrow))
"""


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_a_large_profile_file_is_parsed_holding_little_more_than_its_two_columns(tmp_path, suffix):
    """A parse keeps two float64 arrays (16 bytes a row). Hashed and read in chunks, the
    file adds about one chunk to them: pandas' chunk of CHUNK_ROWS rows (a quarter of this
    file) with its parser's buffers, or one column of a Parquet row group (this file is
    one group, so half the arrays again): at most twice the arrays in all. Hashing the
    file's bytes whole and reading the whole table through pandas took 4-5 times (1.5 and
    1.65 after; a 228 MB CSV of 9 million rows added 493 MB to the resident set, 159 MB
    after)."""
    import json
    import os
    import subprocess
    import sys

    rows = 1_000_000
    x = np.linspace(0.0, 48.0, rows)
    file = _write(tmp_path / f"large{suffix}", x, 1e-5 * np.sin(2 * np.pi * x / 0.05))
    coarse = np.linspace(0.0, 48.0, 1000)
    small = _write(tmp_path / f"small{suffix}", coarse, np.zeros(coarse.size))
    run = subprocess.run(
        [sys.executable, "-c", _PARSE_MEMORY, file, small],
        capture_output=True,
        text=True,
        env=os.environ | {"PYTHONPATH": os.pathsep.join(sys.path)},
    )
    assert run.returncode == 0, run.stderr
    kept = 2 * 8 * rows
    assert json.loads(run.stdout) <= 2 * kept
