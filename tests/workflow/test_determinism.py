"""The same config twice gives the same results.parquet, bit for bit but for timing."""

from __future__ import annotations

import pandas as pd
import pytest
from workflow_helpers import vehicle_config

from corrugation.study.io import read_parquet_checked


@pytest.mark.slow
def test_same_config_twice_same_results(make_workdir):
    config = vehicle_config(designs={"sobol": {"n": 8, "seed": 11}, "morris": {"trajectories": 3}},
                            histories=[], shard_size=25)  # fmt: skip
    tables = []
    for _ in range(2):
        workdir = make_workdir()
        workdir.write_config(config)
        workdir.run("results/veh/results.parquet")
        tables.append(read_parquet_checked(workdir.results("veh") / "results.parquet", "results"))
    a, b = (t.drop(columns=["wall_s"]) for t in tables)
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    assert not tables[0]["wall_s"].equals(tables[1]["wall_s"])  # timing is all that differs
    assert (a["status"] == "ok").all()
