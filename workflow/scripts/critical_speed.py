"""rule critical_speed: critical_speed.parquet and critical_speed_fit.parquet."""

import logging

from corrugation.study.critical_speed import write_critical_speed_tables

logging.basicConfig(
    filename=snakemake.log[0],  # noqa: F821 (snakemake is injected)
    filemode="w",
    level=logging.INFO,
    format="%(asctime)s %(levelname)s %(name)s: %(message)s",
)
try:
    write_critical_speed_tables(
        snakemake.input.results,  # noqa: F821 (snakemake is injected)
        snakemake.output.critical,  # noqa: F821
        snakemake.output.fit,  # noqa: F821
        factors=list(snakemake.params.factors),  # noqa: F821
        outputs=list(snakemake.params.outputs),  # noqa: F821
    )
except Exception:
    logging.exception("rule critical_speed failed")
    raise
