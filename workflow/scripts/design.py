"""rule design: the design table of the study."""

from corrugation.study.joblog import logged_job
from corrugation.study.shards import write_design

with logged_job(snakemake.log[0], "design") as logger:  # noqa: F821 (snakemake is injected)
    table = write_design(snakemake.params.settings, snakemake.output[0])  # noqa: F821
    counts = table.groupby("design", sort=False).size().to_dict()
    logger.info(
        "%d rows, %d distinct runs, %d shards: %s",
        len(table),
        table["run_id"].nunique(),
        table["shard"].max() + 1,
        counts,
    )
