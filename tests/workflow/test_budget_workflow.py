"""A study's raised run budget reaches the shard jobs, not only the config checks."""

from __future__ import annotations

from workflow_helpers import vehicle_config

from corrugation.study.io import read_parquet_checked


def test_a_run_over_the_default_budget_but_within_the_studys_runs(workdir):
    crawl = {"depth_mm": 0.5, "wavelength_m": 0.2, "axle_load_t": 14.875, "speed_kmh": 0.09}
    workdir.write_config(vehicle_config(
        base=crawl,
        designs={"oat": {"levels": {"speed_kmh": [0.09]}}},
        histories=[],
        budget={"max_steps": 250_000},
    ))  # fmt: skip
    workdir.run("results/veh/results.parquet")
    results = read_parquet_checked(workdir.results("veh") / "results.parquet", "results")
    assert results["status"].tolist() == ["ok"], results["error"].tolist()
    assert results["n_steps"].tolist() == [216_000]
