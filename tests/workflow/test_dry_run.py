"""`snakemake -n` builds the whole plan of the large study from its config alone."""

from __future__ import annotations

import time

from workflow_helpers import REPO


def test_dry_run_of_the_large_study_shows_the_whole_plan(workdir):
    workdir.write_config({})  # unused: --configfile names the study
    start = time.perf_counter()
    proc = workdir.run("-n", "--configfile", str(REPO / "config" / "large.yaml"))
    elapsed_s = time.perf_counter() - start
    counts = dict(line.split() for line in proc.output.splitlines()
                  if len(line.split()) == 2 and line.split()[1].isdigit())  # fmt: skip
    assert counts["simulate"] == "64"  # 10,240 runs in shards of 160
    assert counts["design"] == "1" and counts["gather"] == "1"
    # Its time is measured by benchmarks/bench_study.py, not asserted on a shared machine.
    print(f"dry run of config/large.yaml: {elapsed_s:.2f} s, {counts['total']} jobs")


def test_the_slurm_profile_builds_the_plan(workdir):
    """profiles/slurm selects the SLURM executor; a dry run needs no cluster."""
    workdir.write_config({})
    proc = workdir.run(
        "-n", "--profile", "profiles/slurm", "--configfile", str(REPO / "config" / "paper.yaml")
    )
    assert "Using profiles profiles/slurm and workflow specific profile profiles/default" in (
        proc.output
    )
    assert "simulate" in proc.output and "This was a dry-run" in proc.output
