"""The `corrugation` command line."""

import json
import subprocess
import sys

import pandas as pd
import pytest

from corrugation.cli import main


def test_json_output_is_one_object_of_metrics(capsys):
    args = "simulate --depth-mm 0.5 --wavelength-m 0.2 --axle-load-t 14 --speed-kmh 100 --json"
    code = main(args.split())
    assert code == 0
    metrics = json.loads(capsys.readouterr().out)
    assert metrics["elements_per_bay"] == 2
    assert 1.9 < metrics["rail_disp_max_mm"] < 2.5


def test_table_output_has_units_and_history_is_written(tmp_path, capsys):
    path = tmp_path / "h.parquet"
    args = "simulate --depth-mm 0.5 --wavelength-m 0.2 --speed-kmh 100 --discretisation paper"
    code = main([*args.split(), "--contact", "hertz", "--history", str(path)])
    assert code == 0
    out = capsys.readouterr().out
    assert "rail_disp_max_mm" in out and " mm" in out and " kN" in out
    assert len(pd.read_parquet(path)) > 100


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--depth-mm", "-1"], "depth_mm = -1.0 must be >= 0"),
        (["--speed-kmh", "600"], "speed_kmh = 600.0 must be in (0, 500]"),
        (["--axle-load-t", "1"], "axle_load_t = 1.0 must exceed 2.5 t"),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(args, message, capsys):
    base = {"--depth-mm": "0.5", "--wavelength-m": "0.2", "--speed-kmh": "100"}
    base.update(dict(zip(args[::2], args[1::2], strict=True)))
    argv = ["simulate"] + [x for kv in base.items() for x in kv]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and message in err


def test_console_script_version_and_help():
    version = subprocess.run(
        [sys.executable, "-m", "corrugation.cli", "--version"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert version.stdout.startswith("corrugation ")
    helptext = subprocess.run(
        [sys.executable, "-m", "corrugation.cli", "simulate", "--help"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    for unit in ("mm", "km/h", "tonnes", "0 < v <= 500"):
        assert unit in helptext
    bad = subprocess.run(
        [
            sys.executable,
            "-m",
            "corrugation.cli",
            "simulate",
            "--depth-mm",
            "nan",
            "--wavelength-m",
            "0.2",
            "--speed-kmh",
            "100",
        ],
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2 and "depth_mm = nan must be finite" in bad.stderr


# ---------------------------------------------------------------- hardening (issue 11)

NOMINAL = ["simulate", "--depth-mm", "0.5", "--wavelength-m", "0.2", "--speed-kmh", "100"]


@pytest.fixture
def no_solve(monkeypatch):
    import corrugation.simulation as simulation

    def solver(*args, **kwargs):
        raise AssertionError("the solver started")

    monkeypatch.setattr(simulation, "SOLVERS", {"fast": solver, "reference": solver})


@pytest.mark.parametrize(
    ("speed", "wavelength", "needs"),
    [("0.01", "0.2", "needs 38880000 steps"), ("100", "1e-9", "needs 1080000000000 steps")],
)
def test_a_run_over_the_budget_is_refused_at_once(speed, wavelength, needs, capsys, no_solve):
    argv = ["simulate", "--depth-mm", "0.5", "--wavelength-m", wavelength, "--speed-kmh", speed]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and needs in err and "--max-steps" in err


def test_the_budget_has_an_explicit_override(capsys, no_solve):
    slow = ["simulate", "--depth-mm", "0.5", "--wavelength-m", "0.2", "--speed-kmh", "10"]
    assert main([*slow, "--max-steps", "1000"]) == 2
    assert "over the budget of max_steps = 1000" in capsys.readouterr().err
    with pytest.raises(AssertionError, match="the solver started"):
        main([*slow, "--max-steps", "1e6"])


@pytest.mark.parametrize("where", ["missing-folder", "read-only-folder", "a-directory"])
def test_an_unwritable_history_path_is_refused_before_the_run(where, tmp_path, capsys, no_solve):
    import os

    if where == "missing-folder":
        path = tmp_path / "no" / "such" / "h.parquet"
    elif where == "a-directory":
        path = tmp_path
    else:
        folder = tmp_path / "ro"
        folder.mkdir()
        folder.chmod(0o500)
        path = folder / "h.parquet"
        if os.access(folder, os.W_OK):  # root ignores permissions: make it a file instead
            folder.chmod(0o700)
            (folder / "h.parquet").mkdir()
    assert main([*NOMINAL, "--history", str(path)]) == 2  # no solver ran (no_solve)
    err = capsys.readouterr().err.strip()
    assert err.startswith("corrugation: error: --history") and err.count("\n") == 0
