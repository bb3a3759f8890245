"""A measured profile edited after a study is a new run: the tables' `made_from` covers
the file's content, so the design and its runs are made again without a manual step."""

from __future__ import annotations

import numpy as np
import pandas as pd
from workflow_helpers import vehicle_config

from corrugation.study.io import read_parquet_checked


def write_profile(path, depth_mm: float) -> None:
    x = np.linspace(0.0, 48.0, 4801)
    dip = 0.5 * depth_mm * (1 - np.cos(2 * np.pi * x / 0.5))
    pd.DataFrame({"position_m": x, "dip_mm": dip}).to_csv(path, index=False)


def test_an_edited_profile_file_gives_new_runs(workdir):
    profile = workdir.root / "profile.csv"
    write_profile(profile, 0.2)
    # an explicit step: the paper's 5 ms is refused with a measured profile
    step = {"dt_s": 5e-4, "elements_per_bay": 2}
    fixed = {"discretisation": step, "contact": "linear",
             "params": {"profile": {"kind": "measured", "file": "profile.csv"}}}  # fmt: skip
    oat = {"levels": {"speed_kmh": [60.0, 120.0]}}
    config = vehicle_config(fixed=fixed, designs={"oat": oat}, histories=[])
    config["base"]["depth_mm"] = 0.0
    workdir.write_config(config)
    workdir.run("results/veh/results.parquet")
    path = workdir.results("veh") / "results.parquet"
    before = read_parquet_checked(path, "results")

    write_profile(profile, 0.6)  # the same file, edited
    proc = workdir.run("results/veh/results.parquet")
    assert "design.parquet" in proc.output  # removed at start-up: made from another file
    after = read_parquet_checked(path, "results")
    assert not set(after["run_id"]) & set(before["run_id"])
    assert not after["cached"].any()
    assert (after["contact_force_max_kN"] > before["contact_force_max_kN"]).all()
