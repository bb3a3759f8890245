"""rule morris: morris.parquet from results.parquet."""

import logging

from corrugation.study.sensitivity import write_morris_table

logging.basicConfig(
    filename=snakemake.log[0],  # noqa: F821 (snakemake is injected)
    filemode="w",
    level=logging.INFO,
    format="%(asctime)s %(levelname)s %(name)s: %(message)s",
)
try:
    write_morris_table(
        snakemake.input.results,  # noqa: F821 (snakemake is injected)
        snakemake.output[0],  # noqa: F821
        parameters=snakemake.params.parameters,  # noqa: F821
        outputs=list(snakemake.params.outputs),  # noqa: F821
        num_levels=snakemake.params.levels,  # noqa: F821
        seed=snakemake.params.seed,  # noqa: F821
    )
except Exception:
    logging.exception("rule morris failed")
    raise
