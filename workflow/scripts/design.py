"""rule design: the design table of the study."""

from corrugation.study.shards import write_design

with open(snakemake.log[0], "w") as log:  # noqa: F821 (snakemake is injected)
    table = write_design(snakemake.params.settings, snakemake.output[0])  # noqa: F821
    counts = table.groupby("design", sort=False).size().to_dict()
    print(f"{len(table)} rows, {table['run_id'].nunique()} distinct runs, "
          f"{table['shard'].max() + 1} shards: {counts}", file=log)  # fmt: skip
