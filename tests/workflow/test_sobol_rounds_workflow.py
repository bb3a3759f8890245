"""Sobol' until resolved through the `snakemake` command: rounds as checkpoints, every
earlier round's runs reused from the cache, the rounds table and the final indices."""

from __future__ import annotations

import pandas as pd
from workflow_helpers import ishigami_config

from corrugation.study.io import read_parquet_checked

# Ishigami's largest ST half-width with seed 1: 0.52 at n = 32, 0.33 at n = 64, so a width
# of 0.4 takes two rounds
UNTIL = {"rule": "width", "width": 0.4, "max_n": 1024}


def rounds_config(**until):
    sobol = {"n": 32, "seed": 1, "until": UNTIL | until}
    return ishigami_config(designs={"sobol": sobol}, shard_size=400)


def test_rounds_run_until_every_interval_is_narrow(workdir):
    workdir.write_config(rounds_config())
    dry = workdir.run("-n", "results/ish/analysis/sobol.parquet")
    assert "judge_round" in dry.output  # the first checkpoint is in the plan
    workdir.run("results/ish/analysis/sobol.parquet", "results/ish/analysis/sobol_rounds.parquet")  # noqa: E501

    analysis = workdir.results("ish") / "analysis"
    rounds = read_parquet_checked(analysis / "sobol_rounds.parquet", "sobol_rounds")
    last = int(rounds["round"].max())
    assert last == 1
    by_round = rounds.groupby("round")
    assert list(by_round["n"].first()) == [32 * 2**k for k in range(last + 1)]
    assert not by_round["resolved"].all().iloc[:-1].any()  # earlier rounds were open
    final = rounds[(rounds["round"] == last) & (rounds["index"] == "ST")]
    assert final["resolved"].all() and (final["conf_95"] <= UNTIL["width"]).all()
    assert set(final["reason"]) == {"resolved"}
    earlier = rounds[(rounds["round"] == last - 1) & (rounds["index"] == "ST")]
    assert (earlier["conf_95"] > UNTIL["width"]).any()  # it stopped at the first narrow round

    sobol = read_parquet_checked(analysis / "sobol.parquet", "sobol")
    assert set(sobol["n"]) == {32 * 2**last}
    pd.testing.assert_frame_equal(
        sobol[sobol["index"] == "ST"][["parameter", "value", "conf_95"]].reset_index(drop=True),
        final[["parameter", "value", "conf_95"]].reset_index(drop=True),
    )
    # round k's first rows are round k-1's runs, and every one of them came from the cache
    previous = read_parquet_checked(workdir.results("ish") / "results.parquet", "results")
    for k in range(1, last + 1):
        results = read_parquet_checked(
            workdir.results("ish") / "rounds" / f"round-{k}" / "results.parquet", "results"
        )
        assert len(results) == 2 * len(previous)
        head = results.iloc[: len(previous)]
        assert list(head["run_id"]) == list(previous["run_id"])
        assert head["cached"].all() and not results["cached"].iloc[len(previous) :].any()
        previous = results

    targets = ("results/ish/analysis/sobol.parquet", "results/ish/analysis/sobol_rounds.parquet")
    again = workdir.run("-n", *targets)
    assert "Nothing to be done" in again.output


def test_a_round_the_budget_refuses_is_not_run(workdir):
    # the study's 32 * 5 = 160 runs pass; the next round's 64 * 5 = 320 would not
    config = rounds_config(width=0.01) | {"budget": {"max_runs": 300}}
    workdir.write_config(config)
    workdir.run("results/ish/analysis/sobol_rounds.parquet")
    rounds = read_parquet_checked(
        workdir.results("ish") / "analysis" / "sobol_rounds.parquet", "sobol_rounds"
    )
    assert list(rounds["round"].unique()) == [0]
    assert set(rounds["reason"]) == {"max_runs"} and not rounds["resolved"].any()
    assert not (workdir.results("ish") / "rounds").exists()


def test_a_round_reads_the_shards_an_earlier_round_ran(workdir):
    """With shards of 40, round 0's 160 runs fill 4 shards, and round 1's first 4 shards
    are those same runs: the round runs jobs for its 4 new shards alone and gathers the
    other 4 from round 0's files, its earlier runs marked cached as before."""
    workdir.write_config(ishigami_config(designs={"sobol": rounds_config()["designs"]["sobol"]},
                                         shard_size=40))  # fmt: skip
    targets = ("results/ish/analysis/sobol.parquet", "results/ish/analysis/sobol_rounds.parquet")
    workdir.run(*targets)

    root = workdir.results("ish")
    ran = sorted(p.name for p in (root / "rounds" / "round-1" / "runs").glob("shard-*"))
    assert ran == [f"shard-{i:05d}.parquet" for i in range(4, 8)]
    previous = read_parquet_checked(root / "results.parquet", "results")
    results = read_parquet_checked(root / "rounds" / "round-1" / "results.parquet", "results")
    assert len(results) == 2 * len(previous) == 320
    head = results.iloc[: len(previous)]
    assert list(head["run_id"]) == list(previous["run_id"])
    assert list(head["y"]) == list(previous["y"])
    assert head["cached"].all() and not results["cached"].iloc[len(previous) :].any()
    log = (root / "rounds" / "round-1" / "logs" / "gather.log").read_text()
    assert "160 computed, 160 reused" in log
    assert "Nothing to be done" in workdir.run("-n", *targets).output
