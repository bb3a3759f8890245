"""Bad configs stop `snakemake` at parse time with one line, before any job runs."""

from __future__ import annotations

import pytest
import yaml
from snakemake.utils import validate
from workflow_helpers import REPO, ishigami_config, vehicle_config

from corrugation.study.design import build_design

CASES = {
    "typo": (ishigami_config(shard_sise=3), "config: unknown key 'shard_sise'"),
    "power-of-two": (
        ishigami_config(designs={"sobol": {"n": 12}}),
        "config designs.sobol.n = 12 must be a power of two",
    ),
    "budget": (
        vehicle_config(
            fixed={"discretisation": "converged", "contact": "hertz"},
            designs={"grid": {"factors": {"wavelength_m": [0.001, 0.1], "speed_kmh": [200.0]}}},
        ),
        "the smallest wavelength_m that fits at speed_kmh = 200 is 0.0054",
    ),
}


@pytest.mark.parametrize("case", list(CASES))
def test_snakemake_stops_with_one_line(workdir, case):
    config, message = CASES[case]
    workdir.write_config(config)
    proc = workdir.run(check=False)
    assert proc.returncode != 0
    lines = proc.output.splitlines()
    matching = [line for line in lines if message in line]
    assert len(matching) == 1, proc.output
    assert matching[0].startswith("config")
    assert sum(line.startswith("  File ") for line in lines) <= 1  # no traceback wall
    assert "Traceback" not in proc.output
    assert not (workdir.root / "results").exists()  # no job ran


def test_a_study_config_given_with_configfile_stands_alone(workdir):
    """--configfile replaces config/config.yaml rather than being merged into it."""
    workdir.write_config(ishigami_config(study="default-like"))
    proc = workdir.run("-n", "--configfile", str(REPO / "config" / "paper.yaml"))
    jobs = dict(line.split() for line in proc.output.splitlines()
                if len(line.split()) == 2 and line.split()[1].isdigit())  # fmt: skip
    assert "sobol" not in jobs and "morris" not in jobs  # paper.yaml has neither design
    paper = yaml.safe_load((REPO / "config" / "paper.yaml").read_text())
    validate(paper, str(REPO / "workflow" / "schemas" / "config.schema.yaml"), set_default=True)
    n_runs = build_design(paper)["run_id"].nunique()  # 608: three settings and two sweeps
    assert jobs["history"] == "3" and jobs["simulate"] == str(-(-n_runs // paper["shard_size"]))
    assert "results/paper/design.parquet" in proc.output
