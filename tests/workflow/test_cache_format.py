"""A cache from before run ids were rounded (format 1) is announced, not silently missed."""

from __future__ import annotations

from workflow_helpers import ishigami_config

from corrugation.study.cache import CACHE_FORMAT, RunCache

NOTICE = "runs of cache format 1"


def test_an_old_cache_is_announced_once_and_marked_by_a_real_run(workdir):
    workdir.write_config(ishigami_config())
    RunCache(workdir.cache).put("00" * 8, {"y": 1.0})  # an entry of before formats
    results = "results/ish/results.parquet"
    dry = workdir.run("-n", results)
    assert NOTICE in dry.output and not (workdir.cache / "FORMAT").exists()
    first = workdir.run(results)
    assert first.output.count(NOTICE) == 1  # the main process, not every job
    assert (workdir.cache / "FORMAT").read_text().strip() == str(CACHE_FORMAT)
    again = workdir.run("-n", results)
    assert NOTICE not in again.output


def test_a_cache_of_a_newer_format_is_refused_before_any_work(workdir):
    workdir.write_config(ishigami_config())
    workdir.cache.mkdir(parents=True)
    (workdir.cache / "FORMAT").write_text(f"{CACHE_FORMAT + 1}\n")
    proc = workdir.run("results/ish/results.parquet", check=False)
    assert proc.returncode != 0
    assert "written by a newer corrugation" in proc.output
    assert not (workdir.results("ish") / "design.parquet").exists()
