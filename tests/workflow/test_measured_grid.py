"""A grid over measured profiles' files plans through Snakemake beside a fixed
`profile.kind: measured` (`profile.kind: [measured]` joins the grid), and a named pipe
as the file is refused in a dry run instead of hanging it."""

from __future__ import annotations

import os

import numpy as np
import pandas as pd
from workflow_helpers import vehicle_config


def _grid_config(files: list[str]) -> dict:
    config = vehicle_config(study="measured_grid")
    # as a user writes it first: the kind fixed, the files on the grid
    config["fixed"] = {
        "discretisation": "converged",
        "contact": "hertz",
        "params": {"profile": {"kind": "measured"}},
    }
    config["designs"] = {"grid": {"factors": {"speed_kmh": [100.0], "profile.file": files}}}
    config["parameters"], config["histories"] = {}, []
    config["base"]["depth_mm"] = 0.0
    return config


def test_a_grid_over_profile_files_dry_runs_without_a_kind_factor(workdir):
    files = []
    for name in ("a", "b"):
        x = np.linspace(0.0, 48.0, 4801)
        path = workdir.root / f"{name}.csv"
        pd.DataFrame({"position_m": x, "dip_mm": 0.01 * np.sin(x)}).to_csv(path, index=False)
        files.append(str(path))
    workdir.write_config(_grid_config(files))
    proc = workdir.run("-n")
    assert "simulate" in proc.output and "Traceback" not in proc.output


def test_a_named_pipe_as_the_profile_file_is_one_line_in_a_dry_run(workdir):
    fifo = workdir.root / "pipe.csv"
    os.mkfifo(fifo)
    workdir.write_config(_grid_config([str(fifo)]))
    proc = workdir.run("-n", check=False)  # opening the pipe would block until killed
    assert proc.returncode != 0
    assert "is not a regular file" in proc.output and "Traceback" not in proc.output
